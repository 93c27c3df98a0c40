// OpenCV 4.6.0 for WebAssembly from Debian's source package, plus zlib for wasm
// (Debian's OpenCV source ships no bundled zlib). Installed into a cache folder keyed
// by versions and flags, so later runs and CI on the same machine reuse it.
import fs from 'node:fs';
import path from 'node:path';
import { StepError, cacheRoot, emEnv, run, runLogged, sha256String, which } from './common.mjs';
import { debianSource } from './debian-source.mjs';

export const OPENCV_VERSION = '4.6.0';
export const OPENCV_MODULES = 'core,imgproc,video,photo';

// Flags after OpenCV's own platforms/js/build_js.py, minus everything we do not use:
// static, no SIMD intrinsics, no threads, no image codecs, no optional 3rd-party code.
const OPENCV_FLAGS = [
  '-DCMAKE_BUILD_TYPE=Release',
  `-DBUILD_LIST=${OPENCV_MODULES}`,
  '-DBUILD_SHARED_LIBS=OFF',
  '-DCPU_BASELINE=',
  '-DCPU_DISPATCH=',
  '-DCV_ENABLE_INTRINSICS=OFF',
  '-DCV_TRACE=OFF',
  '-DWITH_PTHREADS_PF=OFF',
  '-DBUILD_opencv_apps=OFF',
  '-DBUILD_TESTS=OFF',
  '-DBUILD_PERF_TESTS=OFF',
  '-DBUILD_EXAMPLES=OFF',
  '-DBUILD_DOCS=OFF',
  '-DBUILD_PACKAGE=OFF',
  '-DBUILD_JAVA=OFF',
  '-DBUILD_opencv_python2=OFF',
  '-DBUILD_opencv_python3=OFF',
  '-DBUILD_ZLIB=OFF',
  '-DBUILD_ITT=OFF',
  '-DBUILD_PROTOBUF=OFF',
  '-DWITH_PROTOBUF=OFF',
  '-DWITH_ADE=OFF',
  '-DWITH_FLATBUFFERS=OFF',
  '-DWITH_QUIRC=OFF',
  '-DWITH_1394=OFF',
  '-DWITH_VTK=OFF',
  '-DWITH_EIGEN=OFF',
  '-DWITH_FFMPEG=OFF',
  '-DWITH_GSTREAMER=OFF',
  '-DWITH_GTK=OFF',
  '-DWITH_QT=OFF',
  '-DWITH_IPP=OFF',
  '-DWITH_ITT=OFF',
  '-DWITH_JASPER=OFF',
  '-DWITH_OPENJPEG=OFF',
  '-DWITH_JPEG=OFF',
  '-DWITH_WEBP=OFF',
  '-DWITH_PNG=OFF',
  '-DWITH_TIFF=OFF',
  '-DWITH_OPENEXR=OFF',
  '-DWITH_IMGCODEC_HDR=OFF',
  '-DWITH_IMGCODEC_SUNRASTER=OFF',
  '-DWITH_IMGCODEC_PXM=OFF',
  '-DWITH_IMGCODEC_PFM=OFF',
  '-DWITH_OPENGL=OFF',
  '-DWITH_OPENVX=OFF',
  '-DWITH_OPENNI=OFF',
  '-DWITH_OPENNI2=OFF',
  '-DWITH_TBB=OFF',
  '-DWITH_V4L=OFF',
  '-DWITH_OPENCL=OFF',
  '-DWITH_OPENCL_SVM=OFF',
  '-DWITH_OPENCLAMDFFT=OFF',
  '-DWITH_OPENCLAMDBLAS=OFF',
  '-DWITH_VA=OFF',
  '-DWITH_VA_INTEL=OFF',
  '-DWITH_GPHOTO2=OFF',
  '-DWITH_LAPACK=OFF',
  '-DWITH_CAROTENE=OFF',
  '-DWITH_GDAL=OFF',
  '-DWITH_GDCM=OFF',
  '-DOPENCV_GENERATE_PKGCONFIG=OFF',
  '-DOPENCV_ENABLE_NONFREE=OFF',
];

