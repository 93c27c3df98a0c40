// glTF 2.0 features beyond the basic metal-rough mesh (issue #20), on the Khronos test
// models made for each (fetched by set-up from Debian's draco source) and on small
// edits of them: extensionsRequired refused by name, KHR_texture_transform, samplers,
// TEXCOORD_1, COLOR_0, sparse accessors, KHR_materials_unlit / emissive_strength.
// Expected values are read from the files independently (nlohmann JSON and the raw
// .bin bytes), not through tinygltf.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "lumicap/gltf_model.h"
#include "test_assets.h"

namespace lumicap {
namespace {

using test_assets::kModels;
using test_assets::readAll;

struct Model {
  nlohmann::json json;
  GltfExternalFiles files;
};

Model readModel(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = kModels + path.substr(0, slash + 1);
  const auto text = readAll(kModels + path);
  Model m{nlohmann::json::parse(text.begin(), text.end()), {}};
  for (const char* list : {"buffers", "images"})
    if (m.json.contains(list))
      for (const auto& e : m.json[list])
        if (e.contains("uri")) m.files[e["uri"]] = readAll(dir + e["uri"].get<std::string>());
  return m;
}

GltfScene load(const Model& m) {
  const std::string text = m.json.dump();
  return loadGltf(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), false, m.files);
}

GltfScene loadGlb(const std::string& path) {
  const auto bytes = readAll(kModels + path);
  return loadGltf(bytes.data(), bytes.size(), true);
}

// Float accessor `index` of a model read straight from its buffer (no sparse, tight or strided).
std::vector<float> rawFloats(const Model& m, int index) {
  const auto& a = m.json["accessors"][static_cast<std::size_t>(index)];
  const auto& v = m.json["bufferViews"][a["bufferView"].get<std::size_t>()];
  const auto& bin = m.files.at(m.json["buffers"][v["buffer"].get<std::size_t>()]["uri"].get<std::string>());
  const std::map<std::string, int> comps = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  const int n = comps.at(a["type"].get<std::string>());
  const std::size_t stride = v.value("byteStride", 4 * n);
  const std::size_t start = v.value("byteOffset", 0) + a.value("byteOffset", 0);
  std::vector<float> out;
  for (std::size_t i = 0; i < a["count"].get<std::size_t>(); ++i)
    for (int c = 0; c < n; ++c) {
      float f;
      std::memcpy(&f, bin.data() + start + i * stride + 4 * static_cast<std::size_t>(c), 4);
      out.push_back(f);
    }
  return out;
}

const GltfMaterial& material(const GltfScene& s, const std::string& name) {
  for (const auto& m : s.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(GltfFeatures, ARequiredExtensionLumicapLacksIsRefusedByName) {
  // Made required in a model that draws without it, a named one is refused; only used,
  // the model loads with a warning.
  auto m = readModel("KhronosSampleModels/Duck/glTF/Duck.gltf");
  m.json["extensionsRequired"] = {"KHR_texture_basisu"};
  m.json["extensionsUsed"] = {"KHR_texture_basisu"};
  const auto basis = load(m);
  EXPECT_TRUE(startsWith(basis.error, "the model requires the glTF extension KHR_texture_basisu (Basis Universal (KTX2) textures), which lumicap does not support")) << basis.error;
  EXPECT_TRUE(basis.primitives.empty());
  m.json.erase("extensionsRequired");
  m.json["extensionsUsed"] = {"KHR_materials_variants"};
  const auto used = load(m);
  ASSERT_EQ(used.error, "");
  bool warned = false;
  for (const auto& w : used.warnings) warned |= w.find("KHR_materials_variants (material variants), which lumicap does not support: it is drawn without it") != std::string::npos;
  EXPECT_TRUE(warned);
  m.json["extensionsRequired"] = {"KHR_materials_variants"};
  EXPECT_TRUE(startsWith(load(m).error, "the model requires the glTF extension KHR_materials_variants (material variants), which lumicap does not support (supported: KHR_texture_transform")) << load(m).error;
  // An unknown one is named too.
  m.json["extensionsRequired"] = {"EXT_made_up"};
  EXPECT_TRUE(startsWith(load(m).error, "the model requires the glTF extension EXT_made_up, which")) << load(m).error;
}

TEST(GltfFeatures, SupportedRequiredExtensionsLoad) {
  const auto transform = load(readModel("glTF/TextureTransformTestWithRequired/TextureTransformTestWithRequired.gltf"));
  EXPECT_EQ(transform.error, "");
  const auto unlit = load(readModel("KhronosSampleModels/UnlitTest/glTF/UnlitTest.gltf"));
  ASSERT_EQ(unlit.error, "");
  ASSERT_FALSE(unlit.materials.empty());
  for (const auto& mat : unlit.materials) EXPECT_TRUE(mat.unlit) << mat.name;
}

// uv' = M (uv, 1) against the extension's parameters evaluated here: offset t, rotation
// r, scale s, u' = s.x (cos r u + sin r v) + t.x, v' = s.y (-sin r u + cos r v) + t.y.
TEST(GltfFeatures, TextureTransformGivesTheUvMapOfEachSlot) {
  const auto m = readModel("KhronosSampleModels/TextureTransformTest/glTF/TextureTransformTest.gltf");
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  for (const auto& jm : m.json["materials"]) {
    const auto& info = jm["pbrMetallicRoughness"]["baseColorTexture"];
    const auto& g = material(s, jm["name"]).baseColorTexture;
    nlohmann::json t = info.contains("extensions") ? info["extensions"]["KHR_texture_transform"] : nlohmann::json::object();
    const double tx = t.contains("offset") ? t["offset"][0].get<double>() : 0, ty = t.contains("offset") ? t["offset"][1].get<double>() : 0;
    const double r = t.value("rotation", 0.0);
    const double sx = t.contains("scale") ? t["scale"][0].get<double>() : 1, sy = t.contains("scale") ? t["scale"][1].get<double>() : 1;
    for (const auto& uv : {std::array<double, 2>{0.25, 0.75}, std::array<double, 2>{1.0, 0.0}}) {
      const double wantU = sx * (std::cos(r) * uv[0] + std::sin(r) * uv[1]) + tx;
      const double wantV = sy * (-std::sin(r) * uv[0] + std::cos(r) * uv[1]) + ty;
      const auto& M = g.uvFromTexcoord;  // column-major
      EXPECT_NEAR(M[0] * uv[0] + M[3] * uv[1] + M[6], wantU, 1e-6) << jm["name"];
      EXPECT_NEAR(M[1] * uv[0] + M[4] * uv[1] + M[7], wantV, 1e-6) << jm["name"];
    }
    // The texture's sampler (the transformed ones clamp, without mipmaps).
    const auto& tex = m.json["textures"][info["index"].get<std::size_t>()];
    if (tex.contains("sampler")) {
      const auto& sampler = m.json["samplers"][tex["sampler"].get<std::size_t>()];
      EXPECT_EQ(g.wrapS, sampler.value("wrapS", 10497));
      EXPECT_EQ(g.minFilter, sampler.value("minFilter", -1));
    }
  }
}

TEST(GltfFeatures, EachSlotCarriesItsTexturesSampler) {
  const auto m = readModel("KhronosSampleModels/TextureSettingsTest/glTF/TextureSettingsTest.gltf");
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  int checked = 0;
  for (const auto& jm : m.json["materials"]) {
    if (!jm["pbrMetallicRoughness"].contains("baseColorTexture")) continue;
    const auto& tex = m.json["textures"][jm["pbrMetallicRoughness"]["baseColorTexture"]["index"].get<std::size_t>()];
    const auto& sampler = m.json["samplers"][tex["sampler"].get<std::size_t>()];
    const auto& g = material(s, jm["name"]).baseColorTexture;
    EXPECT_EQ(g.wrapS, sampler["wrapS"].get<int>()) << jm["name"];
    EXPECT_EQ(g.wrapT, sampler["wrapT"].get<int>()) << jm["name"];
    EXPECT_EQ(g.minFilter, sampler["minFilter"].get<int>());
    EXPECT_EQ(g.magFilter, sampler["magFilter"].get<int>());
    ++checked;
  }
  EXPECT_GE(checked, 6);  // mirror, repeat and clamp in s and t
}

TEST(GltfFeatures, SecondUvSetAndVertexColoursAreLoaded) {
  const auto mu = readModel("MultiUVTest/glTF/MultiUVTest.gltf");
  const auto s = load(mu);
  ASSERT_EQ(s.error, "");
  ASSERT_EQ(s.primitives.size(), 1u);
  EXPECT_EQ(s.materials[0].emissiveTexture.texCoord, 1);
  EXPECT_EQ(s.materials[0].baseColorTexture.texCoord, 0);
  const int uv1 = mu.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"];
  EXPECT_EQ(s.primitives[0].texcoords1, rawFloats(mu, uv1));
  EXPECT_NE(s.primitives[0].texcoords1, s.primitives[0].texcoords);

  const auto vc = readModel("VertexColorTest/glTF/VertexColorTest.gltf");
  const auto v = load(vc);
  ASSERT_EQ(v.error, "");
  int withColours = 0;
  for (std::size_t k = 0; k < vc.json["meshes"].size(); ++k)
    for (const auto& p : vc.json["meshes"][k]["primitives"])
      if (p["attributes"].contains("COLOR_0")) {
        ++withColours;
        const auto want = rawFloats(vc, p["attributes"]["COLOR_0"]);
        bool found = false;
        for (const auto& g : v.primitives) found |= g.colors == want;
        EXPECT_TRUE(found);
      }
  EXPECT_GE(withColours, 1);
  for (const auto& g : v.primitives) EXPECT_TRUE(g.colors.empty() || g.colors.size() == 4 * g.positions.size() / 3);
}

// A VEC3 unsigned-byte normalised COLOR_0 (the other form the spec allows): /255, alpha 1.
TEST(GltfFeatures, NormalisedByteColoursBecomeLinearFloatsWithAlphaOne) {
  auto m = readModel("Triangle/glTF/Triangle.gltf");
  auto& bin = m.files.at(m.json["buffers"][0]["uri"].get<std::string>());
  const std::size_t at = bin.size();
  for (std::uint8_t b : {255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0}) bin.push_back(b);  // 4-byte aligned elements
  m.json["buffers"][0]["byteLength"] = bin.size();
  m.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 12}, {"byteStride", 4}});
  m.json["accessors"].push_back({{"bufferView", m.json["bufferViews"].size() - 1}, {"componentType", 5121}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}});
  m.json["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = m.json["accessors"].size() - 1;
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  EXPECT_EQ(s.primitives[0].colors, (std::vector<float>{1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1}));
}

