// The emscripten ES module built into web/generated/ (see tools/build.mjs).
declare module '*/generated/lumicap_core.mjs' {
  import type { LumicapCoreFactory } from './lumicap_core';
  const factory: LumicapCoreFactory;
  export default factory;
}
