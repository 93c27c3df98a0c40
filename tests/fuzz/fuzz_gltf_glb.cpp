// libFuzzer target: a .glb (binary glTF: header, JSON chunk, BIN chunk).
#include <cstddef>
#include <cstdint>

#include "gltf_properties.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lumicap::fuzz::checkScene(lumicap::loadGltf(data, size, true, {}, lumicap::fuzz::smallLimits()));
  return 0;
}
