// See gltf_decompress.h. Specifications followed:
//   KHR_draco_mesh_compression: github.com/KhronosGroup/glTF/tree/main/extensions/2.0/Khronos/KHR_draco_mesh_compression
//   EXT_meshopt_compression:    github.com/KhronosGroup/glTF/tree/main/extensions/2.0/Vendor/EXT_meshopt_compression
#include "gltf_decompress.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>

#include "gltf_json_guard.h"

namespace lumicap::gltf_decompress {
namespace {

using json = nlohmann::json;
using Bytes = std::vector<std::uint8_t>;
constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kMeshopt = "EXT_meshopt_compression";

struct Failure {
  std::string message;
};
[[noreturn]] void fail(const std::string& m) { throw Failure{m}; }

std::string uriDecode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) && std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// RFC 4648 base64 (a data: URI buffer); nullopt if a character is not base64.
std::optional<Bytes> base64Decode(const std::string& s) {
  Bytes out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else if (c == '=') break;
    else return std::nullopt;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>(acc >> bits));
    }
  }
  return out;
}

// An unsigned integer property (the JSON guard has checked sizes fit in 2 GB).
std::uint64_t uintAt(const json& o, const char* key, const std::string& where, std::optional<std::uint64_t> fallback = std::nullopt) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (fallback) return *fallback;
    fail(where + " has no " + key);
  }
  if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<std::int64_t>() >= 0)) fail(where + "." + key + " must be a non-negative integer");
  return it->get<std::uint64_t>();
}

class Decompressor {
 public:
  Decompressor(json& doc, const std::uint8_t* bin, std::size_t binSize, const std::map<std::string, Bytes>& external, const Limits& limits)
      : doc_(doc), bin_(bin), binSize_(binSize), external_(external), limits_(limits) {}

  Bytes decoded;

  void run() {
    decodeMeshoptViews();
    decodeDracoPrimitives();
  }

 private:
  json& doc_;
  const std::uint8_t* bin_;
  std::size_t binSize_;
  const std::map<std::string, Bytes>& external_;
  Limits limits_;
  std::map<std::size_t, Bytes> dataUris_;
  // Views rewritten to point into `decoded` (their bytes are read from there).
  std::map<std::size_t, bool> viewDecoded_;

  json& array(const char* key) {
    auto& a = doc_[key];
    if (a.is_null()) a = json::array();
    if (!a.is_array()) fail(std::string(key) + " must be an array");
    return a;
  }

  // The bytes of buffer i, with its declared length checked against what is there.
  std::pair<const std::uint8_t*, std::size_t> bufferBytes(std::uint64_t i, const std::string& user) {
    auto& buffers = array("buffers");
    if (i >= buffers.size()) fail(user + " refers to buffer " + std::to_string(i) + ", which does not exist");
    const auto& b = buffers[i];
    const std::string where = "buffers[" + std::to_string(i) + "]";
    if (!b.is_object()) fail(where + " must be an object");
    const auto length = uintAt(b, "byteLength", where);
    const std::uint8_t* p = nullptr;
    std::size_t n = 0;
    const auto uri = b.find("uri");
    if (uri == b.end()) {
      const auto ext = b.find("extensions");
      if (ext != b.end() && ext->is_object() && ext->contains(kMeshopt)) fail(user + " reads the meshopt fallback buffer " + std::to_string(i) + ", which holds no data");
      if (i != 0 || bin_ == nullptr) fail(where + " has no uri and is not the .glb's binary chunk");
      p = bin_, n = binSize_;
    } else {
      if (!uri->is_string()) fail(where + ".uri must be a string");
      const auto s = uri->get<std::string>();
      if (s.rfind("data:", 0) == 0) {
        auto it = dataUris_.find(i);
        if (it == dataUris_.end()) {
          const auto comma = s.find(";base64,");
          std::optional<Bytes> data = comma == std::string::npos ? std::nullopt : base64Decode(s.substr(comma + 8));
          if (!data) fail(where + " is a data: URI that is not base64");
          it = dataUris_.emplace(i, std::move(*data)).first;
        }
        p = it->second.data(), n = it->second.size();
      } else {
        auto f = external_.find(s);
        if (f == external_.end()) f = external_.find(uriDecode(s));
        if (f == external_.end()) fail(user + " needs the file '" + gltf_guard::clip(s, 80) + "', which was not provided");
        p = f->second.data(), n = f->second.size();
      }
    }
    if (length > n) fail(where + " declares " + std::to_string(length) + " bytes but has " + std::to_string(n));
    return {p, static_cast<std::size_t>(length)};
  }

