// libFuzzer target: a .gltf (JSON) with one external buffer available, "t.bin" (the
// 44-byte triangle of the seeds), so mutations reach accessor and index reading.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "gltf_properties.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lumicap::GltfExternalFiles files = [] {
    std::vector<std::uint8_t> bin(44, 0);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(bin.data(), pos, sizeof pos);
    const std::uint16_t idx[3] = {0, 1, 2};
    std::memcpy(bin.data() + 36, idx, sizeof idx);
    return lumicap::GltfExternalFiles{{"t.bin", bin}};
  }();
  lumicap::fuzz::checkScene(lumicap::loadGltf(data, size, false, files, lumicap::fuzz::smallLimits()));
  return 0;
}
