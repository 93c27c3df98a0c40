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

// What is read from the JSON document (text checkJson passed) before tinygltf sees it:
//  - required: the top-level extensionsRequired (non-strings skipped), since tinygltf
//    fails on what such an extension replaces (a Draco mesh's accessors have no buffer
//    view) with a message that does not name the extension;
//  - schemaError: the first property of the glTF 2.0 schema with the wrong JSON type or
//    range (tinygltf ignores those and uses the default: a material that is not an object
//    became plain white), with its JSON path; empty when none.
struct JsonFacts {
  std::vector<std::string> required;
  std::string schemaError;
};
JsonFacts readJsonFacts(const char* text, std::size_t size);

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