  // A [offset, offset + length) range of buffer i, bounds-checked in 64 bits.
  const std::uint8_t* range(std::uint64_t buffer, std::uint64_t offset, std::uint64_t length, const std::string& user) {
    const auto [p, n] = bufferBytes(buffer, user);
    if (offset + length > n) fail(user + ": bytes " + std::to_string(offset) + " + " + std::to_string(length) + " run past the end of buffer " + std::to_string(buffer) + " (" + std::to_string(n) + " bytes)");
    return p + offset;
  }

  // The bytes of buffer view v (after any meshopt decoding).
  std::pair<const std::uint8_t*, std::size_t> viewBytes(std::uint64_t v, const std::string& user) {
    auto& views = array("bufferViews");
    if (v >= views.size()) fail(user + " refers to buffer view " + std::to_string(v) + ", which does not exist");
    const auto& view = views[v];
    const std::string where = "bufferViews[" + std::to_string(v) + "]";
    if (!view.is_object()) fail(where + " must be an object");
    const auto offset = uintAt(view, "byteOffset", where, 0), length = uintAt(view, "byteLength", where);
    if (viewDecoded_.count(v)) return {decoded.data() + offset, static_cast<std::size_t>(length)};
    return {range(uintAt(view, "buffer", where), offset, length, where), static_cast<std::size_t>(length)};
  }

  // Room for n more decoded bytes at a 4-byte boundary (glTF 2.0, 3.6.2.4: every
  // accessor offset is a multiple of its component size, at most 4 bytes).
  std::size_t reserve(std::uint64_t n, const std::string& user) {
    const std::uint64_t at = (decoded.size() + 3u) & ~std::uint64_t{3};
    if (at + n > kMaxDecodedBytes) fail(user + " decodes to more than " + std::to_string(kMaxDecodedBytes >> 20) + " MB of geometry");
    decoded.resize(static_cast<std::size_t>(at + n));
    return static_cast<std::size_t>(at);
  }

  std::size_t decodedBufferIndex() {
    auto& buffers = array("buffers");
    if (decodedIndex_ < 0) {
      decodedIndex_ = static_cast<long>(buffers.size());
      buffers.push_back({{"uri", kDecodedUri}, {"byteLength", 1}});  // length set in finish()
    }
    return static_cast<std::size_t>(decodedIndex_);
  }
  long decodedIndex_ = -1;

