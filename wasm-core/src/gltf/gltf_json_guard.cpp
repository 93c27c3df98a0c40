// See gltf_json_guard.h. A SAX pass (nlohmann's, the parser tinygltf itself uses):
// no document is built, the depth is known at every token, and a number is seen with
// its JSON path and raw text before any conversion can truncate it.
#include "gltf_json_guard.h"

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

namespace lumicap::gltf_guard {
namespace {

using json = nlohmann::json;

bool isSizeKey(const std::string& k) { return k == "byteOffset" || k == "byteLength" || k == "byteStride" || k == "count"; }

class Guard : public json::json_sax_t {
 public:
  std::string error;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool number_integer(number_integer_t v) override {
    if (v >= 0) return number_unsigned(static_cast<number_unsigned_t>(v));
    return number(false, std::to_string(v));
  }
  bool number_unsigned(number_unsigned_t v) override { return number(v <= kMaxByteQuantity, std::to_string(v)); }
  bool number_float(number_float_t v, const string_t& raw) override {
    return number(std::isfinite(v) && v >= 0 && v <= static_cast<double>(kMaxByteQuantity) && std::floor(v) == v, raw);
  }
  bool start_object(std::size_t) override { return open(true); }
  bool key(string_t& k) override {
    levels_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // tinygltf parses next and reports the syntax error in its words
  }

 private:
  struct Level {
    bool object;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Level> levels_;

  bool open(bool object) {
    value();
    if (levels_.size() >= kMaxJsonDepth) {
      error = "the JSON is nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    levels_.push_back({object, {}, 0});
    return true;
  }
  bool close() {
    levels_.pop_back();
    return true;
  }
  // Counts array elements; called for every value, containers included.
  bool value() {
    if (!levels_.empty() && !levels_.back().object) ++levels_.back().index;
    return true;
  }
  // Sizes are checked where glTF defines them, not inside extras or extensions.
  bool number(bool plausible, const std::string& raw) {
    value();
    if (plausible || levels_.empty() || !levels_.back().object || !isSizeKey(levels_.back().key)) return true;
    for (const auto& l : levels_)
      if (l.object && (l.key == "extras" || l.key == "extensions") && &l != &levels_.back()) return true;
    error = path() + " is " + clip(raw, 40) + ": not a whole number of bytes or elements that a glTF file (below 2 GB) can hold";
    return false;
  }
  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const auto& l = levels_[i];
      if (l.object) {
        if (!p.empty()) p += '.';
        p += clip(l.key, 40);
      } else {
        p += '[' + std::to_string(l.index - 1) + ']';
      }
    }
    return p;
  }
};

std::uint32_t u32(const std::uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24); }

}  // namespace

std::string checkJson(const char* text, std::size_t size) {
  Guard guard;
  json::sax_parse(text, text + size, &guard, json::input_format_t::json, false);
  return guard.error;
}

GlbJson glbJsonChunk(const std::uint8_t* bytes, std::size_t size) {
  GlbJson out;
  // Header: magic "glTF", version, total length; then chunk 0: length, type "JSON".
  if (size < 20 || u32(bytes) != 0x46546C67u) {
    out.error = "not a valid glTF 2.0 binary (.glb): the file is too short or lacks the glTF header";
    return out;
  }
  const std::uint64_t total = u32(bytes + 8), jsonLength = u32(bytes + 12);
  if (total > size) {
    out.error = "not a valid glTF 2.0 binary (.glb): its header says " + std::to_string(total) + " bytes, the file has " + std::to_string(size);
    return out;
  }
  if (u32(bytes + 16) != 0x4E4F534Au || 20 + jsonLength > total) {
    out.error = "not a valid glTF 2.0 binary (.glb): the JSON chunk (" + std::to_string(jsonLength) + " bytes) is missing or runs past the end of the file";
    return out;
  }
  out.text = reinterpret_cast<const char*>(bytes + 20);
  out.size = static_cast<std::size_t>(jsonLength);
  return out;
}

std::string clip(const std::string& s, std::size_t chars) {
  if (s.size() <= chars) return s;
  std::size_t n = chars > 3 ? chars - 3 : 0;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0u) == 0x80u) --n;  // not inside a UTF-8 sequence
  return s.substr(0, n) + "...";
}

namespace {

// The glTF 2.0 schema's types for the properties lumicap reads or that decide what is
// drawn (glTF 2.0 specification, 5. Properties Reference). Unknown properties, extras and
// extensions' own contents (beyond being objects) are left alone.
class Schema {
 public:
  std::string error;

