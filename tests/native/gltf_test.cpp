// glTF loading (tinygltf) over the fetched Khronos sample models, and a corpus of
// corrupted and hostile files made from a real one, each with its specific error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "lumicap/gltf_model.h"
#include "test_assets.h"

namespace lumicap {
namespace {

using test_assets::kModels;
using test_assets::readAll;

// A .gltf and the external files its JSON names (buffers, images).
GltfScene loadGltfFile(const std::string& dir, const std::string& name, std::string* json = nullptr) {
  const auto text = readAll(dir + name);
  const auto j = nlohmann::json::parse(text.begin(), text.end());
  GltfExternalFiles files;
  for (const char* list : {"buffers", "images"})
    if (j.contains(list))
      for (const auto& e : j[list])
        if (e.contains("uri")) files[e["uri"]] = readAll(dir + e["uri"].get<std::string>());
  if (json) *json = std::string(text.begin(), text.end());
  return loadGltf(text.data(), text.size(), false, files);
}

// Expected counts come from the files' own JSON (accessor counts of each instanced
// primitive), read independently with a JSON parser: see the Python one-off in the
// closing note of the IBL issue.
TEST(Gltf, LanternHasItsThreePrimitivesMaterialAndImages) {
  const auto s = loadGltfFile(kModels + "Lantern/glTF/", "Lantern.gltf");
  ASSERT_EQ(s.error, "");
  EXPECT_EQ(s.primitives.size(), 3u);
  EXPECT_EQ(s.vertexCount(), 4145u);
  EXPECT_EQ(s.indexCount(), 16182u);
  ASSERT_EQ(s.materials.size(), 1u);
  const auto& m = s.materials[0];
  EXPECT_EQ(m.name, "LanternPost_Mat");
  EXPECT_GE(m.baseColorTexture.image, 0);
  EXPECT_GE(m.metallicRoughnessTexture.image, 0);
  EXPECT_GE(m.normalTexture.image, 0);
  EXPECT_GE(m.emissiveTexture.image, 0);
  EXPECT_EQ(m.emissiveFactor, (std::array<float, 3>{1, 1, 1}));
  EXPECT_EQ(m.metallicFactor, 1.0f);  // default
  EXPECT_EQ(s.images.size(), 4u);
  for (const auto& img : s.images) EXPECT_EQ(img.mimeType, "image/png");
  for (const auto& p : s.primitives) {
    EXPECT_FALSE(p.tangentsDerived);  // Lantern ships tangents
    EXPECT_EQ(p.tangents.size(), 4 * p.positions.size() / 3);
  }
  // The lantern stands about 26 units tall on the origin (node transforms applied).
  EXPECT_GT(s.boundsMax[1] - s.boundsMin[1], 20.0f);
}

TEST(Gltf, WaterBottleMetalRoughMaterialAndDerivedTangents) {
  const auto s = loadGltfFile(kModels + "KhronosSampleModels/SpecGlossVsMetalRough/glTF/", "SpecGlossVsMetalRough.gltf");
  ASSERT_EQ(s.error, "");
  EXPECT_EQ(s.primitives.size(), 4u);
  EXPECT_EQ(s.vertexCount(), 5114u);
  EXPECT_EQ(s.indexCount(), 27084u);
  ASSERT_EQ(s.materials.size(), 4u);
  const auto& mr = s.materials[1];
  EXPECT_EQ(mr.name, "BottleMat_MR");
  EXPECT_GE(mr.baseColorTexture.image, 0);
  EXPECT_GE(mr.metallicRoughnessTexture.image, 0);
  EXPECT_GE(mr.occlusionTexture.image, 0);
  EXPECT_EQ(s.materials[2].metallicFactor, 0.0f);  // the metal-rough label
  int derived = 0;
  for (const auto& p : s.primitives) {
    derived += p.tangentsDerived;
    if (!p.tangentsDerived) continue;  // the file's own tangents are its business
    // Derived tangents are unit, orthogonal to the normal, with a +-1 handedness.
    for (std::size_t i = 0; i < p.positions.size() / 3; i += 97) {
      const float* t = &p.tangents[4 * i];
      const float* n = &p.normals[3 * i];
      EXPECT_NEAR(std::hypot(t[0], t[1], t[2]), 1.0f, 1e-4f);
      EXPECT_NEAR(t[0] * n[0] + t[1] * n[1] + t[2] * n[2], 0.0f, 1e-3f);
      EXPECT_EQ(std::abs(t[3]), 1.0f);
    }
  }
  EXPECT_EQ(derived, 2);  // the two labels have no TANGENT attribute
}

TEST(Gltf, DuckAsGltfAndAsGlbGiveTheSameMesh) {
  const auto a = loadGltfFile(kModels + "KhronosSampleModels/Duck/glTF/", "Duck.gltf");
  const auto glb = readAll(kModels + "KhronosSampleModels/Duck/glTF_Binary/Duck.glb");
  const auto b = loadGltf(glb.data(), glb.size(), true);
  ASSERT_EQ(a.error, "");
  ASSERT_EQ(b.error, "");
  EXPECT_EQ(a.vertexCount(), 2399u);
  EXPECT_EQ(a.indexCount(), 12636u);
  EXPECT_EQ(b.vertexCount(), 2399u);
  EXPECT_EQ(a.primitives[0].positions, b.primitives[0].positions);
  EXPECT_EQ(a.primitives[0].indices, b.primitives[0].indices);
  EXPECT_EQ(a.materials[0].metallicFactor, 0.0f);
  ASSERT_EQ(b.images.size(), 1u);
  EXPECT_EQ(b.images[0].mimeType, "image/png");
  EXPECT_EQ(a.images[0].bytes, b.images[0].bytes);  // the same DuckCM.png, kept encoded
}

// ---- The malformed corpus: each made from Duck.gltf by one edit ----
struct Broken {
  const char* name;
  std::function<void(nlohmann::json&, GltfExternalFiles&)> edit;
  const char* error;  // the error must start with this
};

TEST(Gltf, MalformedCorpusGivesSpecificErrors) {
  const std::string dir = kModels + "KhronosSampleModels/Duck/glTF/";
  const auto text = readAll(dir + "Duck.gltf");
  const auto original = nlohmann::json::parse(text.begin(), text.end());
  GltfExternalFiles files{{"Duck0.bin", readAll(dir + "Duck0.bin")}, {"DuckCM.png", readAll(dir + "DuckCM.png")}};
  const std::vector<Broken> corpus = {
      {"truncated buffer", [](auto&, auto& f) { f["Duck0.bin"].resize(1000); }, "not a valid glTF 2.0 file (.gltf): File size mismatch"},
      {"buffer view past its buffer", [](auto& j, auto&) { j["bufferViews"][0]["byteLength"] = 10000000; }, "index accessor 0 buffer view runs past the end of its buffer"},
      {"accessor past its view", [](auto& j, auto&) { j["accessors"][0]["count"] = 20000; }, "index accessor 0 reads past the end of its buffer view"},
      {"huge count", [](auto& j, auto&) { j["accessors"][1]["count"] = 4000000000u; }, "accessors[1].count is 4000000000: not a whole number"},
      {"index out of range", [](auto&, auto& f) {
         // Duck's indices (accessor 0) start at byte 76768 of Duck0.bin: make the first 65535.
         f["Duck0.bin"][76768] = 0xff, f["Duck0.bin"][76769] = 0xff;
       }, "index 65535 at position 0 is out of range for 2399 vertices"},
      {"missing external buffer", [](auto&, auto& f) { f.erase("Duck0.bin"); }, "not a valid glTF 2.0 file (.gltf)"},
      {"missing image", [](auto&, auto& f) { f.erase("DuckCM.png"); }, "image 'DuckCM.png' was not provided"},
      {"node cycle", [](auto& j, auto&) { j["nodes"][0]["children"] = {0}; }, "the node hierarchy has a cycle or is implausibly large"},
      {"missing mesh", [](auto& j, auto&) { for (auto& n : j["nodes"]) if (n.contains("mesh")) n["mesh"] = 42; }, "node "},
      {"missing material", [](auto& j, auto&) { j["meshes"][0]["primitives"][0]["material"] = 7; }, "a primitive refers to missing material 7"},
      {"float indices", [](auto& j, auto&) { j["accessors"][0]["componentType"] = 5126; }, "index accessor 0 must be unsigned byte, short or int"},
  };
  for (const auto& c : corpus) {
    auto j = original;
    auto f = files;
    c.edit(j, f);
    const std::string s = j.dump();
    const auto scene = loadGltf(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), false, f);
    EXPECT_FALSE(scene.error.empty()) << c.name;
    EXPECT_EQ(scene.error.rfind(c.error, 0), 0u) << c.name << ": " << scene.error;
    EXPECT_TRUE(scene.primitives.empty()) << c.name;
  }
  // Not JSON at all, an empty file, and a truncated .glb.
  const std::string junk = "this is not a glTF";
  EXPECT_EQ(loadGltf(reinterpret_cast<const std::uint8_t*>(junk.data()), junk.size(), false).error.rfind("not a valid glTF 2.0 file", 0), 0u);
  EXPECT_EQ(loadGltf(nullptr, 0, true).error, "the file is empty");
  const auto glb = readAll(kModels + "KhronosSampleModels/Duck/glTF_Binary/Duck.glb");
  EXPECT_EQ(loadGltf(glb.data(), glb.size() / 2, true).error.rfind("not a valid glTF 2.0 binary (.glb)", 0), 0u);
}

}  // namespace
}  // namespace lumicap
