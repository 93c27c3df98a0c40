// Constants shared by TypeScript and GLSL, defined once here and injected into every
// shader as #defines by the program loader (shaderSource.ts). A program can add its
// own (for example the core's enum values: the object renderer passes AlphaMode).
import { CUBE_FACE_AXES } from '../common/cubeFaces';
import { COMPACT_SOURCE_COUNT, COMPACT_SOURCE_MAX_SPREAD_TEXELS, COMPACT_SOURCE_POINT_WIDENING, COMPACT_SOURCE_SIGMA_POINT_LIMIT, COMPACT_SOURCE_SPREAD_WIDENING, COMPACT_SOURCE_THRESHOLD_OVER_MEAN, COMPACT_SOURCE_TILES, LOBE_NORMALISATION_SAMPLES, LOBE_NORMALISATION_TABLE } from '../common/compactSources';
import { GROUND_SHADOW_DIRECTIONS, GROUND_SHADOW_DISPLAY_GAMMA, groundShadowDirections } from '../common/groundShadow';
import { LUMINANCE_WEIGHTS } from '../common/luminance';
import { LOBE_SPREAD_SAMPLES, LOBE_SPREAD_TABLE } from '../common/specularLod';

/** Vertex attribute locations of the object renderer (pbrObject.vert uses the defines). */
export const ATTRIBUTE = { position: 0, normal: 1, tangent: 2, texcoord: 3, texcoord1: 4, color: 5 } as const;

export type ShaderDefines = Readonly<Record<string, string | number>>;

const vec3 = (v: readonly number[]) => `vec3(${v.map((x) => x.toFixed(1)).join(', ')})`;
const faceTable = (pick: (f: (typeof CUBE_FACE_AXES)[number]) => readonly number[]) => `vec3[6](${CUBE_FACE_AXES.map((f) => vec3(pick(f))).join(', ')})`;

export const SHADER_CONSTANTS: ShaderDefines = {
  CUBE_FACE_MAJOR: faceTable((f) => f.major),
  CUBE_FACE_S_AXIS: faceTable((f) => f.sAxis),
  CUBE_FACE_T_AXIS: faceTable((f) => f.tAxis),
  ATTRIBUTE_POSITION: ATTRIBUTE.position,
  ATTRIBUTE_NORMAL: ATTRIBUTE.normal,
  ATTRIBUTE_TANGENT: ATTRIBUTE.tangent,
  ATTRIBUTE_TEXCOORD: ATTRIBUTE.texcoord,
  ATTRIBUTE_TEXCOORD1: ATTRIBUTE.texcoord1,
  ATTRIBUTE_COLOR: ATTRIBUTE.color,
  LOBE_SPREAD_SAMPLES,
  LOBE_SPREAD_TABLE: `float[${LOBE_SPREAD_SAMPLES}](${LOBE_SPREAD_TABLE.map((v) => v.toExponential(8)).join(', ')})`,
  LUMINANCE_WEIGHTS: `vec3(${LUMINANCE_WEIGHTS.join(', ')})`,
  COMPACT_SOURCE_COUNT,
  COMPACT_SOURCE_TILES,
  COMPACT_SOURCE_THRESHOLD_OVER_MEAN: COMPACT_SOURCE_THRESHOLD_OVER_MEAN.toFixed(1),
  COMPACT_SOURCE_MAX_SPREAD_TEXELS: COMPACT_SOURCE_MAX_SPREAD_TEXELS.toFixed(2),
  COMPACT_SOURCE_SPREAD_WIDENING: COMPACT_SOURCE_SPREAD_WIDENING.toFixed(4),
  COMPACT_SOURCE_SIGMA_POINT_LIMIT: COMPACT_SOURCE_SIGMA_POINT_LIMIT.toFixed(1),
  COMPACT_SOURCE_POINT_WIDENING: COMPACT_SOURCE_POINT_WIDENING.toFixed(4),
  LOBE_NORMALISATION_SAMPLES,
  LOBE_NORMALISATION_TABLE: `float[${LOBE_NORMALISATION_SAMPLES}](${LOBE_NORMALISATION_TABLE.map((v) => v.toExponential(8)).join(', ')})`,
  GROUND_SHADOW_DIRECTIONS,
  GROUND_SHADOW_DIRECTION_TABLE: `vec3[${GROUND_SHADOW_DIRECTIONS}](${groundShadowDirections().map((d) => `vec3(${d.map((x) => x.toExponential(8)).join(', ')})`).join(', ')})`,
  GROUND_SHADOW_DISPLAY_GAMMA: GROUND_SHADOW_DISPLAY_GAMMA.toFixed(2),
};
