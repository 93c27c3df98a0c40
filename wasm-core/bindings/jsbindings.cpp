// The only file that includes emscripten headers: it exposes the core to JavaScript.
//
// Why embind: it gives typed value objects and enums with no hand-written glue, and
// keeps the core free of JS concerns. Calls that run per frame (a later issue) pass
// plain numbers or a shared typed array so they allocate nothing; calls like ECC
// alignment that run per probe rebuild may copy their image arguments.
// The TypeScript declaration of this API is web/src/core/lumicap_core.d.ts.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <vector>

#include "lumicap/alignment.h"
#include "lumicap/build_info.h"

using emscripten::val;

namespace {

val alignEccJs(const val& templatePixels, const val& inputPixels, int width, int height, int motion,
               int maxIterations, double epsilon) {
  const auto templ = emscripten::convertJSArrayToNumberVector<float>(templatePixels);
  const auto input = emscripten::convertJSArrayToNumberVector<float>(inputPixels);
  val out = val::object();
  const std::size_t expected = width > 0 && height > 0 ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) : 0;
  if (templ.size() != expected || input.size() != expected) {
    out.set("ok", false);
    out.set("correlation", 0.0);
    out.set("warp", val::array(std::vector<double>(lumicap::kIdentity3.begin(), lumicap::kIdentity3.end())));
    out.set("error", std::string("pixel arrays must hold width*height values"));
    return out;
  }
  lumicap::EccOptions options;
  options.motion = static_cast<lumicap::MotionModel>(motion);
  options.maxIterations = maxIterations;
  options.epsilon = epsilon;
  const auto r = lumicap::alignEcc({templ.data(), width, height}, {input.data(), width, height}, options);
  out.set("ok", r.ok);
  out.set("correlation", r.correlation);
  out.set("warp", val::array(std::vector<double>(r.warp.begin(), r.warp.end())));
  out.set("error", r.error);
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(lumicap_core) {
  emscripten::value_object<lumicap::BuildInfo>("BuildInfo")
      .field("coreVersion", &lumicap::BuildInfo::coreVersion)
      .field("opencvVersion", &lumicap::BuildInfo::opencvVersion)
      .field("compiler", &lumicap::BuildInfo::compiler)
      .field("buildType", &lumicap::BuildInfo::buildType)
      .field("target", &lumicap::BuildInfo::target);
  emscripten::function("buildInfo", &lumicap::buildInfo);
  emscripten::function("alignEcc", &alignEccJs);
}
