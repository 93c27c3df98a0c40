// Where the build serves three.js's Draco decoder (vite.config.ts copies it there from
// three's examples/jsm/libs/draco): the lab's three.js reference renders decode Draco
// models with it. DRACOLoader fetches its files by name from one folder.
export const THREE_DRACO_PATH = 'vendor/three-draco/';
export const THREE_DRACO_FILES = ['draco_wasm_wrapper.js', 'draco_decoder.wasm'];
