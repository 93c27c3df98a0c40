// What the capture and IBL passes need from WebGL2: float render targets that can be
// blended (HDR accumulation) and linearly filtered (prefiltering).
export const REQUIRED_EXTENSIONS = ['EXT_color_buffer_float', 'EXT_float_blend', 'OES_texture_float_linear'] as const;

export interface GpuCapabilities {
  webgl2: boolean;
  extensions: Record<string, boolean>;
  renderer: string;
  maxTextureSize: number;
  maxCubeMapSize: number;
  missing: string[];
}

export function probeGpu(gl: WebGL2RenderingContext | null): GpuCapabilities {
  if (!gl) {
    return { webgl2: false, extensions: {}, renderer: 'none', maxTextureSize: 0, maxCubeMapSize: 0, missing: ['WebGL2', ...REQUIRED_EXTENSIONS] };
  }
  const extensions: Record<string, boolean> = {};
  for (const name of REQUIRED_EXTENSIONS) extensions[name] = gl.getExtension(name) !== null;
  const debugInfo = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = String(gl.getParameter(debugInfo ? debugInfo.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  return {
    webgl2: true,
    extensions,
    renderer,
    maxTextureSize: Number(gl.getParameter(gl.MAX_TEXTURE_SIZE)),
    maxCubeMapSize: Number(gl.getParameter(gl.MAX_CUBE_MAP_TEXTURE_SIZE)),
    missing: REQUIRED_EXTENSIONS.filter((n) => !extensions[n]),
  };
}