 public:
  void finish() {
    auto& buffers = array("buffers");
    if (decodedIndex_ >= 0) buffers[static_cast<std::size_t>(decodedIndex_)]["byteLength"] = std::max<std::size_t>(decoded.size(), 1);
    if (decoded.empty()) decoded.push_back(0);
    // Fallback buffers (EXT_meshopt_compression, "fallback": true) hold nothing a
    // decoder reads; any view still on one is not compressed, which the spec forbids.
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      auto& b = buffers[i];
      const auto ext = b.find("extensions");
      if (ext == b.end() || !ext->is_object() || !ext->contains(kMeshopt)) continue;
      auto& views = array("bufferViews");
      for (std::size_t v = 0; v < views.size(); ++v)
        if (views[v].is_object() && views[v].value("buffer", json()).is_number() && views[v]["buffer"].get<double>() == static_cast<double>(i))
          fail("bufferViews[" + std::to_string(v) + "] reads the meshopt fallback buffer " + std::to_string(i) + " without EXT_meshopt_compression");
      b = json{{"uri", kEmptyUri}, {"byteLength", 1}};
    }
    if (bin_ != nullptr && !buffers.empty() && buffers[0].is_object() && !buffers[0].contains("uri")) buffers[0]["uri"] = kGlbBinaryUri;
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
      auto it = doc_.find(key);
      if (it == doc_.end() || !it->is_array()) continue;
      json kept = json::array();
      for (const auto& e : *it)
        if (!(e.is_string() && (e == kDraco || e == kMeshopt))) kept.push_back(e);
      if (kept.empty()) doc_.erase(key);
      else *it = kept;
    }
  }

 private:
  // EXT_meshopt_compression: a view's bytes, decoded by meshopt_decodeVertexBuffer /
  // IndexBuffer / IndexSequence and then its filter, into `decoded`.
  void decodeMeshoptViews() {
    auto it = doc_.find("bufferViews");
    if (it == doc_.end() || !it->is_array()) return;
    for (std::size_t v = 0; v < it->size(); ++v) {
      auto& view = (*it)[v];
      if (!view.is_object() || !view.contains("extensions") || !view["extensions"].is_object() || !view["extensions"].contains(kMeshopt)) continue;
      const std::string where = "bufferViews[" + std::to_string(v) + "].extensions.EXT_meshopt_compression";
      const json e = view["extensions"][kMeshopt];
      if (!e.is_object()) fail(where + " must be an object");
      const auto stride = uintAt(e, "byteStride", where), count = uintAt(e, "count", where);
      const auto mode = e.value("mode", std::string());
      const auto filter = e.value("filter", std::string("NONE"));
      if (mode == "ATTRIBUTES") {
        if (stride == 0 || stride > 256 || stride % 4 != 0) fail(where + ": an ATTRIBUTES byteStride must be a multiple of 4 from 4 to 256 (it is " + std::to_string(stride) + ")");
        if (count > limits_.maxVertices) fail(where + ": " + std::to_string(count) + " vertices is more than the " + std::to_string(limits_.maxVertices) + " allowed");
      } else if (mode == "TRIANGLES" || mode == "INDICES") {
        if (stride != 2 && stride != 4) fail(where + ": an index byteStride must be 2 or 4 (it is " + std::to_string(stride) + ")");
        if (mode == "TRIANGLES" && count % 3 != 0) fail(where + ": a TRIANGLES count must be a multiple of 3 (it is " + std::to_string(count) + ")");
        if (count > limits_.maxIndices) fail(where + ": " + std::to_string(count) + " indices is more than the " + std::to_string(limits_.maxIndices) + " allowed");
        if (filter != "NONE") fail(where + ": filter " + gltf_guard::clip(filter, 40) + " is only for ATTRIBUTES");
      } else {
        fail(where + ": mode must be ATTRIBUTES, TRIANGLES or INDICES (it is '" + gltf_guard::clip(mode, 40) + "')");
      }
      if ((filter == "OCTAHEDRAL" && stride != 4 && stride != 8) || (filter == "QUATERNION" && stride != 8))
        fail(where + ": filter " + filter + " needs byteStride " + (filter == "QUATERNION" ? "8" : "4 or 8") + " (it is " + std::to_string(stride) + ")");
      if (filter != "NONE" && filter != "OCTAHEDRAL" && filter != "QUATERNION" && filter != "EXPONENTIAL") fail(where + ": unknown filter '" + gltf_guard::clip(filter, 40) + "'");
      const auto srcLength = uintAt(e, "byteLength", where);
      const auto* src = range(uintAt(e, "buffer", where), uintAt(e, "byteOffset", where, 0), srcLength, where);
      const std::uint64_t size = count * stride;
      const std::size_t at = reserve(size, where);
      void* dst = decoded.data() + at;
      const auto n = static_cast<std::size_t>(count), s = static_cast<std::size_t>(stride), len = static_cast<std::size_t>(srcLength);
      const int rc = mode == "ATTRIBUTES" ? meshopt_decodeVertexBuffer(dst, n, s, src, len)
                     : mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(dst, n, s, src, len)
                                           : meshopt_decodeIndexSequence(dst, n, s, src, len);
      if (rc != 0) fail(where + ": the " + mode + " data is malformed (meshopt decoder error " + std::to_string(rc) + ")");
      if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(dst, n, s);
      if (filter == "QUATERNION") meshopt_decodeFilterQuat(dst, n, s);
      if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(dst, n, s);
      view["buffer"] = decodedBufferIndex();
      view["byteOffset"] = at;
      view["byteLength"] = size;
      view["extensions"].erase(kMeshopt);
      if (view["extensions"].empty()) view.erase("extensions");
      viewDecoded_[v] = true;
    }
  }

  // KHR_draco_mesh_compression: a primitive's Draco stream decoded by draco::Decoder;
  // each named attribute is written in its accessor's own component type (the spec: the
  // accessors describe the decoded data), the faces as 32-bit triangle indices.
  void decodeDracoPrimitives() {
    auto meshes = doc_.find("meshes");
    if (meshes == doc_.end() || !meshes->is_array()) return;
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      auto& mesh = (*meshes)[m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (std::size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
        auto& prim = mesh["primitives"][pi];
        if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() || !prim["extensions"].contains(kDraco)) continue;
        decodeDraco(prim, "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(pi) + "]");
      }
    }
  }

  void decodeDraco(json& prim, const std::string& primWhere) {
    const std::string where = primWhere + ".extensions.KHR_draco_mesh_compression";
    const json e = prim["extensions"][kDraco];
    if (!e.is_object()) fail(where + " must be an object");
    const auto mode = uintAt(prim, "mode", primWhere, 4);
    if (mode != 4 && mode != 5) fail(primWhere + ": a Draco primitive must be TRIANGLES or TRIANGLE_STRIP (mode " + std::to_string(mode) + ")");
    const auto [bytes, length] = viewBytes(uintAt(e, "bufferView", where), where);
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes), length);
    draco::Decoder decoder;
    auto decodedMesh = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decodedMesh.ok()) fail(where + ": the Draco data cannot be decoded (" + gltf_guard::clip(decodedMesh.status().error_msg_string(), 120) + ")");
    const std::unique_ptr<draco::Mesh> dm = std::move(decodedMesh).value();
    const std::size_t points = dm->num_points(), faces = dm->num_faces();
    if (points > limits_.maxVertices) fail(where + ": " + std::to_string(points) + " vertices is more than the " + std::to_string(limits_.maxVertices) + " allowed");
    if (faces * 3 > limits_.maxIndices) fail(where + ": " + std::to_string(faces * 3) + " indices is more than the " + std::to_string(limits_.maxIndices) + " allowed");

    auto& accessors = array("accessors");
    auto& views = array("bufferViews");
    const auto attributes = e.find("attributes");
    if (attributes == e.end() || !attributes->is_object()) fail(where + ".attributes must be an object");
    if (!prim.contains("attributes") || !prim["attributes"].is_object()) fail(primWhere + ".attributes must be an object");
    for (const auto& [name, idValue] : attributes->items()) {
      const std::string attrWhere = where + ".attributes." + gltf_guard::clip(name, 40);
      if (!idValue.is_number_unsigned() && !idValue.is_number_integer()) fail(attrWhere + " must be an integer");
      const auto* att = dm->GetAttributeByUniqueId(static_cast<std::uint32_t>(idValue.get<std::int64_t>()));
      if (att == nullptr) fail(attrWhere + ": the Draco data has no attribute " + std::to_string(idValue.get<std::int64_t>()));
      const auto a = prim["attributes"].find(name);
      if (a == prim["attributes"].end() || !a->is_number_unsigned() || a->get<std::uint64_t>() >= accessors.size()) fail(attrWhere + ": the primitive has no accessor for " + gltf_guard::clip(name, 40));
      json accessor = accessors[a->get<std::size_t>()];
      if (!accessor.is_object()) fail("accessors[" + std::to_string(a->get<std::size_t>()) + "] must be an object");
      const int components = componentsOf(accessor.value("type", std::string()));
      const auto componentType = accessor.value("componentType", 0);
      const int componentBytes = bytesOf(componentType);
      if (components == 0 || componentBytes == 0) fail(attrWhere + ": its accessor's type and componentType are not a vertex attribute's");
      const std::size_t elementBytes = static_cast<std::size_t>(components * componentBytes);
      const std::size_t stride = (elementBytes + 3u) & ~std::size_t{3};  // glTF 2.0, 3.6.2.4
      const std::size_t at = reserve(static_cast<std::uint64_t>(stride) * points, attrWhere);
      for (draco::PointIndex p(0); p < static_cast<std::uint32_t>(points); ++p) {
        std::uint8_t* out = decoded.data() + at + stride * p.value();
        if (!convert(*att, att->mapped_index(p), components, componentType, out)) fail(attrWhere + ": a Draco value cannot be converted to the accessor's type");
      }
      json view = {{"buffer", decodedBufferIndex()}, {"byteOffset", at}, {"byteLength", stride * points}, {"target", 34962}};
      if (stride != elementBytes) view["byteStride"] = stride;
      views.push_back(view);
      accessor["bufferView"] = views.size() - 1;
      accessor["byteOffset"] = 0;
      accessor["count"] = points;
      accessor.erase("sparse");
      accessors.push_back(accessor);
      prim["attributes"][name] = accessors.size() - 1;
    }
    const std::size_t at = reserve(static_cast<std::uint64_t>(faces) * 12u, where);
    for (draco::FaceIndex f(0); f < static_cast<std::uint32_t>(faces); ++f) {
      const auto& face = dm->face(f);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t index = face[k].value();
        std::memcpy(decoded.data() + at + 12u * f.value() + 4u * static_cast<unsigned>(k), &index, 4);
      }
    }
    views.push_back({{"buffer", decodedBufferIndex()}, {"byteOffset", at}, {"byteLength", std::max<std::size_t>(faces * 12u, 1)}, {"target", 34963}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5125}, {"count", faces * 3}, {"type", "SCALAR"}});
    prim["indices"] = accessors.size() - 1;
    prim["mode"] = 4;  // Draco decodes strips to triangle faces
    prim["extensions"].erase(kDraco);
    if (prim["extensions"].empty()) prim.erase("extensions");
  }

  static int componentsOf(const std::string& type) { return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0; }
  static int bytesOf(int componentType) {
    switch (componentType) {
      case 5120: case 5121: return 1;
      case 5122: case 5123: return 2;
      case 5125: case 5126: return 4;
      default: return 0;
    }
  }
  static bool convert(const draco::PointAttribute& att, draco::AttributeValueIndex i, int n, int componentType, std::uint8_t* out) {
    const auto c = static_cast<std::int8_t>(n);
    switch (componentType) {
      case 5120: return att.ConvertValue<std::int8_t>(i, c, reinterpret_cast<std::int8_t*>(out));
      case 5121: return att.ConvertValue<std::uint8_t>(i, c, out);
      case 5122: return typed<std::int16_t>(att, i, c, out);
      case 5123: return typed<std::uint16_t>(att, i, c, out);
      case 5125: return typed<std::uint32_t>(att, i, c, out);
      case 5126: return typed<float>(att, i, c, out);
      default: return false;
    }
  }
  // Through a local array: `out` is only byte-aligned in general.
  template <typename T>
  static bool typed(const draco::PointAttribute& att, draco::AttributeValueIndex i, std::int8_t n, std::uint8_t* out) {
    T v[4] = {};
    if (!att.ConvertValue<T>(i, n, v)) return false;
    std::memcpy(out, v, sizeof(T) * static_cast<std::size_t>(n));
    return true;
  }
};

