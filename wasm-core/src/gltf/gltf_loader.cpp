// glTF 2.0 through tinygltf (well kept, header-only, what the project design names).
// tinygltf parses and resolves buffers; images are not decoded (no stb_image): their
// bytes pass through for the browser's decoder. We add the validation tinygltf leaves
// to the caller: buffer-view and accessor bounds, index ranges, count limits.
// Bounds are summed in 64 bits (size_t is 32 bits in wasm, where 32-bit sums wrapped),
// counts are checked against the model's budget before anything is allocated, and the
// JSON is checked before tinygltf sees it (gltf_json_guard.h).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_FS
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <fstream>  // tinygltf's writer uses it even with TINYGLTF_NO_FS
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "gltf_decompress.h"
#include "gltf_json_guard.h"
#include "lumicap/gltf_model.h"

namespace lumicap {
namespace {

struct LoadError {
  std::string message;
};

[[noreturn]] void fail(const std::string& message) { throw LoadError{message}; }

using gltf_guard::clip;
constexpr std::size_t kMaxNameChars = 80;  // an untrusted name or URI in a message

// ---- tinygltf callbacks: files from the caller's map (and the decoded buffers), images kept encoded ----
struct FileSet {
  const GltfExternalFiles* caller;
  const GltfExternalFiles* decoded;  // gltf_decompress's buffers, by their own URIs
  const std::vector<std::uint8_t>* find(const std::string& path) const {
    for (const auto* files : {decoded, caller}) {
      const auto it = files->find(path);
      if (it != files->end()) return &it->second;
    }
    return nullptr;
  }
};
bool fileExists(const std::string& path, void* user) { return static_cast<const FileSet*>(user)->find(path) != nullptr; }
std::string expandPath(const std::string& path, void*) { return path; }
bool readFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto* file = static_cast<const FileSet*>(user)->find(path);
  if (file == nullptr) {
    if (err) *err += "external file '" + clip(path, kMaxNameChars) + "' was not provided";
    return false;
  }
  out->assign(file->begin(), file->end());
  return true;
}
bool writeFile(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
bool keepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);  // encoded, for the browser
  image->width = image->height = 0;
  return true;
}

std::string sniffMime(const std::vector<std::uint8_t>& b, const std::string& declared) {
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  return declared;
}

// The bytes an accessor reads, [begin, end) within its buffer, summed in 64 bits.
struct ByteRange {
  std::uint64_t begin = 0, end = 0;
};

// Checks view and accessor bounds (64-bit sums: no wrap for values below 2^32, which
// gltf_guard ensures) and returns the start of the accessor's data.
const unsigned char* checkedData(const tinygltf::Model& m, const tinygltf::Accessor& a, std::uint64_t element, std::uint64_t stride, const std::string& what) {
  const auto& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(m.buffers.size())) fail(what + " buffer view refers to a missing buffer");
  const auto& buffer = m.buffers[static_cast<std::size_t>(view.buffer)];
  const std::uint64_t viewEnd = static_cast<std::uint64_t>(view.byteOffset) + view.byteLength;
  if (viewEnd > buffer.data.size()) fail(what + " buffer view runs past the end of its buffer (" + std::to_string(viewEnd) + " > " + std::to_string(buffer.data.size()) + " bytes)");
  if (stride < element) fail(what + " buffer view's byteStride " + std::to_string(stride) + " is smaller than an element (" + std::to_string(element) + " bytes)");
  if (a.count > 0) {
    const std::uint64_t last = static_cast<std::uint64_t>(a.byteOffset) + (static_cast<std::uint64_t>(a.count) - 1) * stride + element;
    if (last > view.byteLength) fail(what + " reads past the end of its buffer view");
  }
  return buffer.data.data() + view.byteOffset + a.byteOffset;
}

// One component of an attribute element as a float (normalised integers to [0, 1] or
// [-1, 1] as the spec's equations; KHR_mesh_quantization's unnormalised integers as is).
float decodeComponent(const unsigned char* p, int componentType, bool normalized, const std::string& name) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0f : *p;
    case TINYGLTF_COMPONENT_TYPE_BYTE: { const auto b = *reinterpret_cast<const signed char*>(p); return normalized ? std::max(b / 127.0f, -1.0f) : b; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t u; std::memcpy(&u, p, 2); return normalized ? u / 65535.0f : u; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0f, -1.0f) : v; }
    default: fail(name + " has a component type not allowed for attributes");
  }
}

// The bytes [begin, begin + length) of a buffer view, bounds-checked.
const unsigned char* checkedViewBytes(const tinygltf::Model& m, int viewIndex, std::uint64_t offset, std::uint64_t length, const std::string& what) {
  if (viewIndex < 0 || viewIndex >= static_cast<int>(m.bufferViews.size())) fail(what + " refers to a missing buffer view");
  const auto& view = m.bufferViews[static_cast<std::size_t>(viewIndex)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(m.buffers.size())) fail(what + " buffer view refers to a missing buffer");
  const auto& buffer = m.buffers[static_cast<std::size_t>(view.buffer)];
  if (static_cast<std::uint64_t>(view.byteOffset) + view.byteLength > buffer.data.size()) fail(what + " buffer view runs past the end of its buffer");
  if (offset + length > view.byteLength) fail(what + " reads past the end of its buffer view");
  return buffer.data.data() + view.byteOffset + offset;
}

// Sparse substitutions (glTF 2.0, 3.6.2.3): `count` (index, value) pairs replace elements
// of the base values, indices strictly increasing and below the accessor's count.
void applySparse(const tinygltf::Model& m, const tinygltf::Accessor& a, int comps, int compSize, std::vector<float>& out, int stride, int read, const std::string& name) {
  const auto& sp = a.sparse;
  if (sp.count <= 0 || static_cast<std::size_t>(sp.count) > a.count) fail(name + " has " + std::to_string(sp.count) + " sparse substitutions for " + std::to_string(a.count) + " elements");
  const int indexSize = sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ? 4 : 0;
  if (indexSize == 0) fail(name + " sparse indices must be unsigned byte, short or int");
  if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) fail(name + " has a negative sparse byteOffset");
  const auto count = static_cast<std::uint64_t>(sp.count);
  const unsigned char* indices = checkedViewBytes(m, sp.indices.bufferView, static_cast<std::uint64_t>(sp.indices.byteOffset), count * indexSize, name + " sparse indices");
  const std::uint64_t element = static_cast<std::uint64_t>(comps) * compSize;
  const unsigned char* values = checkedViewBytes(m, sp.values.bufferView, static_cast<std::uint64_t>(sp.values.byteOffset), count * element, name + " sparse values");
  std::uint64_t previous = 0;
  for (std::uint64_t k = 0; k < count; ++k) {
    std::uint32_t index = 0;
    if (indexSize == 1) index = indices[k];
    else if (indexSize == 2) { std::uint16_t u; std::memcpy(&u, indices + 2 * k, 2); index = u; }
    else std::memcpy(&index, indices + 4 * k, 4);
    if (index >= a.count) fail(name + " sparse index " + std::to_string(index) + " is out of range for " + std::to_string(a.count) + " elements");
    if (k > 0 && index <= previous) fail(name + " sparse indices are not strictly increasing");
    previous = index;
    for (int c = 0; c < read; ++c) {
      const float v = decodeComponent(values + k * element + static_cast<std::uint64_t>(c) * compSize, a.componentType, a.normalized, name);
      if (!std::isfinite(v)) fail(name + " holds a non-finite sparse value");
      out[index * static_cast<std::size_t>(stride) + static_cast<std::size_t>(c)] = v;
    }
  }
}