// SimpleSparseAccessor: the positions' accessor has sparse substitutions; the expected
// positions are its base values with each (index, value) pair applied, read here.
TEST(GltfFeatures, SparseSubstitutionsAreApplied) {
  const auto m = readModel("KhronosSampleModels/SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf");
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  ASSERT_EQ(s.primitives.size(), 1u);
  const int pos = m.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  const auto& a = m.json["accessors"][static_cast<std::size_t>(pos)];
  ASSERT_TRUE(a.contains("sparse"));
  auto want = rawFloats(m, pos);
  const auto& sp = a["sparse"];
  const auto& bin = m.files.begin()->second;
  auto viewStart = [&](const nlohmann::json& part) { return m.json["bufferViews"][part["bufferView"].get<std::size_t>()].value("byteOffset", 0) + part.value("byteOffset", 0); };
  const std::size_t iStart = viewStart(sp["indices"]), vStart = viewStart(sp["values"]);
  const int iType = sp["indices"]["componentType"];
  for (std::size_t k = 0; k < sp["count"].get<std::size_t>(); ++k) {
    std::uint32_t index = 0;
    if (iType == 5123) { std::uint16_t u; std::memcpy(&u, bin.data() + iStart + 2 * k, 2); index = u; }
    else if (iType == 5125) std::memcpy(&index, bin.data() + iStart + 4 * k, 4);
    else index = bin[iStart + k];
    std::memcpy(&want[3 * index], bin.data() + vStart + 12 * k, 12);
  }
  EXPECT_NE(want, rawFloats(m, pos));  // the substitutions change something
  EXPECT_EQ(s.primitives[0].positions, want);

  auto broken = m;
  broken.json["accessors"][static_cast<std::size_t>(pos)]["sparse"]["count"] = a["count"].get<int>() + 1;
  EXPECT_TRUE(startsWith(load(broken).error, "POSITION accessor " + std::to_string(pos) + " has ")) << load(broken).error;
  broken = m;
  broken.json["accessors"][static_cast<std::size_t>(pos)]["sparse"]["indices"]["byteOffset"] = 100000;
  EXPECT_TRUE(startsWith(load(broken).error, "POSITION accessor " + std::to_string(pos) + " sparse indices reads past the end of its buffer view")) << load(broken).error;
}

