#pragma once
// Compressed glTF geometry, decoded before tinygltf sees the file:
//   KHR_draco_mesh_compression  (a primitive's attributes and indices in a Draco stream)
//   EXT_meshopt_compression     (a buffer view's bytes in meshoptimizer's codecs)
// Both are undone at the JSON level: the decoded bytes go to one new buffer, the
// compressed views and primitives are rewritten to plain glTF 2.0 that points at it,
// and the extensions are removed, so the loader's own bounds checks then run on the
// decoded data like on any other file. The decoders are the upstream C++ ones (Draco
// 1.5.5, meshoptimizer 0.18, from Debian's sources); every size they are given or
// return is checked here first (meshoptimizer asserts its preconditions only in debug).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lumicap::gltf_decompress {

// Names under which the rewritten JSON refers to its buffers (as external files).
inline constexpr const char* kGlbBinaryUri = "lumicap:glb-binary-chunk";
inline constexpr const char* kDecodedUri = "lumicap:decoded-geometry";
inline constexpr const char* kEmptyUri = "lumicap:empty";

// The most decoded bytes one file may produce (a hostile file can declare any count).
inline constexpr std::uint64_t kMaxDecodedBytes = 512ull << 20;

struct Limits {
  std::size_t maxVertices;
  std::size_t maxIndices;
};

struct Result {
  bool changed = false;                        // the file used neither extension: load it as it is
  std::string json;                            // the rewritten glTF JSON
  std::map<std::string, std::vector<std::uint8_t>> buffers;  // by the URIs above
  std::vector<std::string> notes;              // what was decoded, for the loader's warnings
  std::string error;                           // non-empty: the file cannot be decoded, and why
};

// jsonText: the glTF JSON (checked by gltf_guard::checkJson); glbBinary: the .glb's BIN
// chunk or null; external: the .gltf's other files by URI.
Result decompress(const char* jsonText, std::size_t jsonSize, const std::uint8_t* glbBinary, std::size_t glbBinarySize,
                  const std::map<std::string, std::vector<std::uint8_t>>& external, const Limits& limits);

// The .glb's BIN chunk (the chunk after the JSON one), or {null, 0} if it has none.
struct GlbBinary {
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
};
GlbBinary glbBinaryChunk(const std::uint8_t* bytes, std::size_t size);

}  // namespace lumicap::gltf_decompress
