// KTX 2.0 cube maps (Khronos KTX 2.0 specification), written with ktx-parse (Don
// McCurdy's reader/writer, the one three.js vendors for KTX2Loader and KTX2Exporter;
// three.js's KTX2Exporter writes one 2D level only, not a cube with mips).
// Format VK_FORMAT_R16G16B16A16_SFLOAT, six faces in the OpenGL / Vulkan order and
// orientation (+X, -X, +Y, -Y, +Z, -Z; a face's first row is its t = -1 row), so the
// probe's RGBA16F texels are written bit for bit.
import { floatToHalf } from '../common/half';
import {
  KHR_DF_CHANNEL_RGBSDA_ALPHA,
  KHR_DF_CHANNEL_RGBSDA_BLUE,
  KHR_DF_CHANNEL_RGBSDA_GREEN,
  KHR_DF_CHANNEL_RGBSDA_RED,
  KHR_DF_MODEL_RGBSDA,
  KHR_DF_PRIMARIES_BT709,
  KHR_DF_SAMPLE_DATATYPE_FLOAT,
  KHR_DF_SAMPLE_DATATYPE_SIGNED,
  KHR_DF_TRANSFER_LINEAR,
  KHR_SUPERCOMPRESSION_NONE,
  VK_FORMAT_R16G16B16A16_SFLOAT,
  createDefaultContainer,
  write,
} from 'ktx-parse';

/** One mip level of a cube: six size x size float RGBA faces. */
export interface CubeLevel {
  size: number;
  faces: readonly Float32Array[];
}

function halfBytes(levels: CubeLevel): Uint8Array<ArrayBuffer> {
  const texels = levels.size * levels.size * 4;
  const out = new Uint16Array(texels * 6);
  levels.faces.forEach((face, f) => {
    if (face.length !== texels) throw new Error(`face ${f} of a ${levels.size}-texel level has ${face.length / 4} texels`);
    for (let k = 0; k < texels; k++) out[f * texels + k] = floatToHalf(face[k]!);
  });
  return new Uint8Array(out.buffer);
}

/**
 * A KTX2 RGBA16F cube of mip levels (level l is size >> l), with string metadata
 * (key/value data; keys not starting with "KTX" are the writer's own).
 */
export function encodeKtx2Cube(levels: readonly CubeLevel[], metadata: Record<string, string> = {}): Uint8Array {
  if (levels.length === 0) throw new Error('a KTX2 cube needs at least one level');
  const base = levels[0]!.size;
  levels.forEach((l, i) => {
    if (l.size !== Math.max(1, base >> i)) throw new Error(`level ${i} is ${l.size} texels, a mip chain needs ${Math.max(1, base >> i)}`);
  });
  const c = createDefaultContainer();
  c.vkFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
  c.typeSize = 2;
  c.pixelWidth = base;
  c.pixelHeight = base;
  c.pixelDepth = 0;
  c.layerCount = 0;
  c.faceCount = 6;
  c.levelCount = levels.length;
  c.supercompressionScheme = KHR_SUPERCOMPRESSION_NONE;
  c.levels = levels.map((l) => {
    const levelData = halfBytes(l);
    return { levelData, uncompressedByteLength: levelData.byteLength };
  });
  // The data format descriptor of a 4 x 16-bit signed float texel (KTX 2.0 section 3.10;
  // Khronos Data Format 1.3, float samples carry the float bits of -1 and 1 as bounds).
  const dfd = c.dataFormatDescriptor[0]!;
  dfd.colorModel = KHR_DF_MODEL_RGBSDA;
  dfd.colorPrimaries = KHR_DF_PRIMARIES_BT709;
  dfd.transferFunction = KHR_DF_TRANSFER_LINEAR;
  dfd.flags = 0;
  dfd.texelBlockDimension = [0, 0, 0, 0];
  dfd.bytesPlane = [8, 0, 0, 0, 0, 0, 0, 0];
  const floatBits = (v: number) => new Int32Array(new Float32Array([v]).buffer)[0]!;
  dfd.samples = [KHR_DF_CHANNEL_RGBSDA_RED, KHR_DF_CHANNEL_RGBSDA_GREEN, KHR_DF_CHANNEL_RGBSDA_BLUE, KHR_DF_CHANNEL_RGBSDA_ALPHA].map((channel, i) => ({
    bitOffset: 16 * i,
    bitLength: 15,
    channelType: channel | KHR_DF_SAMPLE_DATATYPE_FLOAT | KHR_DF_SAMPLE_DATATYPE_SIGNED,
    samplePosition: [0, 0, 0, 0],
    sampleLower: floatBits(-1),
    sampleUpper: floatBits(1),
  }));
  c.keyValue = { KTXorientation: 'rd', ...metadata };
  return write(c);
}