// SpecGlossVsMetalRough requires KHR_materials_pbrSpecularGlossiness: its spec-gloss
// bottle's factors and textures come from the extension, the metal-rough one's as before.
TEST(GltfFeatures, SpecularGlossinessMaterialsAreRead) {
  const auto m = readModel("KhronosSampleModels/SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf");
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  for (const auto& jm : m.json["materials"]) {
    const auto& g = material(s, jm["name"]);
    const bool sg = jm.contains("extensions") && jm["extensions"].contains("KHR_materials_pbrSpecularGlossiness");
    EXPECT_EQ(g.specularGlossiness, sg) << jm["name"];
    if (!sg) continue;
    const auto& e = jm["extensions"]["KHR_materials_pbrSpecularGlossiness"];
    const auto diffuse = e.value("diffuseFactor", std::vector<float>{1, 1, 1, 1});
    for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(g.baseColorFactor[static_cast<std::size_t>(i)], diffuse[static_cast<std::size_t>(i)]);
    const auto specular = e.value("specularFactor", std::vector<float>{1, 1, 1});
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(g.specularFactor[static_cast<std::size_t>(i)], specular[static_cast<std::size_t>(i)]);
    EXPECT_FLOAT_EQ(g.glossinessFactor, e.value("glossinessFactor", 1.0f));
    auto imageOf = [&](const char* key) { return e.contains(key) ? m.json["textures"][e[key]["index"].get<std::size_t>()]["source"].get<int>() : -1; };
    EXPECT_EQ(g.baseColorTexture.image, imageOf("diffuseTexture"));
    EXPECT_EQ(g.metallicRoughnessTexture.image, imageOf("specularGlossinessTexture"));
  }
}

