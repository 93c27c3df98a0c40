// A lost WebGL context (GPU reset, too many contexts, WEBGL_lose_context) is restored:
// the page keeps running; `lost` pauses what draws, and `restored` makes every GPU
// object again (built probes come back from their CPU copies).
export interface ContextLossHandlers {
  lost(): void;
  restored(): Promise<void>;
  failed(message: string): void;
}

export function watchContextLoss(canvas: HTMLCanvasElement | OffscreenCanvas, handlers: ContextLossHandlers): void {
  canvas.addEventListener?.('webglcontextlost', (e) => {
    e.preventDefault(); // asks the browser to restore the context
    handlers.lost();
  });
  canvas.addEventListener?.('webglcontextrestored', () => {
    handlers.restored().catch((err: Error) => handlers.failed(`could not restore the GPU state: ${err.message}`));
  });
}
