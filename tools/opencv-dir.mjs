#!/usr/bin/env node
// Prints the OpenCV-for-wasm install folder, for running the 'wasm' CMake preset by hand:
//   export LUMICAP_OPENCV_WASM_DIR=$(node tools/opencv-dir.mjs)
import { opencvWasmDir } from './lib/opencv-wasm.mjs';
console.log(opencvWasmDir());
