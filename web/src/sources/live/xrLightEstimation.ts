// WebXR light estimation (Lighting Estimation API Level 1) for the capture, in the
// capture's reference space. What the platform gives:
//   - per frame (getLightEstimate): SH9 radiance (27 floats; only the first term is
//     guaranteed), primaryLightDirection (towards the light) and primaryLightIntensity
//     (RGB; {0, 0, 0} when there is no estimate);
//   - when it changes (the probe's 'reflectionchange'; in Chrome at most once a second,
//     16 x 16 per face): a reflection cube map through XRWebGLBinding
//     getReflectionCubeMap, 'rgba16f' when the session's preferredReflectionFormat says
//     so, else 'srgba8' (an SRGB8_ALPHA8 texture).
// All of it is relative to XRLightProbe.probeSpace: the estimate is rotated into the
// capture's space by the probe space's pose there (frame.getPose), identity when the
// platform gives none. Chrome's probe space is aligned with the local space, so on a
// phone this is usually (near) identity; it is not assumed.
import { rotateSh9 } from '../../common/sh9';

// Light estimation (not in @types/webxr yet).
export interface XRLightProbeLike extends EventTarget {
  readonly probeSpace?: XRSpace;
}
export interface XRLightEstimateLike {
  readonly sphericalHarmonicsCoefficients: Float32Array;
  readonly primaryLightDirection?: DOMPointReadOnly;
  readonly primaryLightIntensity?: DOMPointReadOnly;
}
type SessionWithLight = XRSession & {
  requestLightProbe?: (o?: { reflectionFormat?: string }) => Promise<XRLightProbeLike>;
  readonly preferredReflectionFormat?: string;
};
type FrameWithLight = XRFrame & { getLightEstimate?: (p: XRLightProbeLike) => XRLightEstimateLike | null };
interface ReflectionBinding {
  getReflectionCubeMap(probe: XRLightProbeLike): WebGLTexture | null;
}

/** The platform's estimate in the capture's space. */
export interface LiveLightEstimate {
  /** SH9 radiance, 27 floats, coefficient-major RGB. */
  sh: Float32Array;
  /** Its main light, or null (intensity 0: none estimated). */
  mainLight: { directionToLight: [number, number, number]; intensity: [number, number, number] } | null;
  /** Capture-space direction -> probe space (3 x 3, column-major): for the reflection cube. */
  probeFromCapture: Float32Array;
}

const IDENTITY3 = Float32Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);

export class XrLightEstimation {
  private reflectionChanged = true;
  private binding: ReflectionBinding | null;
  /** The reflection format asked for ('rgba16f' or 'srgba8'), for the overlay. */
  readonly reflectionFormat: string;

  private constructor(
    private readonly session: XRSession,
    private readonly probe: XRLightProbeLike,
    gl: WebGL2RenderingContext,
    reflectionFormat: string,
  ) {
    this.reflectionFormat = reflectionFormat;
    this.binding = XrLightEstimation.bind(session, gl);
    probe.addEventListener('reflectionchange', () => (this.reflectionChanged = true));
  }

  /** The session's light probe, or null where light estimation is not offered or not granted. */
  static async request(session: XRSession, gl: WebGL2RenderingContext): Promise<XrLightEstimation | null> {
    const s = session as SessionWithLight;
    if (!s.requestLightProbe) return null;
    // rgba16f only where the session prefers it (the spec refuses it otherwise).
    const reflectionFormat = s.preferredReflectionFormat === 'rgba16f' ? 'rgba16f' : 'srgba8';
    try {
      return new XrLightEstimation(session, await s.requestLightProbe.call(session, { reflectionFormat }), gl, reflectionFormat);
    } catch {
      return null;
    }
  }

  private static bind(session: XRSession, gl: WebGL2RenderingContext): ReflectionBinding | null {
    const Binding = (globalThis as unknown as { XRWebGLBinding?: new (s: XRSession, gl: WebGL2RenderingContext) => Partial<ReflectionBinding> }).XRWebGLBinding;
    if (!Binding) return null;
    try {
      const b = new Binding(session, gl);
      return typeof b.getReflectionCubeMap === 'function' ? (b as ReflectionBinding) : null;
    } catch {
      return null;
    }
  }

  /** After a lost context: a binding on the restored context, and the cube asked for again. */
  rebind(gl: WebGL2RenderingContext): void {
    this.binding = XrLightEstimation.bind(this.session, gl);
    this.reflectionChanged = true;
  }

  /** This frame's estimate in the capture's space, or null (none yet, or not finite). */
  estimate(frame: XRFrame, space: XRReferenceSpace): LiveLightEstimate | null {
    const get = (frame as FrameWithLight).getLightEstimate;
    const e = get?.call(frame, this.probe);
    if (!e) return null;
    const sh = e.sphericalHarmonicsCoefficients;
    if (sh.length !== 27 || !Array.from(sh).every(Number.isFinite)) return null;
    const probeFromCapture = this.probeFromCapture(frame, space);
    const rotated = probeFromCapture === IDENTITY3 ? Float32Array.from(sh) : rotateSh9(sh, probeFromCapture);
    return { sh: rotated, mainLight: mainLightOf(e, probeFromCapture), probeFromCapture };
  }

  /** The reflection cube map when it changed since last taken (a texture of the session's context), else null. */
  takeReflection(): WebGLTexture | null {
    if (!this.reflectionChanged || !this.binding) return null;
    const texture = this.binding.getReflectionCubeMap(this.probe);
    if (texture) this.reflectionChanged = false;
    return texture;
  }

  /** R^T of the probe space's pose in the capture's space (identity without a pose). */
  private probeFromCapture(frame: XRFrame, space: XRReferenceSpace): Float32Array {
    const probeSpace = this.probe.probeSpace;
    const pose = probeSpace ? frame.getPose(probeSpace, space) : null;
    const m = pose?.transform.matrix;
    if (!m || !Array.from(m).every(Number.isFinite)) return IDENTITY3;
    // m (column-major 4 x 4) maps probe space into capture space; its rotation's transpose maps back.
    return Float32Array.of(m[0]!, m[4]!, m[8]!, m[1]!, m[5]!, m[9]!, m[2]!, m[6]!, m[10]!);
  }
}

/** The main light in the capture's space, or null when the platform gives none (intensity 0, or not finite). */
export function mainLightOf(e: XRLightEstimateLike, probeFromCapture: ArrayLike<number>): LiveLightEstimate['mainLight'] {
  const d = e.primaryLightDirection;
  const i = e.primaryLightIntensity;
  if (!d || !i) return null;
  const intensity: [number, number, number] = [i.x, i.y, i.z];
  const dir = [d.x, d.y, d.z];
  if (![...intensity, ...dir].every(Number.isFinite) || !(Math.max(...intensity) > 0)) return null;
  // probe -> capture is the transpose of probeFromCapture.
  const r = probeFromCapture;
  const c = [0, 1, 2].map((row) => r[row * 3]! * dir[0]! + r[row * 3 + 1]! * dir[1]! + r[row * 3 + 2]! * dir[2]!);
  const len = Math.hypot(c[0]!, c[1]!, c[2]!);
  if (!(len > 0)) return null;
  return { directionToLight: [c[0]! / len, c[1]! / len, c[2]! / len], intensity };
}
