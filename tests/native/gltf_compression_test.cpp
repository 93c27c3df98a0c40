// Compressed glTF geometry (issue #20): KHR_draco_mesh_compression and
// EXT_meshopt_compression, decoded by the upstream decoders (gltf_decompress.h).
// Two independent references:
//   - the uncompressed twin: gltfpack run on the same model with the same settings but
//     without compression (-c / -cc) writes the same quantised vertices, so meshopt's
//     decoded geometry must equal the twin's; Draco's Box against the plain Box of the
//     same sample (Draco quantises, so within its quantisation step);
//   - the native upstream decoders: natively this test links Debian's libdraco and
//     libmeshoptimizer; the digests below are what they decode to, so the wasm build
//     (the same versions compiled from Debian's sources) must give the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "lumicap/gltf_model.h"
#include "test_assets.h"

namespace lumicap {
namespace {

using test_assets::kModels;
using test_assets::readAll;
using json = nlohmann::json;

GltfScene loadGlb(const std::vector<std::uint8_t>& bytes) { return loadGltf(bytes.data(), bytes.size(), true); }
GltfScene loadGlb(const std::string& path) { return loadGlb(readAll(kModels + path)); }

GltfScene loadGltfFile(const std::string& path) {
  const auto dir = kModels + path.substr(0, path.find_last_of('/') + 1);
  const auto text = readAll(kModels + path);
  const auto j = json::parse(text.begin(), text.end());
  GltfExternalFiles files;
  for (const char* list : {"buffers", "images"})
    if (j.contains(list))
      for (const auto& e : j[list])
        if (e.contains("uri")) files[e["uri"]] = readAll(dir + e["uri"].get<std::string>());
  return loadGltf(text.data(), text.size(), false, files);
}

// A .glb split into its JSON and BIN chunk, and put back together (for edited files).
struct Glb {
  json doc;
  std::vector<std::uint8_t> bin;
};
std::uint32_t u32(const std::uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24); }
Glb splitGlb(const std::vector<std::uint8_t>& b) {
  const std::uint32_t jsonLength = u32(&b[12]);
  Glb g{json::parse(b.begin() + 20, b.begin() + 20 + jsonLength), {}};
  const std::size_t at = 20 + jsonLength;
  if (at + 8 <= b.size()) g.bin.assign(b.begin() + static_cast<long>(at + 8), b.begin() + static_cast<long>(at + 8 + u32(&b[at])));
  return g;
}
std::vector<std::uint8_t> packGlb(const Glb& g) {
  std::string text = g.doc.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> bin = g.bin;
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out;
  auto put = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put(0x46546C67u), put(2), put(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  put(static_cast<std::uint32_t>(text.size())), put(0x4E4F534Au);
  out.insert(out.end(), text.begin(), text.end());
  put(static_cast<std::uint32_t>(bin.size())), put(0x004E4942u);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

// How far a decoded vertex may be from its twin, per attribute.
struct Tolerance {
  float position, normal, texcoord;
};

bool sameVertex(const GltfPrimitive& a, std::size_t i, const GltfPrimitive& b, std::size_t j, const Tolerance& t) {
  for (std::size_t k = 0; k < 3; ++k)
    if (std::abs(a.positions[3 * i + k] - b.positions[3 * j + k]) > t.position || std::abs(a.normals[3 * i + k] - b.normals[3 * j + k]) > t.normal) return false;
  for (std::size_t k = 0; k < 2; ++k)
    if (std::abs(a.texcoords[2 * i + k] - b.texcoords[2 * j + k]) > t.texcoord) return false;
  return true;
}

// Squared distance between vertex i of a and vertex j of b over all three attributes.
float distance2(const GltfPrimitive& a, std::size_t i, const GltfPrimitive& b, std::size_t j) {
  float d = 0;
  for (std::size_t k = 0; k < 3; ++k) d += std::pow(a.positions[3 * i + k] - b.positions[3 * j + k], 2.0f) + std::pow(a.normals[3 * i + k] - b.normals[3 * j + k], 2.0f);
  for (std::size_t k = 0; k < 2; ++k) d += std::pow(a.texcoords[2 * i + k] - b.texcoords[2 * j + k], 2.0f);
  return d;
}

// The triangles of a primitive as a sorted list, each vertex given as its nearest twin
// vertex within the tolerance (and a twin vertex as the first exact copy of it, so
// duplicated vertices compare equal), each triangle as the least of its three rotations
// (the same winding). Encoders reorder vertices and rotate triangles (meshopt's index
// codec, Draco's edgebreaker); the surface is what must match.
std::vector<std::array<std::size_t, 3>> triangles(const GltfPrimitive& p, const GltfPrimitive& twin, const Tolerance& t) {
  const std::size_t n = p.positions.size() / 3, m = twin.positions.size() / 3;
  std::vector<std::size_t> id(n, SIZE_MAX);
  for (std::size_t i = 0; i < n; ++i) {
    float best = INFINITY;
    for (std::size_t j = 0; j < m; ++j)
      if (sameVertex(p, i, twin, j, t) && distance2(p, i, twin, j) < best) best = distance2(p, i, twin, j), id[i] = j;
    EXPECT_NE(id[i], SIZE_MAX) << "vertex " << i << " has no twin";
    if (id[i] == SIZE_MAX) return {};
    for (std::size_t j = 0; j < id[i]; ++j)
      if (sameVertex(twin, j, twin, id[i], {0, 0, 0})) {
        id[i] = j;
        break;
      }
  }
  std::vector<std::array<std::size_t, 3>> out;
  for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
    const std::array<std::size_t, 3> v{id[p.indices[f]], id[p.indices[f + 1]], id[p.indices[f + 2]]};
    out.push_back(std::min({v, std::array<std::size_t, 3>{v[1], v[2], v[0]}, std::array<std::size_t, 3>{v[2], v[0], v[1]}}));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The decoded model has its uncompressed twin's surface, primitive by primitive.
void expectSameSurface(const GltfScene& decoded, const GltfScene& twin, const Tolerance& t) {
  ASSERT_TRUE(decoded.error.empty()) << decoded.error;
  ASSERT_TRUE(twin.error.empty()) << twin.error;
  ASSERT_EQ(decoded.primitives.size(), twin.primitives.size());
  for (std::size_t i = 0; i < twin.primitives.size(); ++i) {
    const auto &a = decoded.primitives[i], &b = twin.primitives[i];
    ASSERT_EQ(a.positions.size(), b.positions.size()) << "primitive " << i;
    ASSERT_EQ(a.indices.size(), b.indices.size()) << "primitive " << i;
    EXPECT_EQ(triangles(a, b, t), triangles(b, b, t)) << "primitive " << i;
  }
}

TEST(GltfCompression, MeshoptDecodesToTheUncompressedTwinExactly) {
  // gltfpack -c (no filters) against gltfpack with the same quantisation: the same
  // vertex values (tolerance 0) in the same order, the same triangles (meshopt's index
  // codec may rotate a triangle's vertices, so they are compared as a set).
  const auto decoded = loadGlb("gltfpack/Duck-meshopt.glb"), twin = loadGlb("gltfpack/Duck-quantised.glb");
  expectSameSurface(decoded, twin, {0, 0, 0});
  ASSERT_EQ(decoded.primitives.size(), 1u);
  EXPECT_EQ(decoded.primitives[0].positions, twin.primitives[0].positions);
  EXPECT_EQ(decoded.primitives[0].texcoords, twin.primitives[0].texcoords);
  EXPECT_EQ(decoded.primitives[0].normals, twin.primitives[0].normals);
}

TEST(GltfCompression, MeshoptFilteredNormalsMatchTheTwinWithinTheirQuantisation) {
  // gltfpack -cc orders vertices for compression and stores normals with the OCTAHEDRAL
  // filter (8 bits per component, gltfpack's default -vn), the twin as 8-bit normalised
  // vectors: both quantise the same unit vector, so they differ by at most about two
  // 8-bit steps (2/127 = 0.016); 0.03 allows one more. Positions and uvs: exact. Without
  // the filter the normals would be raw octahedral values and find no twin.
  expectSameSurface(loadGlb("gltfpack/Lantern-meshopt-cc.glb"), loadGlb("gltfpack/Lantern-quantised.glb"), {0, 0.03f, 0});
  expectSameSurface(loadGlb("gltfpack/CesiumMan-meshopt-cc.glb"), loadGlb("gltfpack/CesiumMan-quantised.glb"), {0, 0.03f, 0});
}

TEST(GltfCompression, DracoBoxMatchesThePlainBoxWithinItsQuantisation) {
  // Draco reorders vertices and quantises (its defaults: 14-bit positions over the 1 m
  // box, 10-bit normals, 12-bit uvs; 1e-3 / 1e-2 / 1e-3 are several steps): every decoded
  // vertex has a twin in the plain Box of the same sample, and the triangles are the same.
  expectSameSurface(loadGlb("Box/glTF_Binary/Box_Draco.glb"), loadGlb("Box/glTF_Binary/Box.glb"), {1e-3f, 1e-2f, 1e-3f});
}

// FNV-1a over every primitive's decoded arrays.
std::uint64_t digest(const GltfScene& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const std::uint8_t*>(p)[i]) * 1099511628211ull;
  };
  for (const auto& p : s.primitives) {
    add(p.positions.data(), p.positions.size() * 4);
    add(p.texcoords.data(), p.texcoords.size() * 4);
    add(p.indices.data(), p.indices.size() * 4);
  }
  return h;
}

TEST(GltfCompression, WasmDecodesTheSameBytesAsTheNativeUpstreamDecoders) {
  // Natively these are Debian's libdraco 1.5.5 and libmeshoptimizer 0.18 (ldd
  // lumicap_tests); the values were printed by this test's native run. The wasm build
  // and the ASan build compile the decoders from Debian's sources: the same bytes.
  const std::pair<std::string, std::uint64_t> expected[] = {
      {"Box/glTF_Binary/Box_Draco.glb", 0x2d6057a19dedd2c3ull},
      {"assimp/draco/2CylinderEngine.gltf", 0x2ad6f8b4ca270d64ull},
      {"gltfpack/Duck-meshopt.glb", 0xde0e6eb345d6572full},
      {"gltfpack/Lantern-meshopt-cc.glb", 0x449842c473ddc004ull},
      {"gltfpack/CesiumMan-meshopt-cc.glb", 0x4525cfdfd30cf28ull},
  };
  for (const auto& [path, want] : expected) {
    const auto scene = path.substr(path.size() - 4) == ".glb" ? loadGlb(path) : loadGltfFile(path);
    ASSERT_TRUE(scene.error.empty()) << path << ": " << scene.error;
    EXPECT_EQ(digest(scene), want) << path << std::hex << " digest 0x" << digest(scene);
  }
}

TEST(GltfCompression, DracoCylinderEngineDecodesEveryPrimitive) {
  // 2CylinderEngine (assimp's test set): 115 Draco primitives in one buffer; every
  // index in range and every normal unit length (Draco's octahedral normals).
  const auto s = loadGltfFile("assimp/draco/2CylinderEngine.gltf");
  ASSERT_TRUE(s.error.empty()) << s.error;
  EXPECT_EQ(s.primitives.size(), 115u);
  for (const auto& p : s.primitives) {
    for (const auto i : p.indices) ASSERT_LT(i, p.positions.size() / 3);
    for (std::size_t v = 0; v + 2 < p.normals.size(); v += 3) ASSERT_NEAR(std::hypot(p.normals[v], p.normals[v + 1], p.normals[v + 2]), 1.0, 1e-3);
  }
}

// ---- Damaged and hostile compressed files: refused with the reason, never decoded wrong ----

std::string loadError(const Glb& g) {
  const auto s = loadGlb(packGlb(g));
  return s.error;
}

TEST(GltfCompression, DamagedDracoStreamIsRefusedByName) {
  auto g = splitGlb(readAll(kModels + "Box/glTF_Binary/Box_Draco.glb"));
  const auto view = g.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<std::size_t>();
  const auto offset = g.doc["bufferViews"][view].value("byteOffset", std::size_t{0});
  // Half the stream cut away (its length too), then its header overwritten.
  auto cut = g;
  cut.doc["bufferViews"][view]["byteLength"] = cut.doc["bufferViews"][view]["byteLength"].get<std::size_t>() / 2;
  EXPECT_NE(loadError(cut).find("the Draco data cannot be decoded"), std::string::npos) << loadError(cut);
  auto garbled = g;
  for (std::size_t i = 0; i < 8; ++i) garbled.bin[offset + i] = 0xAB;
  EXPECT_NE(loadError(garbled).find("the Draco data cannot be decoded"), std::string::npos) << loadError(garbled);
  auto missing = g;
  missing.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["POSITION"] = 99;
  EXPECT_NE(loadError(missing).find("has no attribute 99"), std::string::npos) << loadError(missing);
}

TEST(GltfCompression, DamagedMeshoptDataIsRefusedByName) {
  auto g = splitGlb(readAll(kModels + "gltfpack/Duck-meshopt.glb"));
  std::size_t v = 0;
  while (!g.doc["bufferViews"][v].contains("extensions")) ++v;
  auto& e = g.doc["bufferViews"][v]["extensions"]["EXT_meshopt_compression"];
  const auto offset = e.value("byteOffset", std::size_t{0}), length = e["byteLength"].get<std::size_t>();
  auto garbled = g;
  for (std::size_t i = 0; i < length; ++i) garbled.bin[offset + i] = static_cast<std::uint8_t>(i * 37u + 11u);
  EXPECT_NE(loadError(garbled).find("is malformed (meshopt decoder error"), std::string::npos) << loadError(garbled);
  auto huge = g;
  huge.doc["bufferViews"][v]["extensions"]["EXT_meshopt_compression"]["count"] = 2000000000u;
  EXPECT_NE(loadError(huge).find("is more than the"), std::string::npos) << loadError(huge);
  auto badStride = g;
  badStride.doc["bufferViews"][v]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 6;
  const auto strideError = loadError(badStride);
  EXPECT_TRUE(strideError.find("byteStride must be") != std::string::npos) << strideError;
  auto pastEnd = g;
  pastEnd.doc["bufferViews"][v]["extensions"]["EXT_meshopt_compression"]["byteOffset"] = g.bin.size();
  EXPECT_NE(loadError(pastEnd).find("run past the end of buffer"), std::string::npos) << loadError(pastEnd);
}

TEST(GltfCompression, AnUncompressedViewOnTheFallbackBufferIsRefused) {
  auto g = splitGlb(readAll(kModels + "gltfpack/Duck-meshopt.glb"));
  std::size_t v = 0;
  while (!g.doc["bufferViews"][v].contains("extensions")) ++v;
  const auto fallback = g.doc["bufferViews"][v]["buffer"];
  g.doc["bufferViews"][v].erase("extensions");
  g.doc["bufferViews"][v]["buffer"] = fallback;
  const auto error = loadError(g);
  EXPECT_NE(error.find("meshopt fallback buffer"), std::string::npos) << error;
}

}  // namespace
}  // namespace lumicap