  void check(const json& root) {
    if (!object(root, "the document")) return;
    field(root, "asset", "", Req::Yes, [&](const json& a, const std::string& p) {
      if (object(a, p)) field(a, "version", p, Req::Yes, str);
    });
    field(root, "scene", "", Req::No, uint);
    for (const char* list : {"extensionsUsed", "extensionsRequired"})
      field(root, list, "", Req::No, [&](const json& v, const std::string& p) { arrayOf(v, p, str); });
    items(root, "scenes", [&](const json& o, const std::string& p) { field(o, "nodes", p, Req::No, uints); });
    items(root, "nodes", [&](const json& o, const std::string& p) {
      for (const char* k : {"mesh", "skin", "camera"}) field(o, k, p, Req::No, uint);
      field(o, "children", p, Req::No, uints);
      field(o, "matrix", p, Req::No, numbers(16));
      field(o, "translation", p, Req::No, numbers(3));
      field(o, "rotation", p, Req::No, numbers(4));
      field(o, "scale", p, Req::No, numbers(3));
    });
    items(root, "meshes", [&](const json& o, const std::string& p) {
      field(o, "primitives", p, Req::Yes, [&](const json& prims, const std::string& pp) {
        if (!array(prims, pp)) return;
        if (prims.empty()) return fail(pp + " is empty (a mesh needs at least one primitive)");
        arrayOf(prims, pp, [&](const json& prim, const std::string& q) {
          if (!object(prim, q)) return;
          field(prim, "attributes", q, Req::Yes, [&](const json& at, const std::string& aq) {
            if (!object(at, aq)) return;
            for (const auto& [k, v] : at.items()) uint(v, aq + "." + k);
          });
          for (const char* k : {"indices", "material", "mode"}) field(prim, k, q, Req::No, uint);
        });
      });
    });
    items(root, "materials", [&](const json& o, const std::string& p) {
      field(o, "pbrMetallicRoughness", p, Req::No, [&](const json& pbr, const std::string& q) {
        if (!object(pbr, q)) return;
        field(pbr, "baseColorFactor", q, Req::No, numbers(4));
        for (const char* k : {"metallicFactor", "roughnessFactor"}) field(pbr, k, q, Req::No, number);
        for (const char* k : {"baseColorTexture", "metallicRoughnessTexture"}) field(pbr, k, q, Req::No, textureInfo);
      });
      for (const char* k : {"normalTexture", "occlusionTexture", "emissiveTexture"}) field(o, k, p, Req::No, textureInfo);
      field(o, "emissiveFactor", p, Req::No, numbers(3));
      field(o, "alphaMode", p, Req::No, [&](const json& v, const std::string& q) {
        if (expect(v.is_string(), v, q, "a string") && v != "OPAQUE" && v != "MASK" && v != "BLEND") fail(q + " is '" + clip(v.get<std::string>(), 40) + "', not OPAQUE, MASK or BLEND");
      });
      field(o, "alphaCutoff", p, Req::No, number);
      field(o, "doubleSided", p, Req::No, boolean);
    });
    items(root, "textures", [&](const json& o, const std::string& p) {
      for (const char* k : {"sampler", "source"}) field(o, k, p, Req::No, uint);
    });
    items(root, "samplers", [&](const json& o, const std::string& p) {
      for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"}) field(o, k, p, Req::No, uint);
    });
    items(root, "images", [&](const json& o, const std::string& p) {
      for (const char* k : {"uri", "mimeType"}) field(o, k, p, Req::No, str);
      field(o, "bufferView", p, Req::No, uint);
    });
    items(root, "accessors", [&](const json& o, const std::string& p) {
      for (const char* k : {"bufferView", "byteOffset"}) field(o, k, p, Req::No, uint);
      for (const char* k : {"componentType", "count"}) field(o, k, p, Req::Yes, uint);
      field(o, "type", p, Req::Yes, str);
      field(o, "normalized", p, Req::No, boolean);
      field(o, "sparse", p, Req::No, [&](const json& sp, const std::string& q) { object(sp, q); });
    });
    items(root, "bufferViews", [&](const json& o, const std::string& p) {
      field(o, "buffer", p, Req::Yes, uint);
      field(o, "byteLength", p, Req::Yes, uint);
      for (const char* k : {"byteOffset", "byteStride", "target"}) field(o, k, p, Req::No, uint);
    });
    items(root, "buffers", [&](const json& o, const std::string& p) {
      field(o, "byteLength", p, Req::Yes, uint);
      field(o, "uri", p, Req::No, str);
    });
    for (const char* list : {"animations", "skins", "cameras"}) items(root, list, [](const json&, const std::string&) {});
    every(root, "");
  }

