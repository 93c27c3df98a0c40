// Hostile glTF files, each small, each aimed at one weakness a fuzzer or an attacker
// finds: bounds sums that wrap (size_t is 32 bits in wasm), lengths tinygltf would cut
// to 32 bits, counts that commit memory before any check, node graphs that multiply
// one mesh into hundreds of thousands of copies, nesting that overflows a recursive
// parser, and untrusted text echoed back without limit.
// Run natively under ASan/UBSan (the fuzz build), natively in release, and in wasm:
// before the loader checked bounds in 64 bits, the wrap cases read outside their
// buffer (ASan: heap-buffer-overflow) or were accepted.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "lumicap/gltf_model.h"

namespace lumicap {
namespace {

// One triangle: positions (3 x vec3 float, 36 bytes) then indices (3 x u16, 6 bytes).
struct Triangle {
  nlohmann::json json;
  GltfExternalFiles files;
};

Triangle triangle() {
  std::vector<std::uint8_t> bin(44, 0);
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(bin.data(), pos, sizeof pos);
  const std::uint16_t idx[3] = {0, 1, 2};
  std::memcpy(bin.data() + 36, idx, sizeof idx);
  Triangle t;
  t.files["t.bin"] = bin;
  t.json = nlohmann::json::parse(R"({
    "asset": {"version": "2.0"},
    "buffers": [{"uri": "t.bin", "byteLength": 44}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "nodes": [{"mesh": 0}],
    "scenes": [{"nodes": [0]}],
    "scene": 0
  })");
  return t;
}

GltfScene load(const std::string& text, const GltfExternalFiles& files, const GltfLimits& limits = {}) {
  return loadGltf(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), false, files, limits);
}
GltfScene load(const Triangle& t, const GltfLimits& limits = {}) { return load(t.json.dump(), t.files, limits); }

void expectRefused(const GltfScene& s, const std::string& prefix) {
  EXPECT_EQ(s.error.rfind(prefix, 0), 0u) << "error was: " << s.error;
  EXPECT_TRUE(s.primitives.empty());
  EXPECT_LE(s.error.size(), kMaxGltfErrorChars);
}

constexpr std::uint64_t kWrap16 = 0xFFFFFFFFFFFFFFF0ull;  // 2^64 - 16: offset + 48 wraps to 32

TEST(GltfHostile, TheTriangleItselfLoads) {
  const auto s = load(triangle());
  ASSERT_EQ(s.error, "");
  EXPECT_EQ(s.vertexCount(), 3u);
  EXPECT_EQ(s.indexCount(), 3u);
}

// Issue #19: a bufferView whose byteOffset + byteLength wraps was accepted and read
// 16 bytes before its buffer.
TEST(GltfHostile, BufferViewOffsetThatWrapsIsRefused) {
  auto t = triangle();
  t.json["bufferViews"][0]["byteOffset"] = kWrap16;
  t.json["bufferViews"][0]["byteLength"] = 48;  // wraps to 32: inside the 44-byte buffer
  expectRefused(load(t), "bufferViews[0].byteOffset is 18446744073709551600");
}

TEST(GltfHostile, AccessorOffsetThatWrapsIsRefused) {
  auto t = triangle();
  t.json["accessors"][0]["byteOffset"] = kWrap16;
  expectRefused(load(t), "accessors[0].byteOffset is 18446744073709551600");
}

// tinygltf keeps byte lengths in size_t: in wasm 2^32 + 44 became 44 and matched the file.
TEST(GltfHostile, LengthBeyond32BitsIsRefusedNotTruncated) {
  auto t = triangle();
  t.json["buffers"][0]["byteLength"] = (1ull << 32) + 44;
  expectRefused(load(t), "buffers[0].byteLength is 4294967340");
  auto u = triangle();
  u.json["bufferViews"][0]["byteLength"] = (1ull << 32) + 36;
  expectRefused(load(u), "bufferViews[0].byteLength is 4294967332");
}

// count x stride beyond 32 bits: with the limits raised past a phone's, the 64-bit
// bounds check still refuses it (in wasm the 32-bit product wrapped and the read ran
// across the heap).
TEST(GltfHostile, CountTimesStrideThatWraps32BitsIsRefused) {
  auto t = triangle();
  t.json["bufferViews"][0]["byteStride"] = 252;
  t.json["accessors"][0]["count"] = 17'043'522;  // 17043521 x 252 + 12 = 2^32 + 248
  GltfLimits generous;
  generous.maxVertices = 100'000'000;
  expectRefused(load(t, generous), "POSITION accessor 0 reads past the end of its buffer view");
  expectRefused(load(t), "POSITION accessor 0 has 17043522 elements: more than the 2000000 vertices");
}

// A 561-byte file declared a 20M-vertex accessor without data (zeros): 1.5 GB of wasm
// heap was committed before the vertex limit was checked.
TEST(GltfHostile, HugeAccessorWithoutDataIsRefusedBeforeAllocating) {
  auto t = triangle();
  t.json["accessors"][0].erase("bufferView");
  t.json["accessors"][0]["count"] = 20'000'000;
  t.json["meshes"][0]["primitives"][0].erase("indices");
  expectRefused(load(t), "POSITION accessor 0 has 20000000 elements: more than the 2000000 vertices");
  // The index count is checked against the index budget before reading, too.
  auto u = triangle();
  GltfLimits small;
  small.maxIndices = 2;
  expectRefused(load(u, small), "index accessor 1 has 3 elements: more than the 2 indices");
}

// A 1 KB file reusing nodes (each node's two children are the next node) drew one
// mesh 2^18 = 262,144 times: 6.5 GB of GPU memory.
TEST(GltfHostile, NodeReuseExplosionIsRefused) {
  auto t = triangle();
  nlohmann::json nodes = nlohmann::json::array();
  for (int i = 0; i < 18; ++i) nodes.push_back({{"children", {i + 1, i + 1}}});
  nodes.push_back({{"mesh", 0}});
  t.json["nodes"] = nodes;
  expectRefused(load(t), "the scene draws more than 4096 mesh instances");
}

// Deep nesting in extras: tinygltf converts extras recursively.
TEST(GltfHostile, DeepNestingIsRefusedBeforeParsing) {
  auto t = triangle();
  std::string text = t.json.dump();
  const std::size_t depth = 200'000;
  const std::string nested = std::string(depth, '[') + std::string(depth, ']');
  text.insert(text.size() - 1, ",\"extras\":" + nested);
  expectRefused(load(text, t.files), "the JSON is nested deeper than 64 levels");
}

// A 1 MB image URI that was not provided came back whole in the error message.
TEST(GltfHostile, UntrustedTextInMessagesIsCapped) {
  auto t = triangle();
  const std::string uri(1'000'000, 'a');
  t.json["images"] = {{{"uri", uri + ".png"}}};
  const auto s = load(t);
  EXPECT_FALSE(s.error.empty());
  EXPECT_LE(s.error.size(), kMaxGltfErrorChars);
  EXPECT_NE(s.error.find("aaaa"), std::string::npos);  // the start of the name is kept
  // Half a megabyte of junk: the parser's message is capped too.
  std::string junk = "{\"asset\":" + std::string(500'000, 'x');
  EXPECT_LE(load(junk, {}).error.size(), kMaxGltfErrorChars);
}

// Numbers where glTF wants a count or offset but JSON gives a fraction or a negative.
TEST(GltfHostile, NegativeAndFractionalSizesAreRefused) {
  auto t = triangle();
  t.json["accessors"][0]["count"] = -3;
  expectRefused(load(t), "accessors[0].count is -3");
  auto u = triangle();
  u.json["bufferViews"][1]["byteOffset"] = 36.5;
  expectRefused(load(u), "bufferViews[1].byteOffset is 36.5");
}

// A .glb whose JSON chunk length runs past the file, and one whose BIN chunk lies.
TEST(GltfHostile, GlbChunkLengthsBeyondTheFileAreRefused) {
  const auto t = triangle();
  auto json = t.json;
  json["buffers"][0].erase("uri");
  std::string js = json.dump();
  while (js.size() % 4) js += ' ';
  const auto& bin = t.files.at("t.bin");
  std::vector<std::uint8_t> glb;
  auto u32 = [&](std::uint32_t v) { for (int i = 0; i < 4; ++i) glb.push_back(static_cast<std::uint8_t>(v >> (8 * i))); };
  u32(0x46546C67), u32(2), u32(static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(js.size())), u32(0x4E4F534A);
  glb.insert(glb.end(), js.begin(), js.end());
  u32(static_cast<std::uint32_t>(bin.size())), u32(0x004E4942);
  glb.insert(glb.end(), bin.begin(), bin.end());
  ASSERT_EQ(loadGltf(glb.data(), glb.size(), true).error, "");
  auto lying = glb;
  lying[12] = 0xF0, lying[13] = 0xFF, lying[14] = 0xFF, lying[15] = 0xFF;  // JSON chunk length ~4 GB
  EXPECT_FALSE(loadGltf(lying.data(), lying.size(), true).error.empty());
  auto bigBin = glb;
  const std::size_t binHeader = 12 + 8 + js.size();
  bigBin[binHeader + 3] = 0x7F;  // BIN chunk length ~2 GB
  EXPECT_FALSE(loadGltf(bigBin.data(), bigBin.size(), true).error.empty());
}

}  // namespace
}  // namespace lumicap
