// Node stand-in for the browser's image decoder in unit tests: jpeg-js, a pure-JS
// JPEG codec (the browser path uses createImageBitmap).
import jpeg from 'jpeg-js';
import type { ImageDecoder } from '../../../web/src/sources/sessionReader';

export const decodeWithJpegJs: ImageDecoder = async (bytes) => {
  const img = jpeg.decode(bytes, { useTArray: true, formatAsRGBA: true });
  return { width: img.width, height: img.height, pixels: new Uint8Array(img.data) };
};