TEST(GltfFeatures, IorIsReadAndValidated) {
  auto m = readModel("Triangle/glTF/Triangle.gltf");
  m.json["materials"] = {{{"name", "glass"}, {"extensions", {{"KHR_materials_ior", {{"ior", 1.33}}}}}}};
  m.json["meshes"][0]["primitives"][0]["material"] = 0;
  m.json["extensionsUsed"] = m.json["extensionsRequired"] = {"KHR_materials_ior"};
  auto s = load(m);
  ASSERT_EQ(s.error, "");
  EXPECT_FLOAT_EQ(s.materials[0].ior, 1.33f);
  m.json["materials"][0].erase("extensions");
  EXPECT_FLOAT_EQ(load(m).materials[0].ior, 1.5f);  // the extension's default (F0 0.04)
  m.json["materials"][0]["extensions"]["KHR_materials_ior"]["ior"] = 0.5;
  EXPECT_TRUE(startsWith(load(m).error, "material 'glass' has an ior that is neither 0 nor at least 1")) << load(m).error;
}

TEST(GltfFeatures, KhrSpecularIsRead) {
  auto m = readModel("KhronosSampleModels/Duck/glTF/Duck.gltf");
  m.json["materials"][0]["extensions"] = {{"KHR_materials_specular", {{"specularFactor", 0.25}, {"specularColorFactor", {1, 0.5, 0}}, {"specularTexture", {{"index", 0}, {"texCoord", 1}}}, {"specularColorTexture", {{"index", 0}}}}}};
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  const auto& g = s.materials[0];
  EXPECT_FLOAT_EQ(g.specularStrength, 0.25f);
  EXPECT_EQ(g.specularColorFactor, (std::array<float, 3>{1, 0.5f, 0}));
  const int image = m.json["textures"][0]["source"];
  EXPECT_EQ(g.specularStrengthTexture.image, image);
  EXPECT_EQ(g.specularStrengthTexture.texCoord, 1);
  EXPECT_EQ(g.specularColorTexture.image, image);
  // Absent: strength 1, white, no texture (F0 and F90 as without the extension).
  const auto plain = load(readModel("KhronosSampleModels/Duck/glTF/Duck.gltf"));
  EXPECT_FLOAT_EQ(plain.materials[0].specularStrength, 1.0f);
  EXPECT_EQ(plain.materials[0].specularColorTexture.image, -1);
}