// Reads accessor `index` as floats, checking bounds; `want` components per element, or
// any of `accepted` (then the element's own count, padded with `pad` up to `want`: COLOR_0
// is VEC3 or VEC4). `maxCount` elements at most (the model's remaining budget), checked
// before allocating. Sparse substitutions are applied.
std::vector<float> readFloats(const tinygltf::Model& m, int index, int want, const char* what, std::size_t maxCount, const char* budgetName, std::initializer_list<int> accepted = {}, float pad = 0.0f) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) fail(std::string(what) + " accessor " + std::to_string(index) + " does not exist");
  const auto& a = m.accessors[static_cast<std::size_t>(index)];
  const int comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const bool ok = accepted.size() == 0 ? comps == want : std::find(accepted.begin(), accepted.end(), comps) != accepted.end();
  if (!ok) fail(std::string(what) + " accessor " + std::to_string(index) + " has " + std::to_string(comps) + " components, expected " + std::to_string(want));
  const int compSize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (compSize <= 0) fail(std::string(what) + " accessor " + std::to_string(index) + " has an unknown component type");
  const std::string name = std::string(what) + " accessor " + std::to_string(index);
  // Hostile counts are refused before anything is allocated.
  if (a.count > maxCount) fail(name + " has " + std::to_string(a.count) + " elements: more than the " + std::to_string(maxCount) + " " + budgetName);
  const int read = std::min(comps, want);
  std::vector<float> out(a.count * static_cast<std::size_t>(want), 0.0f);  // no buffer view: zeros (sparse may add to them)
  if (read < want)
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = read; c < want; ++c) out[i * static_cast<std::size_t>(want) + static_cast<std::size_t>(c)] = pad;
  if (a.bufferView >= static_cast<int>(m.bufferViews.size())) fail(name + " refers to a missing buffer view");
  if (a.bufferView >= 0) {
    const std::uint64_t element = static_cast<std::uint64_t>(comps) * static_cast<std::uint64_t>(compSize);
    const auto& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const std::uint64_t stride = view.byteStride ? view.byteStride : element;
    const unsigned char* base = checkedData(m, a, element, stride, name);
    for (std::size_t i = 0; i < a.count; ++i) {
      const unsigned char* e = base + i * stride;
      for (int c = 0; c < read; ++c) {
        const float v = decodeComponent(e + c * compSize, a.componentType, a.normalized, name);
        if (!std::isfinite(v)) fail(name + " holds a non-finite value");
        out[i * static_cast<std::size_t>(want) + static_cast<std::size_t>(c)] = v;
      }
    }
  }
  if (a.sparse.isSparse) applySparse(m, a, comps, compSize, out, want, read, name);
  return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, std::size_t vertexCount, std::size_t maxCount) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) fail("index accessor " + std::to_string(index) + " does not exist");
  const auto& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.type != TINYGLTF_TYPE_SCALAR) fail("index accessor " + std::to_string(index) + " is not scalar");
  if (a.sparse.isSparse) fail("index accessor " + std::to_string(index) + " is sparse: sparse substitutions are supported for vertex attributes, not for indices");
  if (a.count > maxCount) fail("index accessor " + std::to_string(index) + " has " + std::to_string(a.count) + " elements: more than the " + std::to_string(maxCount) + " indices the model has left of its budget");
  const int size = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ? 4 : 0;
  if (size == 0) fail("index accessor " + std::to_string(index) + " must be unsigned byte, short or int");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) fail("index accessor " + std::to_string(index) + " has no valid buffer view");
  const auto& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::uint64_t stride = view.byteStride ? view.byteStride : static_cast<std::uint64_t>(size);
  const unsigned char* base = checkedData(m, a, static_cast<std::uint64_t>(size), stride, "index accessor " + std::to_string(index));
  std::vector<std::uint32_t> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = base + i * stride;
    std::uint32_t v = 0;
    if (size == 1) v = *p;
    else if (size == 2) { std::uint16_t u; std::memcpy(&u, p, 2); v = u; }
    else std::memcpy(&v, p, 4);
    if (v >= vertexCount) fail("index " + std::to_string(v) + " at position " + std::to_string(i) + " is out of range for " + std::to_string(vertexCount) + " vertices");
    out[i] = v;
  }
  return out;
}

void deriveNormals(GltfPrimitive& p) {
  const std::size_t n = p.positions.size() / 3;
  std::vector<glm::vec3> acc(n, glm::vec3(0));
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    const auto a = glm::make_vec3(&p.positions[3 * p.indices[t]]), b = glm::make_vec3(&p.positions[3 * p.indices[t + 1]]), c = glm::make_vec3(&p.positions[3 * p.indices[t + 2]]);
    const glm::vec3 f = glm::cross(b - a, c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) acc[p.indices[t + static_cast<std::size_t>(k)]] += f;
  }
  p.normals.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const float len = glm::length(acc[i]);
    const glm::vec3 v = len > 0 ? acc[i] / len : glm::vec3(0, 1, 0);
    p.normals[3 * i] = v.x, p.normals[3 * i + 1] = v.y, p.normals[3 * i + 2] = v.z;
  }
  p.normalsDerived = true;
}

