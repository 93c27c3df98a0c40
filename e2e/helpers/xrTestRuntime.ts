// Test-only WebXR runtime for the live AR e2e tests, injected into the page before the
// app loads (bundled by bundleXrRuntime.ts): IWER emulating a phone (one view, immersive-
// ar, hit test, anchors, DOM overlay), a floor for its hit test, and a small camera-
// access shim IWER lacks: every view gets a `camera`, and XRWebGLBinding.getCameraImage
// returns a texture (in the app's context) rendered by the synthetic camera from a
// fetched panorama at the view's current pose (lumicap's own synthetic camera pass,
// bundled into this script: the app's page has no test hooks). The camera is a phone's:
// auto-exposure follows the view's mean brightness (the synthetic camera's metering, with
// its lag) through an S-shaped response, and the page is told neither. The app's live
// code runs unchanged.
import { XRDevice, XRView, XRWebGLBinding } from 'iwer';
import { type Panorama, decodeHdr } from '../../web/src/common/panorama';
import { GpuContext } from '../../web/src/gpu/gpuContext';
import type { ResponseName } from '../../web/src/common/cameraResponse';
import { type PlannedFrame, autoExposureStep, meteredExposure } from '../../web/src/sources/synthetic/plan';
import { SyntheticCameraPass } from '../../web/src/sources/synthetic/syntheticCamera';

type Vec = [number, number, number];
interface XrTestControls {
  ready: boolean;
  device: XRDevice;
  cameraImages: number;
  /** The look-around the device follows: seconds since the session began -> yaw, pitch. */
  startLookAround(): void;
  panorama: string;
  camera: typeof CAMERA;
  /** The exposure of the last camera image (seconds): what the page is not told. */
  lastExposureSeconds: number;
}

const CAMERA = { width: 320, height: 240, radianceScale: 100, response: 'lumicap-s-curve' as ResponseName, iso: 100 };
const params = new URLSearchParams(location.search);
const mode = params.get('xrtest') ?? 'camera'; // camera | no-camera | deny

const device = new XRDevice(
  {
    name: 'lumicap test phone',
    controllerConfig: undefined,
    supportedSessionModes: ['inline', 'immersive-ar'],
    supportedFeatures: ['viewer', 'local', 'local-floor', 'hit-test', 'dom-overlay', 'anchors'],
    supportedFrameRates: [30],
    isSystemKeyboardSupported: false,
    internalNominalFrameRate: 30,
    environmentBlendModes: { 'immersive-ar': 'alpha-blend' as never },
    interactionMode: 'screen-space' as never,
    userAgent: navigator.userAgent,
  },
  { stereoEnabled: false, fovy: (48 * Math.PI) / 180 },
);
device.installRuntime({ forceInstall: true });
device.position.set(0, 1.5, 0);

if (mode === 'deny') {
  // A user who refuses the AR permission prompt.
  const xr = navigator.xr as XRSystem;
  xr.requestSession = () => Promise.reject(new DOMException('The user denied permission.', 'NotAllowedError'));
}

// The floor (y = 0) as IWER's synthetic environment: ray matrices map -Z to the ray.
device.installSEM(
  class {
    version = 'lumicap-test-floor';
    planesVisible = false;
    boundingBoxesVisible = false;
    meshesVisible = false;
    environmentCanvas = document.createElement('canvas');
    trackedPlanes = new Set();
    trackedMeshes = new Set();
    render(): void {}
    loadEnvironment(): void {}
    loadDefaultEnvironment(): void {}
    deleteAll(): void {}
    computeDepthBuffer() {
      return null;
    }
    computeHitTestResults(m: Float32Array): Float32Array[] {
      const o: Vec = [m[12]!, m[13]!, m[14]!];
      const d: Vec = [-m[8]!, -m[9]!, -m[10]!];
      if (d[1] >= -1e-3) return [];
      const s = -o[1] / d[1];
      const hit = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, o[0] + s * d[0], 0, o[2] + s * d[2], 1]);
      return [hit];
    }
  } as never,
);

