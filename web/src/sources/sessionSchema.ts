// Session format v1: the manifest's schema (zod) and the checks a schema cannot
// express. See session-format-v1.md beside this file.
//
// zod was chosen over a hand-written validator because it gives the TypeScript
// types from the same definition, precise paths in its errors, and a JSON Schema
// export (sessionJsonSchema) for tools outside this code base.
import { z } from 'zod';
import { RESPONSE_NAMES } from '../common/cameraResponse';

// zod compiles faster validators with new Function when it may; the app's CSP has no
// 'unsafe-eval' (contentSecurityPolicy.ts), so it is told not to try (its probe would
// be reported as a violation).
z.config({ jitless: true });

export const SESSION_FORMAT = 'lumicap-session';
export const SESSION_VERSION = 1;
/** Sessions larger than this are refused before any image is touched. */
export const MAX_FRAMES = 200_000;
export const MAX_IMAGE_SIDE = 16384;
/** A ground-truth panorama is named by its file name in data/hdri/, never a path. */
export const PANORAMA_NAME_PATTERN = /^[\w-][\w.-]*\.hdr$/;

const finite = z.number().refine(Number.isFinite, 'must be a finite number');
// Pose components accept any JSON number here (1e999 parses to Infinity) so that the
// semantic check can say which frame's pose is bad and why, rather than a type error.
const anyNumber = z.custom<number>((v) => typeof v === 'number', 'must be a number');
const vec3 = z.tuple([anyNumber, anyNumber, anyNumber]);
const quat = z.tuple([anyNumber, anyNumber, anyNumber, anyNumber]);

export const intrinsicsSchema = z.object({
  fx: z.number(),
  fy: z.number(),
  cx: z.number(),
  cy: z.number(),
  width: z.number().int(),
  height: z.number().int(),
});

const exposureSchema = z.object({
  seconds: z.number(),
  iso: z.number(),
  source: z.enum(['metadata', 'requested', 'unknown']),
});

const responseTable = z.array(finite).length(256);
export const cameraResponseSchema = z.discriminatedUnion('kind', [
  z.object({
    kind: z.literal('table'),
    /** Linear relative exposure for each 8-bit code value, per channel (f^-1). */
    inverse: z.object({ r: responseTable, g: responseTable, b: responseTable }),
  }),
  z.object({ kind: z.literal('named'), name: z.enum(RESPONSE_NAMES) }),
]);

const imagePath = z.string().min(1).max(512);

export const frameEntrySchema = z.object({
  t: z.number(),
  image: imagePath,
  position: vec3,
  orientation: quat,
  exposure: exposureSchema,
  intrinsics: intrinsicsSchema.optional(),
});

export const groundTruthSchema = z.object({
  panorama: z.object({ name: z.string().max(128).regex(PANORAMA_NAME_PATTERN, 'must be the file name of a fetched panorama (letters, digits, . _ -, ending .hdr)'), sha256: z.string().regex(/^[0-9a-f]{64}$/) }),
  /** Radiance units -> linear sensor exposure: sensor = radiance * seconds * radianceScale. */
  radianceScale: finite,
  response: z.enum(RESPONSE_NAMES),
  poses: z.array(z.object({ position: vec3, orientation: quat })),
  exposureSeconds: z.array(finite),
});

export const manifestSchema = z.object({
  format: z.literal(SESSION_FORMAT),
  version: z.number().int(),
  createdBy: z.string(),
  createdAt: z.string().optional(),
  device: z.object({
    description: z.string(),
    capabilities: z.object({ canSetExposure: z.boolean(), knowsResponse: z.boolean() }),
    /** Live sessions: whether a getUserMedia camera track offered manual exposure (not used yet). */
    exposureControl: z
      .object({
        status: z.enum(['manual-available', 'no-manual-mode', 'no-camera-api', 'denied', 'error']),
        exposureTime: z.object({ min: finite, max: finite, step: finite }).optional(),
        detail: z.string().optional(),
      })
      .optional(),
  }),
  intrinsics: intrinsicsSchema,
  cameraResponse: cameraResponseSchema.nullable(),
  calibration: z
    .object({ images: z.array(z.object({ image: imagePath, exposureSeconds: finite })) })
    .optional(),
  frames: z.array(frameEntrySchema),
  groundTruth: groundTruthSchema.optional(),
});

export type SessionManifest = z.infer<typeof manifestSchema>;
export type FrameEntry = z.infer<typeof frameEntrySchema>;
export type CameraResponse = z.infer<typeof cameraResponseSchema>;

export function sessionJsonSchema(): unknown {
  return z.toJSONSchema(manifestSchema, {
    unrepresentable: 'any',
    // Pose components are "any number" (see anyNumber): plain numbers in JSON Schema.
    override: (ctx) => {
      if ((ctx.zodSchema as { _zod: { def: { type: string } } })._zod.def.type === 'custom') ctx.jsonSchema.type = 'number';
    },
  });
}