// Per-vertex tangents from UV derivatives, accumulated per triangle, then
// Gram-Schmidt against the normal; w is the bitangent's handedness.
void deriveTangents(GltfPrimitive& p) {
  const std::size_t n = p.positions.size() / 3;
  std::vector<glm::vec3> tan(n, glm::vec3(0)), bit(n, glm::vec3(0));
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    const std::uint32_t i0 = p.indices[t], i1 = p.indices[t + 1], i2 = p.indices[t + 2];
    const glm::vec3 e1 = glm::make_vec3(&p.positions[3 * i1]) - glm::make_vec3(&p.positions[3 * i0]);
    const glm::vec3 e2 = glm::make_vec3(&p.positions[3 * i2]) - glm::make_vec3(&p.positions[3 * i0]);
    const glm::vec2 d1 = glm::make_vec2(&p.texcoords[2 * i1]) - glm::make_vec2(&p.texcoords[2 * i0]);
    const glm::vec2 d2 = glm::make_vec2(&p.texcoords[2 * i2]) - glm::make_vec2(&p.texcoords[2 * i0]);
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-20f) continue;
    const glm::vec3 tt = (e1 * d2.y - e2 * d1.y) / det;
    const glm::vec3 bb = (e2 * d1.x - e1 * d2.x) / det;
    for (std::uint32_t i : {i0, i1, i2}) tan[i] += tt, bit[i] += bb;
  }
  p.tangents.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 nn = glm::make_vec3(&p.normals[3 * i]);
    glm::vec3 t = tan[i] - nn * glm::dot(nn, tan[i]);
    if (glm::length(t) < 1e-12f) t = glm::cross(std::abs(nn.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), nn);
    t = glm::normalize(t);
    const float w = glm::dot(glm::cross(nn, t), bit[i]) < 0.0f ? -1.0f : 1.0f;
    p.tangents[4 * i] = t.x, p.tangents[4 * i + 1] = t.y, p.tangents[4 * i + 2] = t.z, p.tangents[4 * i + 3] = w;
  }
  p.tangentsDerived = true;
}

// Triangle strips and fans as triangle lists (glTF 2.0, 3.7.2.1: strip triangle i is
// (i, i + 1, i + 2), every other one flipped to keep the winding; fan i is (0, i + 1, i + 2)).
std::vector<std::uint32_t> triangleList(const std::vector<std::uint32_t>& v, int mode) {
  std::vector<std::uint32_t> out;
  if (v.size() < 3) return out;
  out.reserve(3 * (v.size() - 2));
  for (std::size_t i = 0; i + 2 < v.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) out.insert(out.end(), {v[0], v[i + 1], v[i + 2]});
    else if (i % 2 == 0) out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
    else out.insert(out.end(), {v[i + 1], v[i], v[i + 2]});
  }
  return out;
}

// Vertices whose NORMAL has no direction (a zero vector normalises to NaN and shades
// black) get the area-weighted normal of their faces; returns how many.
std::size_t replaceZeroNormals(GltfPrimitive& p) {
  std::vector<std::size_t> zero;
  for (std::size_t i = 0; 3 * i + 2 < p.normals.size(); ++i)
    if (glm::length(glm::make_vec3(&p.normals[3 * i])) < 1e-6f) zero.push_back(i);
  if (zero.empty()) return 0;
  GltfPrimitive derived;
  derived.positions = p.positions;
  derived.indices = p.indices;
  deriveNormals(derived);
  for (std::size_t i : zero)
    for (int c = 0; c < 3; ++c) p.normals[3 * i + static_cast<std::size_t>(c)] = derived.normals[3 * i + static_cast<std::size_t>(c)];
  return zero.size();
}

glm::mat4 localMatrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[static_cast<std::size_t>(i)]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3) m = glm::translate(m, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) m *= glm::mat4_cast(glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]), static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2])));
  if (node.scale.size() == 3) m = glm::scale(m, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

// KHR_texture_transform's matrix, uv' = T R S uv, in three.js's form (Matrix3.setUvTransform
// with centre 0: u' = sx (c u + s v) + tx, v' = sy (-s u + c v) + ty), which draws the
// extension's own test model (TextureTransformTest) right; column-major.
std::array<float, 9> uvTransform(const tinygltf::Value& t) {
  auto number = [&](const char* key, int i, double fallback) {
    if (!t.Has(key)) return fallback;
    const auto& v = t.Get(key);
    if (i < 0) return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
    return v.IsArray() && static_cast<int>(v.ArrayLen()) > i && v.Get(i).IsNumber() ? v.Get(i).GetNumberAsDouble() : fallback;
  };
  const double tx = number("offset", 0, 0), ty = number("offset", 1, 0), rot = number("rotation", -1, 0);
  const double sx = number("scale", 0, 1), sy = number("scale", 1, 1);
  for (double v : {tx, ty, rot, sx, sy})
    if (!std::isfinite(v)) fail("a KHR_texture_transform holds a non-finite value");
  const double c = std::cos(rot), s = std::sin(rot);
  return {static_cast<float>(sx * c), static_cast<float>(-sy * s), 0, static_cast<float>(sx * s), static_cast<float>(sy * c), 0, static_cast<float>(tx), static_cast<float>(ty), 1};
}

// A material's texture slot (TextureInfo, NormalTextureInfo or OcclusionTextureInfo):
// the image, the texture's sampler and the slot's UV set and transform.
template <typename Info>
GltfTextureRef textureRef(const tinygltf::Model& m, const Info& info, const char* slot, std::vector<std::string>& warnings) {
  GltfTextureRef r;
  const int textureIndex = info.index;
  if (textureIndex < 0) return r;
  if (textureIndex >= static_cast<int>(m.textures.size())) fail("material refers to missing texture " + std::to_string(textureIndex));
  const auto& texture = m.textures[static_cast<std::size_t>(textureIndex)];
  const int source = texture.source;
  if (source < 0 || source >= static_cast<int>(m.images.size())) fail("texture " + std::to_string(textureIndex) + " refers to a missing image");
  r.image = source;
  if (texture.sampler >= static_cast<int>(m.samplers.size())) fail("texture " + std::to_string(textureIndex) + " refers to missing sampler " + std::to_string(texture.sampler));
  if (texture.sampler >= 0) {
    const auto& sm = m.samplers[static_cast<std::size_t>(texture.sampler)];
    r.wrapS = sm.wrapS, r.wrapT = sm.wrapT, r.minFilter = sm.minFilter, r.magFilter = sm.magFilter;
  }
  int texCoord = info.texCoord;
  if (const auto t = info.extensions.find("KHR_texture_transform"); t != info.extensions.end()) {
    r.uvFromTexcoord = uvTransform(t->second);
    if (t->second.Has("texCoord") && t->second.Get("texCoord").IsNumber()) texCoord = static_cast<int>(t->second.Get("texCoord").GetNumberAsDouble());
  }
  if (texCoord < 0 || texCoord > 1) {
    warnings.push_back(std::string("the ") + slot + " texture uses TEXCOORD_" + std::to_string(texCoord) + "; only TEXCOORD_0 and TEXCOORD_1 are loaded, so it is drawn with TEXCOORD_0");
    texCoord = 0;
  }
  r.texCoord = texCoord;
  return r;
}

// A texture slot that lives inside a material extension (a textureInfo tinygltf leaves
// as a generic Value), read as the core slots are.
GltfTextureRef extensionTextureRef(const tinygltf::Model& m, const tinygltf::Value& extension, const char* key, const char* slot, std::vector<std::string>& warnings) {
  tinygltf::TextureInfo info;
  if (!extension.Has(key) || !extension.Get(key).IsObject()) return GltfTextureRef{};
  const auto& t = extension.Get(key);
  if (t.Has("index") && t.Get("index").IsNumber()) info.index = static_cast<int>(t.Get("index").GetNumberAsDouble());
  if (t.Has("texCoord") && t.Get("texCoord").IsNumber()) info.texCoord = static_cast<int>(t.Get("texCoord").GetNumberAsDouble());
  if (t.Has("extensions") && t.Get("extensions").Has("KHR_texture_transform")) info.extensions["KHR_texture_transform"] = t.Get("extensions").Get("KHR_texture_transform");
  return textureRef(m, info, slot, warnings);
}

// Numbers of an extension's property: one (n = 1) or an array of n; absent: unchanged.
void extensionNumbers(const tinygltf::Value& extension, const char* key, float* out, int n, const std::string& material) {
  if (!extension.Has(key)) return;
  const auto& v = extension.Get(key);
  if (n == 1 && v.IsNumber()) out[0] = static_cast<float>(v.GetNumberAsDouble());
  for (int i = 0; n > 1 && v.IsArray() && i < n && i < static_cast<int>(v.ArrayLen()); ++i)
    if (v.Get(i).IsNumber()) out[i] = static_cast<float>(v.Get(i).GetNumberAsDouble());
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(out[i])) fail("material '" + clip(material, kMaxNameChars) + "' has a non-finite " + key);
}

