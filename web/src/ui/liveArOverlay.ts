// The live AR DOM overlay's drawing: the capture progress line, the lighting line and a
// map of the probe grid around the user (green: built), the user (blue) and the object
// (yellow). Plain data in, DOM out; the session wiring is app/liveArUi.ts.

export interface OverlayStatus {
  probe: number;
  readyCones: number;
  builtProbes: number;
  kept: number;
  cameraFrames: number;
  placed: boolean;
  hit: boolean;
  lighting: string;
  /** What fills the directions the capture has not seen (CaptureSession.fillDescription). */
  fill: string;
  /** The pose-drift correction's state (CaptureSession.driftDescription). */
  drift: string;
  /** Where the object's probe lacks data, as a hint (app/guidance.ts). */
  hint: string;
  recording: { frames: number; writtenBytes: number } | null;
  user: [number, number];
  object: [number, number] | null;
  probes: ReadonlyArray<{ x: number; z: number; built: boolean }>;
  spacingMetres: number;
}

export function progressText(s: OverlayStatus, method: string): string {
  return `${method} capture · probe ${s.probe < 0 ? '-' : s.probe}: ${s.readyCones}/54 cones ready · ${s.builtProbes} built · ${s.kept} kept of ${s.cameraFrames} camera frames${s.placed ? '' : s.hit ? ' · tap or Place to put the object' : ' · looking for a surface…'}`;
}

export function lightingText(s: OverlayStatus): string {
  return `lighting: ${s.lighting} · ${s.fill} · ${s.drift} · hint: ${s.hint}${s.recording ? ` · recording ${s.recording.frames} frames, ${(s.recording.writtenBytes / 1e6).toFixed(1)} MB` : ''}`;
}

export function drawProbeMap(canvas: HTMLCanvasElement, s: OverlayStatus): void {
  const ctx = canvas.getContext('2d');
  if (!ctx) return;
  const spacing = s.spacingMetres;
  const w = canvas.width;
  const scale = w / (6 * spacing); // 6 cells across, centred on the user
  const [ux, uz] = s.user;
  const toPx = (x: number, z: number): [number, number] => [w / 2 + (x - ux) * scale, w / 2 + (z - uz) * scale];
  ctx.clearRect(0, 0, w, w);
  for (const p of s.probes) {
    const [x, y] = toPx(p.x, p.z);
    ctx.fillStyle = p.built ? 'rgba(80, 200, 120, 0.8)' : 'rgba(255, 255, 255, 0.35)';
    ctx.fillRect(x - (spacing * scale) / 2 + 1, y - (spacing * scale) / 2 + 1, spacing * scale - 2, spacing * scale - 2);
  }
  if (s.object) {
    const [x, y] = toPx(s.object[0], s.object[1]);
    ctx.fillStyle = '#ffcc33';
    ctx.beginPath();
    ctx.arc(x, y, 5, 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.fillStyle = '#4aa3ff';
  ctx.beginPath();
  ctx.arc(w / 2, w / 2, 4, 0, 2 * Math.PI);
  ctx.fill();
}
