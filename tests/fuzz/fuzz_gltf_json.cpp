// libFuzzer target: a .gltf (JSON) with one external buffer available, "t.bin" (the
// 44-byte triangle of the seeds), so mutations reach accessor and index reading.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "lumicap/gltf_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lumicap::GltfExternalFiles files = [] {
    std::vector<std::uint8_t> bin(44, 0);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(bin.data(), pos, sizeof pos);
    const std::uint16_t idx[3] = {0, 1, 2};
    std::memcpy(bin.data() + 36, idx, sizeof idx);
    return lumicap::GltfExternalFiles{{"t.bin", bin}};
  }();
  lumicap::GltfLimits limits;
  limits.maxVertices = 1 << 16;  // small budgets keep each run fast; the logic is the same
  limits.maxIndices = 1 << 18;
  const auto scene = lumicap::loadGltf(data, size, false, files, limits);
  // Properties every result must have: an error or primitives, never both; capped messages.
  if (scene.error.empty() == scene.primitives.empty()) __builtin_trap();
  if (scene.error.size() > lumicap::kMaxGltfErrorChars) __builtin_trap();
  for (const auto& p : scene.primitives)
    for (std::uint32_t i : p.indices)
      if (i >= p.positions.size() / 3) __builtin_trap();
  return 0;
}