// What each extension lumicap refuses is, for the refusal message.
std::string extensionWhat(const std::string& name) {
  static const std::map<std::string, std::string> what = {
      {"KHR_draco_mesh_compression", "Draco-compressed meshes"},
      {"EXT_meshopt_compression", "meshopt-compressed buffers"},
      {"KHR_materials_pbrSpecularGlossiness", "the specular-glossiness material model"},
      {"KHR_technique_webgl", "custom shader techniques"},
      {"KHR_techniques_webgl", "custom shader techniques"},
      {"KHR_texture_basisu", "Basis Universal (KTX2) textures"},
      {"EXT_texture_webp", "WebP textures"},
      {"KHR_materials_variants", "material variants"},
      {"EXT_mesh_gpu_instancing", "GPU instancing"},
  };
  const auto it = what.find(name);
  return it == what.end() ? "" : " (" + it->second + ")";
}

bool supportedExtension(const std::string& name) {
  for (std::size_t i = 0; i < kSupportedGltfExtensionCount; ++i)
    if (name == kSupportedGltfExtensions[i]) return true;
  return false;
}

std::string supportedList() {
  std::string list;
  for (std::size_t i = 0; i < kSupportedGltfExtensionCount; ++i) list += (i ? ", " : "") + std::string(kSupportedGltfExtensions[i]);
  return list;
}

// ---- Animation data (glTF 2.0, 3.7.2.2, 3.7.3, 3.11) ----

// A primitive's skin, JOINTS_0 / WEIGHTS_0 and morph targets, checked against its node.
void readPosingData(const tinygltf::Model& m, const tinygltf::Node& node, int nodeIndex, const tinygltf::Primitive& prim, GltfPrimitive& p, const GltfLimits& limits) {
  const std::size_t n = p.positions.size() / 3;
  p.node = nodeIndex;
  if (node.skin >= static_cast<int>(m.skins.size())) fail("node " + std::to_string(nodeIndex) + " refers to missing skin " + std::to_string(node.skin));
  const auto joints = prim.attributes.find("JOINTS_0"), weights = prim.attributes.find("WEIGHTS_0");
  if (node.skin >= 0 && joints != prim.attributes.end() && weights != prim.attributes.end()) {
    p.skin = node.skin;
    p.joints = readFloats(m, joints->second, 4, "JOINTS_0", n, "POSITION elements");
    p.weights = readFloats(m, weights->second, 4, "WEIGHTS_0", n, "POSITION elements");
    if (p.joints.size() != 4 * n || p.weights.size() != 4 * n) fail("JOINTS_0 and WEIGHTS_0 must have one element per vertex");
    const auto jointCount = m.skins[static_cast<std::size_t>(node.skin)].joints.size();
    for (const float j : p.joints)
      if (j < 0 || j >= static_cast<float>(jointCount) || j != std::floor(j)) fail("a JOINTS_0 value (" + std::to_string(j) + ") is not a joint of skin " + std::to_string(node.skin) + " (" + std::to_string(jointCount) + " joints)");
  }
  const std::size_t targets = prim.targets.size();
  if (targets * n > limits.maxVertices) fail("the morph targets hold more than " + std::to_string(limits.maxVertices) + " vertices");
  for (std::size_t t = 0; t < targets; ++t) {
    const auto& target = prim.targets[t];
    const auto pos = target.find("POSITION"), nor = target.find("NORMAL");
    p.targetPositions.push_back(pos == target.end() ? std::vector<float>(3 * n, 0.0f) : readFloats(m, pos->second, 3, "morph target POSITION", n, "POSITION elements"));
    p.targetNormals.push_back(nor == target.end() ? std::vector<float>() : readFloats(m, nor->second, 3, "morph target NORMAL", n, "POSITION elements"));
    if (p.targetPositions.back().size() != 3 * n || (!p.targetNormals.back().empty() && p.targetNormals.back().size() != 3 * n)) fail("a morph target has not one element per vertex");
  }
}

