// libFuzzer target: the scheduler's saved state (state_codec.cpp). Mutated bytes
// almost never keep a valid CRC-32, so when the first byte is odd the rest is taken
// as a payload and wrapped in a valid header and checksum: the payload decoder is
// fuzzed, not only the checksum test. A state that decodes must encode and decode
// again to the same bytes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lumicap/capture_scheduler.h"

namespace {
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}
void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes;
  if (size >= 2 && (data[0] & 1u)) {
    const std::uint8_t* payload = data + 2;
    const std::size_t n = size - 2;
    bytes = {'L', 'M', 'C', 'S'};
    put(bytes, 1u + data[1] % 3u, 4);  // versions 1..3
    put(bytes, n, 8);
    bytes.insert(bytes.end(), payload, payload + n);
    put(bytes, crc32(payload, n), 4);
  } else {
    bytes.assign(data, data + size);
  }
  lumicap::CaptureScheduler a;
  if (!a.deserialize(bytes.data(), bytes.size()).empty()) return 0;
  const auto once = a.serialize();
  lumicap::CaptureScheduler b;
  if (!b.deserialize(once.data(), once.size()).empty()) __builtin_trap();
  if (b.serialize() != once) __builtin_trap();
  return 0;
}
