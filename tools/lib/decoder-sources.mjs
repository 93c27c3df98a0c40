// The upstream mesh decoders' sources for the wasm core and the ASan/libFuzzer build:
// Debian's source packages of Draco (KHR_draco_mesh_compression) and meshoptimizer
// (EXT_meshopt_compression), the same versions as the libdraco-dev and
// libmeshoptimizer-dev binaries the native build links. CMakeLists.txt compiles them
// from cacheRoot/src/<package>/<package>-src.
import path from 'node:path';
import { cacheRoot } from './common.mjs';
import { debianSource } from './debian-source.mjs';

export const DECODER_SOURCE_PACKAGES = ['draco', 'meshoptimizer'];

export async function unpackDecoderSources() {
  return DECODER_SOURCE_PACKAGES.map((pkg) => `${pkg} ${debianSource(pkg, path.join(cacheRoot, 'src', pkg)).version}`).join(', ');
}
