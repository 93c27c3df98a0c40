// libFuzzer target: a .glb (binary glTF: header, JSON chunk, BIN chunk).
#include <cstddef>
#include <cstdint>

#include "lumicap/gltf_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lumicap::GltfLimits limits;
  limits.maxVertices = 1 << 16;
  limits.maxIndices = 1 << 18;
  const auto scene = lumicap::loadGltf(data, size, true, {}, limits);
  if (scene.error.empty() == scene.primitives.empty()) __builtin_trap();
  if (scene.error.size() > lumicap::kMaxGltfErrorChars) __builtin_trap();
  for (const auto& p : scene.primitives)
    for (std::uint32_t i : p.indices)
      if (i >= p.positions.size() / 3) __builtin_trap();
  return 0;
}
