// Writes the fuzzers' seed corpora (tests/fuzz/corpus/*): small valid inputs that
// reach every part of each parser, so mutations start deep. Run by `npm run fuzz --
// --seeds` after a format change; the seeds are committed (a few KB).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../native/frame_helpers.h"
#include "lumicap/capture_scheduler.h"

namespace {
namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
std::string str(const std::vector<std::uint8_t>& v) { return {v.begin(), v.end()}; }

// The 44-byte triangle buffer fuzz_gltf_json.cpp provides as "t.bin".
std::vector<std::uint8_t> triangleBin() {
  std::vector<std::uint8_t> bin(44, 0);
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(bin.data(), pos, sizeof pos);
  const std::uint16_t idx[3] = {0, 1, 2};
  std::memcpy(bin.data() + 36, idx, sizeof idx);
  return bin;
}

nlohmann::json triangleJson() {
  return nlohmann::json::parse(R"({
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
}

std::string glb(const nlohmann::json& json, const std::vector<std::uint8_t>& bin) {
  std::string js = json.dump();
  while (js.size() % 4) js += ' ';
  std::string out;
  auto u32 = [&](std::uint32_t v) { for (int i = 0; i < 4; ++i) out += static_cast<char>(v >> (8 * i)); };
  u32(0x46546C67), u32(2), u32(static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(js.size())), u32(0x4E4F534A);
  out += js;
  u32(static_cast<std::uint32_t>(bin.size())), u32(0x004E4942);
  out += str(bin);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  const fs::path root = argc > 1 ? argv[1] : "tests/fuzz/corpus";
  auto t = triangleJson();
  write(root / "gltf_json/triangle.gltf", t.dump());
  // Every attribute kind, a material with textures (an embedded 1x1 PNG), node
  // transforms and a hierarchy, normalised and strided data.
  auto rich = triangleJson();
  rich["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}, {"byteStride", 12}});
  rich["accessors"].push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  rich["accessors"].push_back({{"bufferView", 0}, {"componentType", 5123}, {"count", 3}, {"type", "VEC2"}, {"normalized", true}});
  rich["accessors"].push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}});
  rich["meshes"][0]["primitives"][0]["attributes"] = {{"POSITION", 0}, {"NORMAL", 2}, {"TEXCOORD_0", 3}};
  rich["meshes"][0]["primitives"][0]["material"] = 0;
  rich["images"] = {{{"uri", "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="}}};
  rich["textures"] = {{{"source", 0}}};
  rich["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.5}}}, {"normalTexture", {{"index", 0}}}, {"alphaMode", "MASK"}}};
  rich["nodes"] = {{{"children", {1, 2}}, {"rotation", {0, 0.7071068, 0, 0.7071068}}}, {{"mesh", 0}, {"translation", {1, 2, 3}}}, {{"mesh", 0}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1}}}};
  write(root / "gltf_json/rich.gltf", rich.dump());
  auto noIndices = triangleJson();
  noIndices["meshes"][0]["primitives"][0].erase("indices");
  noIndices["accessors"][0]["sparse"] = {{"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", {{"bufferView", 0}}}};
  write(root / "gltf_json/no-indices-sparse.gltf", noIndices.dump());
  auto embedded = triangleJson();
  embedded["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  write(root / "gltf_json/embedded-buffer.gltf", embedded.dump());

  auto bt = triangleJson();
  bt["buffers"][0].erase("uri");
  write(root / "gltf_glb/triangle.glb", glb(bt, triangleBin()));
  auto brich = rich;
  brich["buffers"][0].erase("uri");
  write(root / "gltf_glb/rich.glb", glb(brich, triangleBin()));

  // Scheduler states: one probe and a few, with measured and unknown exposures.
  for (int frames : {3, 40}) {
    lumicap::SchedulerParams p;
    p.firstBuildReadyCones = 2;
    lumicap::CaptureScheduler s(p);
    for (int i = 0; i < frames; ++i) {
      const glm::dvec3 pos(0.7 * (i % 5), 1.5, 0.9 * (i % 3));
      const glm::dvec3 dir = lumicap::coneDirections()[static_cast<std::size_t>((i * 7) % 54)];
      const bool known = i % 2 == 0;
      s.onFrame(lumicap::testing::frameAt(0.25 * i, pos, dir, 0.1 * i, known ? 1.0 / (60 << (i % 4)) : 0.0,
                                          known ? lumicap::ExposureSource::Metadata : lumicap::ExposureSource::Unknown, known));
      if (!s.pendingBuilds().empty() && i % 5 == 0) s.markBuilt(s.pendingBuilds().front());
    }
    write(root / ("state_codec/state-" + std::to_string(frames) + ".bin"), str(s.serialize()));
  }
  return 0;
}