void readAnimationData(const tinygltf::Model& m, GltfScene& scene, const GltfLimits& limits) {
  scene.nodes.resize(m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const auto& node = m.nodes[i];
    auto& out = scene.nodes[i];
    for (const int c : node.children) {
      if (c < 0 || c >= static_cast<int>(m.nodes.size())) fail("node " + std::to_string(i) + " has missing child " + std::to_string(c));
      if (scene.nodes[static_cast<std::size_t>(c)].parent >= 0) fail("node " + std::to_string(c) + " has two parents (glTF 2.0 nodes form trees)");
      scene.nodes[static_cast<std::size_t>(c)].parent = static_cast<int>(i);
    }
    if (node.matrix.size() == 16) {
      out.hasMatrix = true;
      for (int k = 0; k < 16; ++k) out.matrix[static_cast<std::size_t>(k)] = static_cast<float>(node.matrix[static_cast<std::size_t>(k)]);
    }
    for (std::size_t k = 0; k < 3 && node.translation.size() == 3; ++k) out.translation[k] = static_cast<float>(node.translation[k]);
    for (std::size_t k = 0; k < 4 && node.rotation.size() == 4; ++k) out.rotation[k] = static_cast<float>(node.rotation[k]);
    for (std::size_t k = 0; k < 3 && node.scale.size() == 3; ++k) out.scale[k] = static_cast<float>(node.scale[k]);
    const auto& w = !node.weights.empty() || node.mesh < 0 || node.mesh >= static_cast<int>(m.meshes.size()) ? node.weights : m.meshes[static_cast<std::size_t>(node.mesh)].weights;
    for (const double v : w) out.weights.push_back(static_cast<float>(v));
    for (const float v : out.translation) if (!std::isfinite(v)) fail("node " + std::to_string(i) + " has a non-finite transform");
    for (const float v : out.rotation) if (!std::isfinite(v)) fail("node " + std::to_string(i) + " has a non-finite transform");
    for (const float v : out.scale) if (!std::isfinite(v)) fail("node " + std::to_string(i) + " has a non-finite transform");
  }
  // A parent chain longer than the node count is a cycle (a node that is its own ancestor).
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    std::size_t steps = 0;
    for (int a = scene.nodes[i].parent; a >= 0; a = scene.nodes[static_cast<std::size_t>(a)].parent)
      if (++steps > scene.nodes.size()) fail("the node hierarchy has a cycle or is implausibly large");
  }
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const auto& skin = m.skins[i];
    GltfSkin out;
    if (skin.joints.size() > limits.maxJoints) fail("skin " + std::to_string(i) + " has " + std::to_string(skin.joints.size()) + " joints, more than " + std::to_string(limits.maxJoints));
    for (const int j : skin.joints) {
      if (j < 0 || j >= static_cast<int>(m.nodes.size())) fail("skin " + std::to_string(i) + " refers to missing joint node " + std::to_string(j));
      out.joints.push_back(j);
    }
    if (skin.inverseBindMatrices >= 0) {
      if (m.accessors.at(static_cast<std::size_t>(skin.inverseBindMatrices)).type != TINYGLTF_TYPE_MAT4) fail("skin " + std::to_string(i) + "'s inverseBindMatrices are not MAT4");
      out.inverseBindMatrices = readFloats(m, skin.inverseBindMatrices, 16, "inverseBindMatrices", out.joints.size(), "joints of its skin");
      if (out.inverseBindMatrices.size() != 16 * out.joints.size()) fail("skin " + std::to_string(i) + " has " + std::to_string(out.inverseBindMatrices.size() / 16) + " inverse bind matrices for " + std::to_string(out.joints.size()) + " joints");
    } else {
      for (std::size_t j = 0; j < out.joints.size(); ++j) out.inverseBindMatrices.insert(out.inverseBindMatrices.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    }
    scene.skins.push_back(std::move(out));
  }
  std::size_t keys = 0;
  std::size_t ignored = 0;
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    const auto& anim = m.animations[a];
    GltfAnimation out;
    out.name = clip(anim.name.empty() ? "animation " + std::to_string(a) : anim.name, kMaxNameChars);
    for (const auto& ch : anim.channels) {
      if (ch.target_node < 0) continue;  // targets no node (an extension's): nothing to pose
      if (ch.target_node >= static_cast<int>(m.nodes.size())) fail("animation " + std::to_string(a) + " targets missing node " + std::to_string(ch.target_node));
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size())) fail("animation " + std::to_string(a) + " refers to missing sampler " + std::to_string(ch.sampler));
      const auto& sm = anim.samplers[static_cast<std::size_t>(ch.sampler)];
      GltfAnimationChannel c;
      c.node = ch.target_node;
      const auto& path = ch.target_path;
      c.path = path == "translation" ? GltfAnimationPath::Translation : path == "rotation" ? GltfAnimationPath::Rotation : path == "scale" ? GltfAnimationPath::Scale : GltfAnimationPath::Weights;
      if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") fail("animation " + std::to_string(a) + " has target path '" + clip(path, 40) + "', not a glTF 2.0 one");
      if (scene.nodes[static_cast<std::size_t>(c.node)].hasMatrix) {
        ++ignored;  // glTF 2.0, 3.5.3: an animated node has no matrix
        continue;
      }
      c.interpolation = sm.interpolation == "STEP" ? GltfInterpolation::Step : sm.interpolation == "CUBICSPLINE" ? GltfInterpolation::CubicSpline : GltfInterpolation::Linear;
      c.times = readFloats(m, sm.input, 1, "animation input", limits.maxAnimationKeys - keys, "keyframe values an animation may have");
      if (c.times.empty()) fail("animation " + std::to_string(a) + " has a sampler without keyframes");
      for (std::size_t k = 1; k < c.times.size(); ++k)
        if (!(c.times[k] > c.times[k - 1])) fail("animation " + std::to_string(a) + "'s keyframe times do not increase (glTF 2.0, 3.11)");
      if (c.times.front() < 0) fail("animation " + std::to_string(a) + " has a negative keyframe time");
      const auto node = m.nodes[static_cast<std::size_t>(c.node)];
      const std::size_t targets = node.mesh >= 0 && node.mesh < static_cast<int>(m.meshes.size()) && !m.meshes[static_cast<std::size_t>(node.mesh)].primitives.empty() ? m.meshes[static_cast<std::size_t>(node.mesh)].primitives[0].targets.size() : 0;
      c.components = c.path == GltfAnimationPath::Rotation ? 4 : c.path == GltfAnimationPath::Weights ? static_cast<int>(targets) : 3;
      if (c.components == 0) fail("animation " + std::to_string(a) + " animates the morph weights of node " + std::to_string(c.node) + ", which has no morph targets");
      const std::size_t perKey = static_cast<std::size_t>(c.components) * (c.interpolation == GltfInterpolation::CubicSpline ? 3u : 1u);
      const auto& output = m.accessors.at(static_cast<std::size_t>(sm.output));
      const int outComps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(output.type));
      const std::vector<float> raw = readFloats(m, sm.output, outComps, "animation output", (limits.maxAnimationKeys - keys) / std::max(1, outComps), "keyframe values an animation may have");
      if (raw.size() != perKey * c.times.size()) fail("animation " + std::to_string(a) + " has " + std::to_string(raw.size()) + " output values for " + std::to_string(c.times.size()) + " keyframes of " + std::to_string(perKey));
      c.values = raw;
      keys += c.times.size() + c.values.size();
      out.durationSeconds = std::max(out.durationSeconds, c.times.back());
      out.channels.push_back(std::move(c));
    }
    scene.animations.push_back(std::move(out));
  }
  if (ignored > 0) scene.warnings.push_back(std::to_string(ignored) + " animation channel" + (ignored > 1 ? "s target nodes" : " targets a node") + " given as a matrix, which glTF 2.0 does not animate: ignored");
}

}  // namespace

