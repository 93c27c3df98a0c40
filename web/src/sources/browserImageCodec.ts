// Image decoding and encoding with the browser's own codecs (createImageBitmap,
// OffscreenCanvas.convertToBlob): no image decoding in wasm or JS by hand.
import type { FrameImage } from './frame';
import type { ImageDecoder, ImageMimeType } from './sessionReader';

export const decodeWithBrowser: ImageDecoder = async (bytes: Uint8Array, mimeType: ImageMimeType): Promise<FrameImage> => {
  const bitmap = await createImageBitmap(new Blob([bytes as BlobPart], { type: mimeType }), { premultiplyAlpha: 'none', colorSpaceConversion: 'none' });
  return { width: bitmap.width, height: bitmap.height, bitmap };
};

/** JPEG or PNG bytes to RGBA8 pixels (top row first), through a 2D canvas without colour conversion. */
export async function pixelsWithBrowser(bytes: Uint8Array, mimeType: ImageMimeType): Promise<{ rgba: Uint8Array; width: number; height: number }> {
  const { bitmap, width, height } = await decodeWithBrowser(bytes, mimeType);
  const canvas = new OffscreenCanvas(width, height);
  const ctx = canvas.getContext('2d');
  if (!ctx || !bitmap) throw new Error('no 2D canvas to read image pixels with');
  ctx.drawImage(bitmap, 0, 0);
  bitmap.close();
  return { rgba: new Uint8Array(ctx.getImageData(0, 0, width, height).data.buffer), width, height };
}

/** RGBA8 (top row first) to JPEG or PNG bytes. */
export async function encodeWithBrowser(rgba: Uint8Array, width: number, height: number, mimeType: ImageMimeType, quality: number): Promise<Uint8Array> {
  const canvas = new OffscreenCanvas(width, height);
  const ctx = canvas.getContext('2d');
  if (!ctx) throw new Error('no 2D canvas to encode images with');
  const pixels = new Uint8ClampedArray(rgba.length);
  pixels.set(rgba);
  ctx.putImageData(new ImageData(pixels, width, height), 0, 0);
  const blob = await canvas.convertToBlob({ type: mimeType, quality });
  return new Uint8Array(await blob.arrayBuffer());
}