const controls: XrTestControls = {
  ready: false,
  device,
  cameraImages: 0,
  panorama: params.get('xrpano') ?? 'lebombo_1k.hdr',
  camera: CAMERA,
  lastExposureSeconds: 0,
  startLookAround() {
    const t0 = performance.now();
    const step = () => {
      const t = (performance.now() - t0) / 1000;
      // Turning on the spot (about 20 deg/s) while looking up and down: a person
      // looking around a room, as the synthetic look-around trajectory does.
      const yaw = 0.35 * t;
      const pitch = -0.35 + 0.55 * Math.sin(0.45 * t);
      const cy = Math.cos(yaw / 2), sy = Math.sin(yaw / 2), cp = Math.cos(pitch / 2), sp = Math.sin(pitch / 2);
      // q = yaw about +Y, then pitch about +X.
      device.quaternion.set(cy * sp, sy * cp, -sy * sp, cy * cp);
      requestAnimationFrame(step);
    };
    step();
  },
};
(window as unknown as { __xrTest: XrTestControls }).__xrTest = controls;

if (mode === 'camera') {
  const views = new WeakMap<object, XRView>();
  Object.defineProperty(XRView.prototype, 'camera', {
    configurable: true,
    get(this: XRView) {
      const camera = { width: CAMERA.width, height: CAMERA.height };
      views.set(camera, this);
      return camera;
    },
  });
  let pano: Panorama | null = null;
  const ae = { seconds: 0, at: null as number | null };
  (async () => {
    pano = decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${controls.panorama}`)).arrayBuffer()));
    controls.ready = true;
  })();
  // IWER's binding forgets the WebGL context it was made with: keep it, the camera image
  // must be a texture of that context.
  const contexts = new WeakMap<object, WebGL2RenderingContext>();
  const renderers = new WeakMap<WebGL2RenderingContext, { pass: SyntheticCameraPass; texture: WebGLTexture }>();
  class CameraBinding extends XRWebGLBinding {
    constructor(session: XRSession, gl: WebGL2RenderingContext) {
      super(session as never, gl as never);
      contexts.set(this, gl);
    }
    getCameraImage(camera: object): WebGLTexture | null {
      const view = views.get(camera);
      const gl = contexts.get(this);
      if (!view || !gl || !pano || gl.isContextLost()) return null;
      let r = renderers.get(gl);
      if (!r) {
        const texture = gl.createTexture()!;
        const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
        gl.bindTexture(gl.TEXTURE_2D, texture);
        gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, CAMERA.width, CAMERA.height);
        gl.bindTexture(gl.TEXTURE_2D, previous);
        r = { pass: new SyntheticCameraPass(new GpuContext(gl), pano, CAMERA.width, CAMERA.height), texture };
        renderers.set(gl, r);
      }
      const p = view.transform.position;
      const q = view.transform.orientation;
      const pose = { position: [p.x, p.y, p.z] as Vec, orientation: [q.x, q.y, q.z, q.w] as [number, number, number, number] };
      const m = view.projectionMatrix;
      const intrinsics = { fx: (m[0]! * CAMERA.width) / 2, fy: (m[5]! * CAMERA.height) / 2, cx: ((1 - m[8]!) * CAMERA.width) / 2, cy: ((1 + m[9]!) * CAMERA.height) / 2, width: CAMERA.width, height: CAMERA.height };
      // Auto-exposure: towards the metered target with a first-order lag in log time, as
      // the synthetic sessions' camera (sources/synthetic/plan.ts).
      const now = performance.now() / 1000;
      const target = meteredExposure(pano, pose, intrinsics, CAMERA.radianceScale);
      ae.seconds = ae.at === null ? target : autoExposureStep(ae.seconds, target, Math.max(0, now - ae.at));
      ae.at = now;
      controls.lastExposureSeconds = ae.seconds;
      const planned: PlannedFrame = { index: controls.cameraImages, timestampSeconds: 0, truePose: pose, reportedPose: pose, exposureSeconds: ae.seconds, exposureSource: 'unknown', iso: CAMERA.iso };
      const topDown = r.pass.render(planned, { intrinsics, response: CAMERA.response, radianceScale: CAMERA.radianceScale, noise: true, seed: 1 });
      // GL convention for the camera texture: rows bottom-up.
      const rows = new Uint8Array(topDown.length);
      const stride = CAMERA.width * 4;
      for (let y = 0; y < CAMERA.height; y++) rows.set(topDown.subarray((CAMERA.height - 1 - y) * stride, (CAMERA.height - y) * stride), y * stride);
      const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
      gl.bindTexture(gl.TEXTURE_2D, r.texture);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, CAMERA.width, CAMERA.height, gl.RGBA, gl.UNSIGNED_BYTE, rows);
      gl.bindTexture(gl.TEXTURE_2D, previous);
      controls.cameraImages++;
      return r.texture;
    }
  }
  (globalThis as unknown as { XRWebGLBinding: typeof CameraBinding }).XRWebGLBinding = CameraBinding;
}
