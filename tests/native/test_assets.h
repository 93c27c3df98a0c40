#pragma once
// The fetched test assets (set-up puts them in the cache; LUMICAP_ASSETS_DIR), read whole.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace lumicap::test_assets {

inline const std::string kModels = std::string(LUMICAP_ASSETS_DIR) + "/models/";

inline std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("missing test asset " + path + " (run npm run setup)");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace lumicap::test_assets
