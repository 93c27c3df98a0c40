// Kept camera images on the GPU, one RGBA8 texture each, downscaled (default to at
// most 320 px wide: 640x480 -> 320x240, 300 KB) with their pose, intrinsics and
// exposure. An image dropped by the core's slot policy releases its texture at once.
import type { Quat } from '../common/vec';
import type { ProjectedImage } from '../gpu/passes/projectedImage';
import type { Frame } from '../sources/frame';
import type { RegistrationState } from './driftCorrection';

/** A kept image: what the projection passes read (intrinsics of the stored, downscaled
 * image; exposure 1 when the source does not know it: relative radiance only), and whose it is. */
export interface StoredImage extends ProjectedImage {
  imageId: number;
  probe: number;
  cone: number;
  /** Horizontal distance from the probe's centre when kept (metres; > capture radius: a far-field image). */
  distanceMetres: number;
  bytes: number;
  /** The tracker's orientation (worldFromCamera.orientation is the corrected one the builds use; driftCorrection.ts). */
  reportedOrientation: Quat;
  timestampSeconds: number;
  /** The drift correction's state (driftCorrection.ts keeps a registered image's own offset). */
  registration: RegistrationState;
  /** worldFromCamera.orientation when the image was last accumulated (null: never). */
  builtOrientation: Quat | null;
}

export class ImageStore {
  private readonly images = new Map<number, StoredImage>();
  private staging: WebGLTexture | null = null;
  /** The frame image the staging texture holds (a frame is staged once, used twice: thumbnail and store). */
  private staged: object | null = null;
  private stagingSize = [0, 0];
  private readonly readFramebuffer: WebGLFramebuffer;
  private readonly drawFramebuffer: WebGLFramebuffer;
  private totalBytes = 0;

  constructor(
    private readonly gl: WebGL2RenderingContext,
    readonly maxWidth = 320,
  ) {
    this.readFramebuffer = gl.createFramebuffer()!;
    this.drawFramebuffer = gl.createFramebuffer()!;
  }

  get bytes(): number {
    return this.totalBytes;
  }
  get count(): number {
    return this.images.size;
  }
  get(imageId: number): StoredImage | undefined {
    return this.images.get(imageId);
  }
  /** Every kept image (the drift correction's refresh, the eval's orientation errors). */
  all(): StoredImage[] {
    return [...this.images.values()];
  }
  probeBytes(probe: number): number {
    let n = 0;
    for (const img of this.images.values()) if (img.probe === probe) n += img.bytes;
    return n;
  }

  /** Uploads the frame's image, downscales it on the GPU and keeps it under its image id. */
  store(frame: Frame, imageId: number, probe: number, cone: number, distanceMetres = 0): StoredImage {
    const gl = this.gl;
    const { width, height } = frame.image;
    const scale = Math.min(1, this.maxWidth / width);
    const w = Math.max(1, Math.round(width * scale));
    const h = Math.max(1, Math.round(height * scale));
    // A GPU camera image is read directly (and flipped: its rows are bottom-up, stored
    // images top-down); CPU images go through the staging texture first.
    const fromTexture = frame.image.texture;
    if (!fromTexture) this.upload(frame);
    const texture = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, w, h);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D, null);
    // Downscale by a linear blit: for 2x this averages each 2x2 block.
    const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const previousDraw = gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.readFramebuffer);
    gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, fromTexture ?? this.staging, 0);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.drawFramebuffer);
    gl.framebufferTexture2D(gl.DRAW_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    if (fromTexture) gl.blitFramebuffer(0, 0, width, height, 0, h, w, 0, gl.COLOR_BUFFER_BIT, scale === 1 ? gl.NEAREST : gl.LINEAR);
    else gl.blitFramebuffer(0, 0, width, height, 0, 0, w, h, gl.COLOR_BUFFER_BIT, scale === 1 ? gl.NEAREST : gl.LINEAR);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, previousDraw);
    const k = frame.intrinsics;
    // Scaling pixel coordinates by s maps centre c to c s for pixel-corner coordinates.
    const sx = w / width;
    const sy = h / height;
    const image: StoredImage = {
      imageId,
      probe,
      cone,
      distanceMetres,
      texture,
      worldFromCamera: { position: [...frame.worldFromCamera.position], orientation: [...frame.worldFromCamera.orientation] },
      intrinsics: { fx: k.fx * sx, fy: k.fy * sy, cx: k.cx * sx, cy: k.cy * sy, width: w, height: h },
      exposureSeconds: frame.exposure.source === 'unknown' || !(frame.exposure.seconds > 0) ? 1 : frame.exposure.seconds,
      bytes: w * h * 4,
      reportedOrientation: [...frame.worldFromCamera.orientation],
      timestampSeconds: frame.timestampSeconds,
      registration: 'waiting',
      builtOrientation: null,
    };
    this.release(imageId);
    this.images.set(imageId, image);
    this.totalBytes += image.bytes;
    return image;
  }

  /**
   * The frame's image as a GPU texture: a camera texture as it is (rows bottom-up), CPU
   * pixels or a bitmap uploaded to the staging texture (rows top-down). Valid until the
   * next frame.
   */
  frameTexture(frame: Frame): { texture: WebGLTexture; width: number; height: number; flipped: boolean } {
    const { width, height } = frame.image;
    if (frame.image.texture) return { texture: frame.image.texture, width, height, flipped: true };
    this.upload(frame);
    return { texture: this.staging!, width, height, flipped: false };
  }

  /** CPU pixels or a bitmap into the staging texture (full size). */
  private upload(frame: Frame): void {
    const gl = this.gl;
    const { width, height } = frame.image;
    if (this.staged === frame.image && this.staging) return;
    this.staged = frame.image;
    if (!this.staging || this.stagingSize[0] !== width || this.stagingSize[1] !== height) {
      if (this.staging) gl.deleteTexture(this.staging);
      this.staging = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_2D, this.staging);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, width, height);
      this.stagingSize = [width, height];
    }
    gl.bindTexture(gl.TEXTURE_2D, this.staging);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    if (frame.image.bitmap) gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, gl.RGBA, gl.UNSIGNED_BYTE, frame.image.bitmap);
    else if (frame.image.pixels) gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, frame.image.pixels);
    else throw new Error(`frame ${frame.index} has no pixels to store`);
  }

  release(imageId: number): void {
    const img = this.images.get(imageId);
    if (!img) return;
    this.gl.deleteTexture(img.texture);
    this.totalBytes -= img.bytes;
    this.images.delete(imageId);
  }

  /** Frees every kept image of a probe; returns their ids. */
  releaseProbe(probe: number): number[] {
    const ids: number[] = [];
    for (const img of [...this.images.values()]) {
      if (img.probe !== probe) continue;
      ids.push(img.imageId);
      this.release(img.imageId);
    }
    return ids;
  }

  dispose(): void {
    for (const id of [...this.images.keys()]) this.release(id);
    if (this.staging) this.gl.deleteTexture(this.staging);
    this.gl.deleteFramebuffer(this.readFramebuffer);
    this.gl.deleteFramebuffer(this.drawFramebuffer);
  }
}
