#pragma once
// Checks a glTF's JSON before tinygltf parses it, for what tinygltf leaves unchecked:
// nesting depth (tinygltf converts extras recursively: deep nesting overflowed the
// stack) and the byte sizes, offsets and counts that it stores in size_t (32 bits in
// wasm: 2^32 + 44 became 44), which must be whole numbers a 2 GB file can hold.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lumicap::gltf_guard {

constexpr std::size_t kMaxJsonDepth = 64;
// A glTF file (and so any buffer, offset or count in it) is below 2 GB (loadGltf).
constexpr std::uint64_t kMaxByteQuantity = 0x7fffffffu;

// Empty if the JSON text passes; else the first problem, with its JSON path.
std::string checkJson(const char* text, std::size_t size);

// The top-level extensionsRequired of JSON text checkJson passed (non-strings skipped):
// read before tinygltf, which fails on what such an extension replaces (a Draco mesh's
// accessors have no buffer view) with a message that does not name the extension.
std::vector<std::string> requiredExtensions(const char* text, std::size_t size);

// The JSON chunk of a .glb, located with checked lengths; an error if the header
// or the chunk's length is inconsistent with the file.
struct GlbJson {
  const char* text = nullptr;
  std::size_t size = 0;
  std::string error;
};
GlbJson glbJsonChunk(const std::uint8_t* bytes, std::size_t size);

// Untrusted text (names, URIs, parser messages) clipped to at most `chars` bytes,
// on a UTF-8 character boundary, with "..." when cut.
std::string clip(const std::string& s, std::size_t chars);

}  // namespace lumicap::gltf_guard