const ZLIB_SOURCES = ['adler32', 'compress', 'crc32', 'deflate', 'gzclose', 'gzlib', 'gzread', 'gzwrite', 'infback', 'inffast', 'inflate', 'inftrees', 'trees', 'uncompr', 'zutil'];

function emccVersion() {
  return run('emcc', ['--version'], { env: emEnv }).split('\n')[0].trim();
}

/** The install folder of OpenCV for wasm for the current versions and flags. */
export function opencvWasmDir() {
  const key = sha256String(JSON.stringify({ OPENCV_VERSION, OPENCV_FLAGS, ZLIB_SOURCES, emcc: emccVersion() })).slice(0, 12);
  return path.join(cacheRoot, 'opencv-wasm', `${OPENCV_VERSION}-${key}`);
}

function buildZlib(srcDir, outDir) {
  const objDir = path.join(outDir, 'obj');
  fs.mkdirSync(objDir, { recursive: true });
  const objs = ZLIB_SOURCES.map((name) => {
    const obj = path.join(objDir, `${name}.o`);
    run('emcc', ['-O2', '-DHAVE_UNISTD_H', '-c', path.join(srcDir, `${name}.c`), '-o', obj], { env: emEnv });
    return obj;
  });
  const lib = path.join(outDir, 'lib', 'libz.a');
  const inc = path.join(outDir, 'include');
  fs.mkdirSync(path.dirname(lib), { recursive: true });
  fs.mkdirSync(inc, { recursive: true });
  run('emar', ['rcs', lib, ...objs], { env: emEnv });
  for (const h of ['zlib.h', 'zconf.h']) fs.copyFileSync(path.join(srcDir, h), path.join(inc, h));
  return { lib, inc };
}

export async function buildOpenCvWasm() {
  if (!which('emcc')) throw new StepError('emcc not found: the emscripten Debian package did not install');
  const installDir = opencvWasmDir();
  const stamp = path.join(installDir, '.install-ok');
  if (fs.existsSync(stamp)) return `cached in ${installDir}`;

  const srcRoot = path.join(cacheRoot, 'src');
  const zlibSrc = debianSource('zlib', path.join(srcRoot, 'zlib'));
  const opencvSrc = debianSource('opencv', path.join(srcRoot, 'opencv'));
  if (!opencvSrc.version.startsWith(OPENCV_VERSION)) {
    throw new StepError(`Debian's opencv source is ${opencvSrc.version}, expected ${OPENCV_VERSION}`);
  }

  const work = path.join(cacheRoot, 'opencv-wasm', 'work');
  fs.rmSync(work, { recursive: true, force: true });
  const zlib = buildZlib(zlibSrc.dir, path.join(installDir, 'zlib'));

  const buildDir = path.join(work, 'build');
  fs.mkdirSync(buildDir, { recursive: true });
  const logFile = path.join(work, 'build.log');
  await runLogged(
    'emcmake',
    ['cmake', '-G', 'Ninja', '-S', opencvSrc.dir, '-B', buildDir, `-DCMAKE_INSTALL_PREFIX=${installDir}`, `-DZLIB_INCLUDE_DIR=${zlib.inc}`, `-DZLIB_LIBRARY=${zlib.lib}`, ...OPENCV_FLAGS],
    { logFile, env: emEnv, label: 'opencv configure' },
  );
  await runLogged('cmake', ['--build', buildDir, '--parallel'], { logFile, env: emEnv, label: 'opencv build', everyMs: 60000 });
  await runLogged('cmake', ['--install', buildDir], { logFile, env: emEnv, label: 'opencv install' });
  fs.writeFileSync(stamp, JSON.stringify({ opencv: opencvSrc.version, zlib: zlibSrc.version, emcc: emccVersion(), flags: OPENCV_FLAGS }, null, 1));
  fs.rmSync(work, { recursive: true, force: true });
  return `built Debian opencv ${opencvSrc.version} into ${installDir}`;
}