bool usesCompression(const json& doc) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    const auto it = doc.find(key);
    if (it != doc.end() && it->is_array())
      for (const auto& e : *it)
        if (e.is_string() && (e == kDraco || e == kMeshopt)) return true;
  }
  return false;
}

std::uint32_t u32(const std::uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24); }

}  // namespace

GlbBinary glbBinaryChunk(const std::uint8_t* bytes, std::size_t size) {
  if (size < 20) return {};
  const std::uint64_t total = std::min<std::uint64_t>(u32(bytes + 8), size);
  const std::uint64_t at = 20ull + u32(bytes + 12);
  if (at + 8 > total || u32(bytes + at + 4) != 0x004E4942u) return {};  // "BIN\0"
  const std::uint64_t length = u32(bytes + at);
  if (at + 8 + length > total) return {};
  return {bytes + at + 8, static_cast<std::size_t>(length)};
}

Result decompress(const char* jsonText, std::size_t jsonSize, const std::uint8_t* glbBinary, std::size_t glbBinarySize,
                  const std::map<std::string, Bytes>& external, const Limits& limits) {
  Result result;
  json doc = json::parse(jsonText, jsonText + jsonSize, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !usesCompression(doc)) return result;
  try {
    Decompressor d(doc, glbBinary, glbBinarySize, external, limits);
    d.run();
    d.finish();
    result.json = doc.dump();
    result.buffers[kDecodedUri] = std::move(d.decoded);
    result.buffers[kEmptyUri] = Bytes(1, 0);
    if (glbBinary != nullptr) result.buffers[kGlbBinaryUri] = Bytes(glbBinary, glbBinary + glbBinarySize);
    result.changed = true;
  } catch (const Failure& f) {
    result.error = f.message;
  } catch (const json::exception& e) {
    result.error = std::string("the compressed model's JSON is inconsistent: ") + e.what();
  } catch (const std::bad_alloc&) {
    result.error = "decoding the compressed geometry ran out of memory";
  }
  return result;
}

}  // namespace lumicap::gltf_decompress