const char* const kSupportedGltfExtensions[] = {"KHR_texture_transform", "KHR_mesh_quantization", "KHR_materials_unlit", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_pbrSpecularGlossiness", "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_transmission", "KHR_materials_volume"};
const std::size_t kSupportedGltfExtensionCount = sizeof(kSupportedGltfExtensions) / sizeof(kSupportedGltfExtensions[0]);

std::size_t GltfScene::vertexCount() const {
  std::size_t n = 0;
  for (const auto& p : primitives) n += p.positions.size() / 3;
  return n;
}
std::size_t GltfScene::indexCount() const {
  std::size_t n = 0;
  for (const auto& p : primitives) n += p.indices.size();
  return n;
}

GltfScene loadGltf(const std::uint8_t* bytes, std::size_t size, bool binary, const GltfExternalFiles& external, const GltfLimits& limits) {
  GltfScene scene;
  try {
    if (bytes == nullptr || size == 0) fail("the file is empty");
    if (size > gltf_guard::kMaxByteQuantity) fail("the file is larger than 2 GB");
    const char* jsonText = reinterpret_cast<const char*>(bytes);
    std::size_t jsonSize = size;
    if (binary) {
      const auto chunk = gltf_guard::glbJsonChunk(bytes, size);
      if (!chunk.error.empty()) fail(chunk.error);
      jsonText = chunk.text, jsonSize = chunk.size;
    }
    if (auto e = gltf_guard::checkJson(jsonText, jsonSize); !e.empty()) fail(e);
    // glTF 2.0, 3.12: a loader must refuse a file requiring an extension it does not
    // implement (drawing it anyway draws it wrong); checked before tinygltf parses.
    // Draco and meshopt geometry is decoded first, into plain glTF (gltf_decompress.h).
    const auto glbBinary = binary ? gltf_decompress::glbBinaryChunk(bytes, size) : gltf_decompress::GlbBinary{};
    const auto decompressed = gltf_decompress::decompress(jsonText, jsonSize, glbBinary.bytes, glbBinary.size, external, {limits.maxVertices, limits.maxIndices});
    if (!decompressed.error.empty()) fail("the compressed geometry cannot be decoded: " + clip(decompressed.error, 300));
    if (decompressed.changed) jsonText = decompressed.json.data(), jsonSize = decompressed.json.size();
    const auto facts = gltf_guard::readJsonFacts(jsonText, jsonSize);
    for (const auto& e : facts.required)
      if (!supportedExtension(e)) fail("the model requires the glTF extension " + clip(e, kMaxNameChars) + extensionWhat(e) + ", which lumicap does not support (supported: " + supportedList() + ")");
    if (!facts.schemaError.empty()) fail("not valid glTF 2.0: " + facts.schemaError);
    tinygltf::TinyGLTF loader;
    FileSet files{&external, &decompressed.buffers};
    tinygltf::FsCallbacks fs{&fileExists, &expandPath, &readFile, &writeFile, &files};
    loader.SetFsCallbacks(fs);
    loader.SetImageLoader(&keepImageBytes, nullptr);
    tinygltf::Model m;
    std::string err, warn;
    const bool ok = decompressed.changed ? loader.LoadASCIIFromString(&m, &err, &warn, jsonText, static_cast<unsigned>(jsonSize), "")
                    : binary             ? loader.LoadBinaryFromMemory(&m, &err, &warn, bytes, static_cast<unsigned>(size), "")
                                         : loader.LoadASCIIFromString(&m, &err, &warn, reinterpret_cast<const char*>(bytes), static_cast<unsigned>(size), "");
    if (!warn.empty()) scene.warnings.push_back(clip(warn, kMaxGltfErrorChars));
    if (!ok) fail("not a valid glTF 2.0 " + std::string(binary ? "binary (.glb)" : "file (.gltf)") + ": " + (err.empty() ? "parse failed" : clip(err, 240)));
    // One only used may be ignored: its fallback is drawn, with a warning.
    for (const auto& e : m.extensionsUsed)
      if (!supportedExtension(e) && std::find(m.extensionsRequired.begin(), m.extensionsRequired.end(), e) == m.extensionsRequired.end())
        scene.warnings.push_back("the model uses the glTF extension " + clip(e, kMaxNameChars) + extensionWhat(e) + ", which lumicap does not support: it is drawn without it (the file's fallback)");

    for (const auto& img : m.images) {
      GltfImage out;
      out.name = clip(img.name.empty() ? img.uri : img.name, kMaxNameChars);
      if (!img.image.empty()) {
        out.bytes.assign(img.image.begin(), img.image.end());
      } else if (!img.uri.empty()) {
        const auto it = external.find(img.uri);
        if (it == external.end()) fail("image '" + clip(img.uri, kMaxNameChars) + "' was not provided");
        out.bytes = it->second;
      }
      out.mimeType = sniffMime(out.bytes, img.mimeType);
      if (out.mimeType != "image/png" && out.mimeType != "image/jpeg") fail("image '" + out.name + "' is neither PNG nor JPEG");
      scene.images.push_back(std::move(out));
    }
    for (const auto& mat : m.materials) {
      GltfMaterial g;
      g.name = mat.name;
      const auto& pbr = mat.pbrMetallicRoughness;
      for (int i = 0; i < 4 && i < static_cast<int>(pbr.baseColorFactor.size()); ++i) g.baseColorFactor[static_cast<std::size_t>(i)] = static_cast<float>(pbr.baseColorFactor[static_cast<std::size_t>(i)]);
      g.baseColorTexture = textureRef(m, pbr.baseColorTexture, "base colour", scene.warnings);
      g.metallicFactor = static_cast<float>(pbr.metallicFactor);
      g.roughnessFactor = static_cast<float>(pbr.roughnessFactor);
      g.metallicRoughnessTexture = textureRef(m, pbr.metallicRoughnessTexture, "metallic-roughness", scene.warnings);
      g.normalTexture = textureRef(m, mat.normalTexture, "normal", scene.warnings);
      g.normalScale = static_cast<float>(mat.normalTexture.scale);
      g.occlusionTexture = textureRef(m, mat.occlusionTexture, "occlusion", scene.warnings);
      g.occlusionStrength = static_cast<float>(mat.occlusionTexture.strength);
      g.emissiveTexture = textureRef(m, mat.emissiveTexture, "emissive", scene.warnings);
      for (int i = 0; i < 3 && i < static_cast<int>(mat.emissiveFactor.size()); ++i) g.emissiveFactor[static_cast<std::size_t>(i)] = static_cast<float>(mat.emissiveFactor[static_cast<std::size_t>(i)]);
      if (const auto e = mat.extensions.find("KHR_materials_emissive_strength"); e != mat.extensions.end() && e->second.Has("emissiveStrength")) {
        const auto& v = e->second.Get("emissiveStrength");
        const double strength = v.IsNumber() ? v.GetNumberAsDouble() : -1;
        if (!std::isfinite(strength) || strength < 0) fail("material '" + clip(mat.name, kMaxNameChars) + "' has an emissiveStrength that is not a non-negative number");
        g.emissiveStrength = static_cast<float>(strength);
      }
      g.unlit = mat.extensions.count("KHR_materials_unlit") > 0;
      // KHR_materials_ior: 1 or more, or 0 (the extension's special case, F0 = 1).
      if (const auto e = mat.extensions.find("KHR_materials_ior"); e != mat.extensions.end() && e->second.Has("ior")) {
        const auto& v = e->second.Get("ior");
        const double ior = v.IsNumber() ? v.GetNumberAsDouble() : -1;
        if (!std::isfinite(ior) || (ior < 1 && ior != 0)) fail("material '" + clip(mat.name, kMaxNameChars) + "' has an ior that is neither 0 nor at least 1");
        g.ior = static_cast<float>(ior);
      }
      if (const auto e = mat.extensions.find("KHR_materials_specular"); e != mat.extensions.end()) {
        extensionNumbers(e->second, "specularFactor", &g.specularStrength, 1, mat.name);
        extensionNumbers(e->second, "specularColorFactor", g.specularColorFactor.data(), 3, mat.name);
        g.specularStrengthTexture = extensionTextureRef(m, e->second, "specularTexture", "specular", scene.warnings);
        g.specularColorTexture = extensionTextureRef(m, e->second, "specularColorTexture", "specular colour", scene.warnings);
      }
      if (const auto e = mat.extensions.find("KHR_materials_clearcoat"); e != mat.extensions.end()) {
        extensionNumbers(e->second, "clearcoatFactor", &g.clearcoatFactor, 1, mat.name);
        extensionNumbers(e->second, "clearcoatRoughnessFactor", &g.clearcoatRoughnessFactor, 1, mat.name);
        g.clearcoatTexture = extensionTextureRef(m, e->second, "clearcoatTexture", "clearcoat", scene.warnings);
        g.clearcoatRoughnessTexture = extensionTextureRef(m, e->second, "clearcoatRoughnessTexture", "clearcoat roughness", scene.warnings);
        g.clearcoatNormalTexture = extensionTextureRef(m, e->second, "clearcoatNormalTexture", "clearcoat normal", scene.warnings);
        if (e->second.Has("clearcoatNormalTexture") && e->second.Get("clearcoatNormalTexture").IsObject())
          extensionNumbers(e->second.Get("clearcoatNormalTexture"), "scale", &g.clearcoatNormalScale, 1, mat.name);
      }
      if (const auto e = mat.extensions.find("KHR_materials_sheen"); e != mat.extensions.end()) {
        extensionNumbers(e->second, "sheenColorFactor", g.sheenColorFactor.data(), 3, mat.name);
        extensionNumbers(e->second, "sheenRoughnessFactor", &g.sheenRoughnessFactor, 1, mat.name);
        g.sheenColorTexture = extensionTextureRef(m, e->second, "sheenColorTexture", "sheen colour", scene.warnings);
        g.sheenRoughnessTexture = extensionTextureRef(m, e->second, "sheenRoughnessTexture", "sheen roughness", scene.warnings);
      }
      if (const auto e = mat.extensions.find("KHR_materials_transmission"); e != mat.extensions.end()) {
        extensionNumbers(e->second, "transmissionFactor", &g.transmissionFactor, 1, mat.name);
        g.transmissionTexture = extensionTextureRef(m, e->second, "transmissionTexture", "transmission", scene.warnings);
      }
      if (const auto e = mat.extensions.find("KHR_materials_volume"); e != mat.extensions.end()) {
        extensionNumbers(e->second, "thicknessFactor", &g.thicknessFactor, 1, mat.name);
        extensionNumbers(e->second, "attenuationDistance", &g.attenuationDistance, 1, mat.name);
        extensionNumbers(e->second, "attenuationColor", g.attenuationColor.data(), 3, mat.name);
        g.thicknessTexture = extensionTextureRef(m, e->second, "thicknessTexture", "thickness", scene.warnings);
        if (g.thicknessFactor < 0 || (e->second.Has("attenuationDistance") && !(g.attenuationDistance > 0))) fail("material '" + clip(mat.name, kMaxNameChars) + "' has a negative thickness or an attenuationDistance that is not positive");
      }
      if (const auto e = mat.extensions.find("KHR_materials_pbrSpecularGlossiness"); e != mat.extensions.end()) {
        const auto& sg = e->second;
        auto numbers = [&](const char* key, float* out, int n) { extensionNumbers(sg, key, out, n, mat.name); };
        g.specularGlossiness = true;
        g.baseColorFactor = {1, 1, 1, 1};
        numbers("diffuseFactor", g.baseColorFactor.data(), 4);
        numbers("specularFactor", g.specularFactor.data(), 3);
        numbers("glossinessFactor", &g.glossinessFactor, 1);
        g.baseColorTexture = extensionTextureRef(m, sg, "diffuseTexture", "diffuse", scene.warnings);
        g.metallicRoughnessTexture = extensionTextureRef(m, sg, "specularGlossinessTexture", "specular-glossiness", scene.warnings);
      }
      g.alphaMode = mat.alphaMode == "MASK" ? AlphaMode::Mask : mat.alphaMode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque;
      g.alphaCutoff = static_cast<float>(mat.alphaCutoff);
      g.doubleSided = mat.doubleSided;
      scene.materials.push_back(g);
    }

    std::size_t vertices = 0, indexTotal = 0;
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    // Depth-first over the scene's nodes with a guard against cycles and depth.
    std::vector<std::pair<int, glm::mat4>> stack;
    const int sceneIndex = m.defaultScene >= 0 ? m.defaultScene : 0;
    if (!m.scenes.empty()) {
      if (sceneIndex >= static_cast<int>(m.scenes.size())) fail("default scene " + std::to_string(sceneIndex) + " does not exist");
      for (int n : m.scenes[static_cast<std::size_t>(sceneIndex)].nodes) stack.emplace_back(n, glm::mat4(1.0f));
    } else {
      for (int n = 0; n < static_cast<int>(m.nodes.size()); ++n) stack.emplace_back(n, glm::mat4(1.0f));
    }
    std::size_t visits = 0, instances = 0, skippedPointsOrLines = 0;
    while (!stack.empty()) {
      auto [nodeIndex, parent] = stack.back();
      stack.pop_back();
      if (nodeIndex < 0 || nodeIndex >= static_cast<int>(m.nodes.size())) fail("node " + std::to_string(nodeIndex) + " does not exist");
      if (++visits > 1'000'000) fail("the node hierarchy has a cycle or is implausibly large");
      const auto& node = m.nodes[static_cast<std::size_t>(nodeIndex)];
      const glm::mat4 world = parent * localMatrix(node);
      for (int c : node.children) stack.emplace_back(c, world);
      if (node.mesh < 0) continue;
      if (node.mesh >= static_cast<int>(m.meshes.size())) fail("node " + std::to_string(nodeIndex) + " refers to missing mesh " + std::to_string(node.mesh));
      // Each instance is a copy on the GPU: node reuse multiplied one mesh 262,144 times.
      if (++instances > limits.maxMeshInstances) fail("the scene draws more than " + std::to_string(limits.maxMeshInstances) + " mesh instances (nodes reused as children of several parents multiply them)");
      for (const auto& prim : m.meshes[static_cast<std::size_t>(node.mesh)].primitives) {
        // Triangles, strips and fans are drawn (strips and fans as triangle lists); points
        // and lines are not (glTF 2.0, 3.7.2.1: modes 0-3).
        const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
          if (mode < 0 || mode > 3) fail("a primitive of mesh " + std::to_string(node.mesh) + " has mode " + std::to_string(mode) + ", which is not a glTF 2.0 primitive mode");
          ++skippedPointsOrLines;
          continue;
        }
        const auto pos = prim.attributes.find("POSITION");
        if (pos == prim.attributes.end()) fail("a primitive of mesh " + std::to_string(node.mesh) + " has no POSITION");
        GltfPrimitive p;
        const std::string budget = "vertices a model may have (" + std::to_string(vertices) + " used by earlier primitives)";
        p.positions = readFloats(m, pos->second, 3, "POSITION", limits.maxVertices - vertices, budget.c_str());
        const std::size_t n = p.positions.size() / 3;
        vertices += n;
        for (const auto& [attribute, accessor] : prim.attributes) {
          const bool read = attribute == "NORMAL" || attribute == "TEXCOORD_0" || attribute == "TEXCOORD_1" || attribute == "TANGENT" || attribute == "COLOR_0";
          if (!read || accessor < 0 || accessor >= static_cast<int>(m.accessors.size())) continue;  // unread, or readFloats says why
          const auto count = m.accessors[static_cast<std::size_t>(accessor)].count;
          if (count != n) fail(attribute + " accessor " + std::to_string(accessor) + " has " + std::to_string(count) + " elements, POSITION has " + std::to_string(n));
        }
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) p.normals = readFloats(m, it->second, 3, "NORMAL", n, "POSITION elements");
        if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) p.texcoords = readFloats(m, it->second, 2, "TEXCOORD_0", n, "POSITION elements");
        if (auto it = prim.attributes.find("TEXCOORD_1"); it != prim.attributes.end()) p.texcoords1 = readFloats(m, it->second, 2, "TEXCOORD_1", n, "POSITION elements");
        if (auto it = prim.attributes.find("TANGENT"); it != prim.attributes.end()) p.tangents = readFloats(m, it->second, 4, "TANGENT", n, "POSITION elements");
        // COLOR_0 is VEC3 or VEC4 (glTF 2.0, 3.7.2.1): alpha 1 when absent.
        if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) p.colors = readFloats(m, it->second, 4, "COLOR_0", n, "POSITION elements", {3, 4}, 1.0f);
        if (prim.indices >= 0) {
          p.indices = readIndices(m, prim.indices, n, limits.maxIndices - indexTotal);
        } else {
          if (n > limits.maxIndices - indexTotal) fail("the model has more than " + std::to_string(limits.maxIndices) + " indices");
          p.indices.resize(n);
          for (std::size_t i = 0; i < n; ++i) p.indices[i] = static_cast<std::uint32_t>(i);
        }
        if (mode != TINYGLTF_MODE_TRIANGLES) {
          if (p.indices.size() > 2 && 3 * (p.indices.size() - 2) > limits.maxIndices - indexTotal) fail("the model has more than " + std::to_string(limits.maxIndices) + " indices (as triangle lists)");
          p.indices = triangleList(p.indices, mode);
        }
        else if (p.indices.size() % 3 != 0) fail("a triangle primitive has " + std::to_string(p.indices.size()) + " indices, not a multiple of 3");
        indexTotal += p.indices.size();
        if (indexTotal > limits.maxIndices) fail("the model has more than " + std::to_string(limits.maxIndices) + " indices");
        if (prim.material >= static_cast<int>(m.materials.size())) fail("a primitive refers to missing material " + std::to_string(prim.material));
        p.material = prim.material;
        if (p.texcoords.empty()) p.texcoords.assign(2 * n, 0.0f);
        if (p.normals.empty()) deriveNormals(p);
        else if (const auto zero = replaceZeroNormals(p); zero > 0)
          scene.warnings.push_back(std::to_string(zero) + " of " + std::to_string(n) + " vertices had a zero-length NORMAL: given their faces' normal instead");
        if (p.tangents.empty()) deriveTangents(p);
        readPosingData(m, node, nodeIndex, prim, p, limits);
        std::memcpy(p.worldFromModel.data(), glm::value_ptr(world), sizeof(float) * 16);
        for (std::size_t i = 0; i < n; ++i) {
          const glm::vec3 w = glm::vec3(world * glm::vec4(glm::make_vec3(&p.positions[3 * i]), 1.0f));
          lo = glm::min(lo, w);
          hi = glm::max(hi, w);
        }
        scene.primitives.push_back(std::move(p));
      }
    }
    if (scene.primitives.empty() && skippedPointsOrLines > 0) fail("the model has only points or lines (" + std::to_string(skippedPointsOrLines) + (skippedPointsOrLines > 1 ? " primitives" : " primitive") + "), which lumicap does not draw: it lights surfaces");
    if (scene.primitives.empty()) fail("the model has no triangle primitives to draw (its scene has no node with a mesh)");
    if (skippedPointsOrLines > 0) scene.warnings.push_back("skipped " + std::to_string(skippedPointsOrLines) + (skippedPointsOrLines > 1 ? " point or line primitives" : " point or line primitive") + " (only surfaces are drawn)");
    readAnimationData(m, scene, limits);
    scene.boundsMin = {lo.x, lo.y, lo.z};
    scene.boundsMax = {hi.x, hi.y, hi.z};
  } catch (const LoadError& e) {
    scene = GltfScene{};
    scene.error = clip(e.message, kMaxGltfErrorChars);
  } catch (const std::exception& e) {
    scene = GltfScene{};
    scene.error = clip(std::string("glTF loading failed: ") + e.what(), kMaxGltfErrorChars);
  }
  return scene;
}

}  // namespace lumicap
