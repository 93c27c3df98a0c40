#pragma once
// What every loadGltf result must satisfy, checked by both glTF fuzz targets: an error
// or primitives, never both; a capped message; every index inside its primitive.
#include "lumicap/gltf_model.h"

namespace lumicap::fuzz {

inline GltfLimits smallLimits() {
  GltfLimits limits;
  limits.maxVertices = 1 << 16;  // small budgets keep each run fast; the logic is the same
  limits.maxIndices = 1 << 18;
  return limits;
}

inline void checkScene(const GltfScene& scene) {
  if (scene.error.empty() == scene.primitives.empty()) __builtin_trap();
  if (scene.error.size() > kMaxGltfErrorChars) __builtin_trap();
  for (const auto& p : scene.primitives)
    for (std::uint32_t i : p.indices)
      if (i >= p.positions.size() / 3) __builtin_trap();
}

}  // namespace lumicap::fuzz