TEST(GltfFeatures, EmissiveStrengthIsReadAndValidated) {
  auto m = readModel("Triangle/glTF/Triangle.gltf");
  m.json["materials"] = {{{"name", "glow"}, {"emissiveFactor", {1, 0.5, 0}}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 6.5}}}}}}};
  m.json["meshes"][0]["primitives"][0]["material"] = 0;
  m.json["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  EXPECT_EQ(s.materials[0].emissiveStrength, 6.5f);
  EXPECT_FALSE(s.materials[0].unlit);
  m.json["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = -1;
  EXPECT_TRUE(startsWith(load(m).error, "material 'glow' has an emissiveStrength that is not a non-negative number")) << load(m).error;
}

// Triangle strips and fans become triangle lists with the spec's winding (glTF 2.0,
// 3.7.2.1), on the glTF Asset Generator's quads (assimp's copy): strip 0 1 2 3 is
// (0 1 2) (2 1 3), fan 0 1 2 3 is (0 1 2) (0 2 3); both cover the quad that the
// triangle-list version (mode 4) covers, with the same facing.
TEST(GltfFeatures, StripsAndFansBecomeTriangleLists) {
  const std::string dir = "assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/";
  auto area = [](const GltfPrimitive& p) {
    double a = 0;  // signed, in the xy plane where the quads lie
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
      const float* v0 = &p.positions[3 * p.indices[t]];
      const float* v1 = &p.positions[3 * p.indices[t + 1]];
      const float* v2 = &p.positions[3 * p.indices[t + 2]];
      a += 0.5 * ((v1[0] - v0[0]) * (v2[1] - v0[1]) - (v2[0] - v0[0]) * (v1[1] - v0[1]));
    }
    return a;
  };
  const auto list = load(readModel(dir + "Mesh_PrimitiveMode_06.gltf"));
  ASSERT_EQ(list.error, "");
  const double want = area(list.primitives[0]);
  EXPECT_NEAR(std::abs(want), 1.0, 1e-6);
  const auto strip = load(readModel(dir + "Mesh_PrimitiveMode_04.gltf"));
  ASSERT_EQ(strip.error, "");
  EXPECT_EQ(strip.primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3}));
  EXPECT_NEAR(area(strip.primitives[0]), want, 1e-6);
  const auto fan = load(readModel(dir + "Mesh_PrimitiveMode_05.gltf"));
  ASSERT_EQ(fan.error, "");
  EXPECT_EQ(fan.primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_NEAR(area(fan.primitives[0]), want, 1e-6);
}