 private:
  enum class Req { No, Yes };
  using Check = std::function<void(const json&, const std::string&)>;

  void fail(const std::string& message) {
    if (error.empty()) error = message;
  }
  static std::string typeName(const json& v) { return v.is_object() ? "an object" : v.is_array() ? "an array" : v.is_string() ? "a string" : v.is_boolean() ? "a boolean" : v.is_null() ? "null" : "a number"; }
  bool expect(bool ok, const json& v, const std::string& path, const char* what) {
    if (!ok) fail(path + " must be " + what + " (it is " + typeName(v) + ")");
    return ok;
  }
  bool object(const json& v, const std::string& p) { return expect(v.is_object(), v, p, "an object"); }
  bool array(const json& v, const std::string& p) { return expect(v.is_array(), v, p, "an array"); }
  const Check str = [this](const json& v, const std::string& p) { expect(v.is_string(), v, p, "a string"); };
  const Check number = [this](const json& v, const std::string& p) { expect(v.is_number(), v, p, "a number"); };
  const Check boolean = [this](const json& v, const std::string& p) { expect(v.is_boolean(), v, p, "a boolean"); };
  const Check uint = [this](const json& v, const std::string& p) {
    expect(v.is_number_unsigned() || (v.is_number_float() && v.get<double>() >= 0 && std::floor(v.get<double>()) == v.get<double>()), v, p, "a non-negative integer");
  };
  const Check uints = [this](const json& v, const std::string& p) { arrayOf(v, p, uint); };
  Check numbers(std::size_t n) {
    return [this, n](const json& v, const std::string& p) {
      if (!array(v, p)) return;
      if (v.size() != n) return fail(p + " must have " + std::to_string(n) + " numbers (it has " + std::to_string(v.size()) + ")");
      arrayOf(v, p, number);
    };
  }
  const Check textureInfo = [this](const json& v, const std::string& p) {
    if (!object(v, p)) return;
    field(v, "index", p, Req::Yes, uint);
    field(v, "texCoord", p, Req::No, uint);
    for (const char* k : {"scale", "strength"}) field(v, k, p, Req::No, number);
  };
  void arrayOf(const json& v, const std::string& p, const Check& each) {
    if (!array(v, p)) return;
    for (std::size_t i = 0; i < v.size() && error.empty(); ++i) each(v[i], p + "[" + std::to_string(i) + "]");
  }
  void field(const json& o, const char* key, const std::string& path, Req req, const Check& check) {
    const std::string p = path.empty() ? key : path + "." + key;
    const auto it = o.find(key);
    if (it == o.end()) {
      if (req == Req::Yes) fail(p + " is missing (required)");
      return;
    }
    check(*it, p);
  }
  void items(const json& root, const char* list, const Check& each) {
    field(root, list, "", Req::No, [&](const json& v, const std::string& p) {
      arrayOf(v, p, [&](const json& o, const std::string& q) {
        if (object(o, q)) each(o, q);
      });
    });
  }
  // Everywhere: a name is a string, extensions an object of objects.
  void every(const json& v, const std::string& p) {
    if (!error.empty()) return;
    if (v.is_object()) {
      for (const auto& [k, c] : v.items()) {
        const std::string q = p.empty() ? k : p + "." + k;
        if (k == "extras") continue;
        if (k == "name" && !c.is_string()) return fail(q + " must be a string (it is " + typeName(c) + ")");
        if (k == "extensions") {
          if (!object(c, q)) return;
          for (const auto& [e, body] : c.items())
            if (!body.is_object()) return fail(q + "." + e + " must be an object (it is " + typeName(body) + ")");
        }
        every(c, q);
      }
    } else if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) every(v[i], p + "[" + std::to_string(i) + "]");
    }
  }
};

}  // namespace

JsonFacts readJsonFacts(const char* text, std::size_t size) {
  JsonFacts facts;
  const json j = json::parse(text, text + size, nullptr, false);
  if (j.is_discarded()) return facts;  // checkJson reports the syntax
  if (j.is_object()) {
    const auto it = j.find("extensionsRequired");
    if (it != j.end() && it->is_array())
      for (const auto& e : *it)
        if (e.is_string()) facts.required.push_back(e.get<std::string>());
  }
  Schema schema;
  schema.check(j);
  facts.schemaError = clip(schema.error, 300);
  return facts;
}

}  // namespace lumicap::gltf_guard
