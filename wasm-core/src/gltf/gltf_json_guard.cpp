// See gltf_json_guard.h. A SAX pass (nlohmann's, the parser tinygltf itself uses):
// no document is built, the depth is known at every token, and a number is seen with
// its JSON path and raw text before any conversion can truncate it.
#include "gltf_json_guard.h"

#include <cmath>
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

std::vector<std::string> requiredExtensions(const char* text, std::size_t size) {
  std::vector<std::string> out;
  const json j = json::parse(text, text + size, nullptr, false);
  if (!j.is_object()) return out;
  const auto it = j.find("extensionsRequired");
  if (it == j.end() || !it->is_array()) return out;
  for (const auto& e : *it)
    if (e.is_string()) out.push_back(e.get<std::string>());
  return out;
}

}  // namespace lumicap::gltf_guard