// assimp's glTF 2.0 test models that are broken on purpose: each is refused, and the
// message names its defect.
TEST(GltfFeatures, AssimpsBrokenModelsAreRefusedWithTheirDefect) {
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "POSITION accessor 2 holds a non-finite value"},
      {"IncorrectVertexArrays/Cube.gltf", "a triangle primitive has 35 indices, not a multiple of 3"},
      {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "index 65535 at position 0 is out of range for 24 vertices"},
      {"IndexOutOfRange/IndexOutOfRange.gltf", "index 255 at position 0 is out of range for 24 vertices"},
      {"RecursiveNodes/RecursiveNodes.gltf", "the node hierarchy has a cycle"},
      {"TestNoRootNode/NoScene.gltf", "the model has no triangle primitives to draw (its scene has no node with a mesh)"},
      {"TestNoRootNode/SceneWithoutNodes.gltf", "the model has no triangle primitives to draw (its scene has no node with a mesh)"},
      {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", "the model requires the glTF extension KHR_technique_webgl (custom shader techniques)"},
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", "the model has only points or lines (1 primitive), which lumicap does not draw"},
      {"wrongTypes/badArray.gltf", "not valid glTF 2.0: meshes[0].primitives must be an array (it is an object)"},
      {"wrongTypes/badExtension.gltf", "not valid glTF 2.0: materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform must be an object (it is a string)"},
      {"wrongTypes/badNumber.gltf", "not valid glTF 2.0: materials[0].normalTexture.index is missing (required)"},
      {"wrongTypes/badObject.gltf", "not valid glTF 2.0: materials[0].pbrMetallicRoughness must be an object (it is an array)"},
      {"wrongTypes/badString.gltf", "not valid glTF 2.0: scenes[0].name must be a string (it is a number)"},
      {"wrongTypes/badUint.gltf", "not valid glTF 2.0: materials[0].pbrMetallicRoughness.baseColorTexture.index must be a non-negative integer (it is a number)"},
  };
  for (const auto& [file, message] : broken) {
    const std::string path = "assimp/" + file;
    const GltfScene s = file.size() > 4 && file.substr(file.size() - 4) == ".glb" ? loadGlb(path) : load(readModel(path));
    EXPECT_TRUE(startsWith(s.error, message)) << file << ": " << s.error;
    EXPECT_TRUE(s.primitives.empty()) << file;
  }
  // SchemaFailures/sceneWrongType.gltf also lacks its .bin: the schema is checked first.
  const auto text = readAll(kModels + "assimp/SchemaFailures/sceneWrongType.gltf");
  EXPECT_EQ(loadGltf(text.data(), text.size(), false).error, "not valid glTF 2.0: scene must be a non-negative integer (it is a string)");
}

// BoxBadNormals: four vertices have a zero NORMAL (they shaded black, NaN): they get their
// faces' normal, with a warning; the others keep theirs.
TEST(GltfFeatures, ZeroLengthNormalsAreReplacedByFaceNormals) {
  const auto s = loadGlb("assimp/BoxBadNormals-glTF-Binary/BoxBadNormals.glb");
  ASSERT_EQ(s.error, "");
  const auto& n = s.primitives[0].normals;
  int zero = 0;
  for (std::size_t i = 0; 3 * i < n.size(); ++i) zero += std::hypot(n[3 * i], n[3 * i + 1], n[3 * i + 2]) < 1e-6 ? 1 : 0;
  EXPECT_EQ(zero, 0);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_EQ(s.warnings[0], "4 of 24 vertices had a zero-length NORMAL: given their faces' normal instead");
}

// Animation data (skins, morph targets, channels) as the file has it, read independently
// from the JSON and the raw .bin: the posing itself is checked against three.js
// (e2e/gltf-animation.spec.ts).
TEST(GltfFeatures, AnimationDataIsReadAsTheFileHasIt) {
  const auto interp = readModel("InterpolationTest/glTF/InterpolationTest.gltf");
  const auto s = load(interp);
  ASSERT_EQ(s.error, "");
  ASSERT_EQ(s.animations.size(), interp.json["animations"].size());
  for (std::size_t a = 0; a < s.animations.size(); ++a) {
    const auto& want = interp.json["animations"][a];
    ASSERT_EQ(s.animations[a].channels.size(), want["channels"].size());
    EXPECT_EQ(s.animations[a].name, want["name"].get<std::string>());
    const auto& ch = want["channels"][0];
    const auto& sampler = want["samplers"][ch["sampler"].get<std::size_t>()];
    const auto& got = s.animations[a].channels[0];
    EXPECT_EQ(got.node, ch["target"]["node"].get<int>());
    const std::string path = ch["target"]["path"];
    EXPECT_EQ(static_cast<int>(got.path), path == "translation" ? 0 : path == "rotation" ? 1 : path == "scale" ? 2 : 3);
    const std::string interpolation = sampler["interpolation"];
    EXPECT_EQ(static_cast<int>(got.interpolation), interpolation == "STEP" ? 0 : interpolation == "LINEAR" ? 1 : 2);
    EXPECT_EQ(got.times, rawFloats(interp, sampler["input"].get<int>()));
    EXPECT_EQ(got.values, rawFloats(interp, sampler["output"].get<int>()));
    EXPECT_FLOAT_EQ(s.animations[a].durationSeconds, got.times.back());
  }
  // Every node's parent is the node that lists it as a child.
  for (std::size_t n = 0; n < interp.json["nodes"].size(); ++n)
    for (const auto& c : interp.json["nodes"][n].value("children", nlohmann::json::array())) EXPECT_EQ(s.nodes[c.get<std::size_t>()].parent, static_cast<int>(n));

  const auto fox = readModel("Fox/glTF/Fox.gltf");
  const auto f = load(fox);
  ASSERT_EQ(f.error, "");
  ASSERT_EQ(f.skins.size(), 1u);
  const auto& skin = fox.json["skins"][0];
  EXPECT_EQ(f.skins[0].joints, skin["joints"].get<std::vector<int>>());
  EXPECT_EQ(f.skins[0].inverseBindMatrices, rawFloats(fox, skin["inverseBindMatrices"].get<int>()));
  ASSERT_EQ(f.primitives.size(), 1u);
  EXPECT_EQ(f.primitives[0].skin, 0);
  EXPECT_EQ(f.primitives[0].weights, rawFloats(fox, fox.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"].get<int>()));
  EXPECT_EQ(f.primitives[0].joints.size(), f.primitives[0].weights.size());

  const auto cube = readModel("KhronosSampleModels/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf");
  const auto c = load(cube);
  ASSERT_EQ(c.error, "");
  const auto& targets = cube.json["meshes"][0]["primitives"][0]["targets"];
  ASSERT_EQ(c.primitives[0].targetPositions.size(), targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    EXPECT_EQ(c.primitives[0].targetPositions[t], rawFloats(cube, targets[t]["POSITION"].get<int>()));
    EXPECT_EQ(c.primitives[0].targetNormals[t], rawFloats(cube, targets[t]["NORMAL"].get<int>()));
  }
  EXPECT_TRUE(c.warnings.empty());  // morph targets and animations are no longer "not applied"
}

TEST(GltfFeatures, BrokenAnimationDataIsRefusedByName) {
  const auto fox = readModel("Fox/glTF/Fox.gltf");
  auto expectRefused = [&](const std::function<void(nlohmann::json&)>& change, const std::string& message) {
    auto m = fox;
    change(m.json);
    const auto s = load(m);
    EXPECT_TRUE(startsWith(s.error, message)) << s.error;
    EXPECT_TRUE(s.primitives.empty());
  };
  // (json::array: a braced single element is an array under gcc but the element itself under clang.)
  expectRefused([](auto& j) { j["skins"][0]["joints"] = nlohmann::json::array({j["skins"][0]["joints"][0]}); j["skins"][0].erase("inverseBindMatrices"); }, "a JOINTS_0 value (");
  expectRefused([](auto& j) { j["skins"][0]["joints"][0] = 999; }, "skin 0 refers to missing joint node 999");
  expectRefused([](auto& j) { j["animations"][0]["channels"][0]["target"]["node"] = 999; }, "animation 0 targets missing node 999");
  expectRefused([](auto& j) { j["animations"][0]["channels"][0]["target"]["path"] = "colour"; }, "animation 0 has target path 'colour', not a glTF 2.0 one");
  expectRefused([](auto& j) { j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"; }, "animation 0 has ");  // a third of the values CUBICSPLINE needs
  expectRefused([](auto& j) { j["animations"][0]["samplers"][0]["input"] = j["animations"][0]["samplers"][0]["output"]; }, "animation input accessor");
}

// Clearcoat, sheen, transmission and volume on an edited Duck: each factor and texture
// slot read as written; a volume with a non-positive attenuationDistance refused.
TEST(GltfFeatures, LayeredMaterialExtensionsAreRead) {
  auto m = readModel("KhronosSampleModels/Duck/glTF/Duck.gltf");
  m.json["materials"][0]["extensions"] = {
      {"KHR_materials_clearcoat", {{"clearcoatFactor", 0.7}, {"clearcoatRoughnessFactor", 0.2}, {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.5}}}}},
      {"KHR_materials_sheen", {{"sheenColorFactor", {0.1, 0.2, 0.3}}, {"sheenRoughnessFactor", 0.4}, {"sheenColorTexture", {{"index", 0}}}}},
      {"KHR_materials_transmission", {{"transmissionFactor", 0.9}, {"transmissionTexture", {{"index", 0}}}}},
      {"KHR_materials_volume", {{"thicknessFactor", 0.25}, {"attenuationDistance", 2.0}, {"attenuationColor", {0.5, 0.6, 0.7}}}},
  };
  m.json["extensionsRequired"] = {"KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_transmission", "KHR_materials_volume"};
  m.json["extensionsUsed"] = m.json["extensionsRequired"];
  const auto s = load(m);
  ASSERT_EQ(s.error, "");
  const auto& g = s.materials[0];
  EXPECT_FLOAT_EQ(g.clearcoatFactor, 0.7f);
  EXPECT_FLOAT_EQ(g.clearcoatRoughnessFactor, 0.2f);
  EXPECT_EQ(g.clearcoatNormalTexture.image, 0);
  EXPECT_FLOAT_EQ(g.clearcoatNormalScale, 0.5f);
  EXPECT_EQ(g.clearcoatTexture.image, -1);
  EXPECT_EQ(g.sheenColorFactor, (std::array<float, 3>{0.1f, 0.2f, 0.3f}));
  EXPECT_FLOAT_EQ(g.sheenRoughnessFactor, 0.4f);
  EXPECT_EQ(g.sheenColorTexture.image, 0);
  EXPECT_FLOAT_EQ(g.transmissionFactor, 0.9f);
  EXPECT_EQ(g.transmissionTexture.image, 0);
  EXPECT_FLOAT_EQ(g.thicknessFactor, 0.25f);
  EXPECT_FLOAT_EQ(g.attenuationDistance, 2.0f);
  EXPECT_EQ(g.attenuationColor, (std::array<float, 3>{0.5f, 0.6f, 0.7f}));
  m.json["materials"][0]["extensions"]["KHR_materials_volume"]["attenuationDistance"] = 0;
  EXPECT_TRUE(startsWith(load(m).error, "material 'blinn3-fx' has a negative thickness or an attenuationDistance that is not positive")) << load(m).error;
}

}  // namespace
}  // namespace lumicap
