// The only file that includes emscripten headers: it exposes the core to JavaScript.
//
// Why embind: it gives typed value objects and enums with no hand-written glue, and
// keeps the core free of JS concerns. Calls that run per frame (a later issue) pass
// plain numbers or a shared typed array so they allocate nothing; calls like ECC
// alignment that run per probe rebuild may copy their image arguments.
// The TypeScript declaration of this API is web/src/core/lumicap_core.d.ts.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <array>
#include <cmath>
#include <vector>

#include "lumicap/alignment.h"
#include "lumicap/rotation_registration.h"
#include "lumicap/bracket_calibration.h"
#include "lumicap/build_info.h"
#include "lumicap/capture_scheduler.h"
#include "lumicap/clipped_sources.h"
#include "lumicap/cube_faces.h"
#include "lumicap/gltf_model.h"
#include "lumicap/radiometry.h"
#include "lumicap/opencv_entries.h"

using emscripten::val;

namespace {

// Clipped light sources of a map (clipped_sources.h): rgba (6 n^2 x 4 floats) and
// clipped (6 n^2 bytes) in, the estimated map (a new Float32Array) and the regions out.
val estimateClippedSourcesJs(const val& rgba, const val& clipped, int faceSize, const val& options) {
  auto pixels = emscripten::convertJSArrayToNumberVector<float>(rgba);
  const auto flags = emscripten::convertJSArrayToNumberVector<std::uint8_t>(clipped);
  val out = val::object();
  const std::size_t texels = faceSize > 0 ? static_cast<std::size_t>(6 * faceSize) * static_cast<std::size_t>(faceSize) : 0;
  if (texels == 0 || pixels.size() != texels * 4 || flags.size() != texels) {
    out.set("error", std::string("rgba must hold 6 n^2 x 4 floats and clipped 6 n^2 bytes for face size n"));
    return out;
  }
  lumicap::ClippedSourceOptions o;
  if (options.hasOwnProperty("circumsolarRatio")) o.circumsolarRatio = options["circumsolarRatio"].as<double>();
  if (options.hasOwnProperty("compactRadiusDegrees")) o.compactRadiusDegrees = options["compactRadiusDegrees"].as<double>();
  if (options.hasOwnProperty("maxTexelRadiance")) o.maxTexelRadiance = options["maxTexelRadiance"].as<double>();
  const auto sources = lumicap::estimateClippedSources({faceSize, pixels.data(), flags.data()}, o);
  const auto vec3 = [](const glm::dvec3& v) { return val::array(std::vector<double>{v.x, v.y, v.z}); };
  val list = val::array();
  for (const auto& s : sources) {
    val x = val::object();
    x.set("direction", vec3(s.direction));
    x.set("regionSolidAngle", s.regionSolidAngle);
    x.set("equivalentRadiusDegrees", s.equivalentRadiusDegrees);
    x.set("solidity", s.solidity);
    x.set("modelled", s.modelled);
    x.set("clipLevel", vec3(s.clipLevel));
    x.set("discRadiance", vec3(s.discRadiance));
    x.set("energy", vec3(s.energy));
    x.set("measuredEnergy", vec3(s.measuredEnergy));
    x.set("rings", s.rings);
    x.set("fitRelativeRms", s.fitRelativeRms);
    x.set("texelsChanged", s.texelsChanged);
    x.set("note", s.note);
    list.call<void>("push", x);
  }
  out.set("sources", list);
  out.set("rgba", val::global("Float32Array").new_(val(emscripten::typed_memory_view(pixels.size(), pixels.data()))));
  return out;
}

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

// Camera grey, map grey (same size), map mask (bytes, nonzero = data), OpenCV-convention
// intrinsics: the rotation from the rendered view to the camera's (rotation_registration.h).
val registerRotationJs(const val& cameraPixels, const val& mapPixels, const val& maskBytes, int width, int height, double fx, double fy,
                       double cx, double cy) {
  const auto camera = emscripten::convertJSArrayToNumberVector<float>(cameraPixels);
  const auto map = emscripten::convertJSArrayToNumberVector<float>(mapPixels);
  const auto mask = emscripten::convertJSArrayToNumberVector<std::uint8_t>(maskBytes);
  const std::size_t expected = width > 0 && height > 0 ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) : 0;
  lumicap::RotationRegistration r;
  if (expected == 0 || camera.size() != expected || map.size() != expected || mask.size() != expected)
    r.error = "camera, map and mask must hold width*height values each";
  else
    r = lumicap::registerRotation({camera.data(), width, height}, {map.data(), width, height}, mask.data(), {fx, fy, cx, cy});
  val out = val::object();
  out.set("ok", r.ok);
  out.set("error", r.error);
  out.set("rotation", val::array(std::vector<double>(r.rotation.begin(), r.rotation.end())));
  out.set("angleDegrees", r.angleDegrees);
  out.set("correlation", r.correlation);
  out.set("overlap", r.overlap);
  out.set("greyPerDegree", r.greyPerDegree);
  out.set("covariance", val::array(std::vector<double>(r.covariance.begin(), r.covariance.end())));
  return out;
}

// ---- Capture scheduler ----
// The per-frame call reads its input from, and writes its decision to, two Float64
// arrays that live in wasm memory and are shared with JS (see frameLayout()): one call,
// no arguments, no JS objects, no allocation.

// Field names, in order: the single definition of the shared arrays' layout. The
// TypeScript wrapper looks offsets up by name from frameLayout().
const char* const kInputFields[] = {
    "timestampSeconds", "imageId", "px", "py", "pz", "qx", "qy", "qz", "qw", "fx", "fy", "cx", "cy", "width", "height",
    "exposureSeconds", "iso", "exposureSource", "canSetExposure"};
const char* const kOutputFields[] = {
    "status", "probe", "probeCreated", "inRadius", "distanceMetres", "cone", "keep", "slot", "replacedImageId",
    "coneBecameReady", "buildNeeded", "requestBracket", "bracket0", "bracket1", "bracket2"};
constexpr std::size_t kInputSize = sizeof(kInputFields) / sizeof(kInputFields[0]);
constexpr std::size_t kOutputSize = sizeof(kOutputFields) / sizeof(kOutputFields[0]);
static_assert(kOutputSize == 15, "SchedulerBinding::onFrame writes o[0..14] in kOutputFields order");

struct SchedulerConfig {
  double spacingMetres, captureRadiusMetres, reachAngleDegrees;
  int imagesPerCone;
  double minIntervalSeconds;
  int firstBuildReadyCones, rebuildNewReadyCones;
  double bracketStopsEv;
  bool farFieldFrames;
  double refreshSeconds;
  double firstBuildSeconds;
};

lumicap::SchedulerParams toParams(const SchedulerConfig& c) {
  lumicap::SchedulerParams p;
  p.grid.spacingMetres = c.spacingMetres;
  p.grid.captureRadiusMetres = c.captureRadiusMetres;
  p.reachAngleRadians = c.reachAngleDegrees * M_PI / 180.0;
  p.imagesPerCone = c.imagesPerCone;
  p.minIntervalSeconds = c.minIntervalSeconds;
  p.firstBuildReadyCones = c.firstBuildReadyCones;
  p.rebuildNewReadyCones = c.rebuildNewReadyCones;
  p.bracketStopsEv = c.bracketStopsEv;
  p.farFieldFrames = c.farFieldFrames;
  p.refreshSeconds = c.refreshSeconds;
  p.firstBuildSeconds = c.firstBuildSeconds;
  return p;
}

SchedulerConfig defaultSchedulerConfig() {
  const lumicap::SchedulerParams p;
  return {p.grid.spacingMetres, p.grid.captureRadiusMetres, p.reachAngleRadians * 180.0 / M_PI, p.imagesPerCone,
          p.minIntervalSeconds, p.firstBuildReadyCones, p.rebuildNewReadyCones, p.bracketStopsEv, p.farFieldFrames,
          p.refreshSeconds, p.firstBuildSeconds};
}

std::string validateSchedulerConfig(const SchedulerConfig& c) { return lumicap::CaptureScheduler::validate(toParams(c)); }

val frameLayout() {
  val out = val::object();
  val in = val::array(), o = val::array();
  for (std::size_t i = 0; i < kInputSize; ++i) in.call<void>("push", std::string(kInputFields[i]));
  for (std::size_t i = 0; i < kOutputSize; ++i) o.call<void>("push", std::string(kOutputFields[i]));
  out.set("input", in);
  out.set("output", o);
  return out;
}

std::string frameStatusText(int status) { return lumicap::frameStatusMessage(static_cast<lumicap::FrameStatus>(status)); }

// The numbering of the enums that cross into JavaScript as numbers (the frame layout's
// exposureSource field, alignEcc's motion argument, frame status codes): the TypeScript
// wrappers read the values from here by name, so each enum is defined once, in the core.
val enumValues() {
  val out = val::object();
  val exposure = val::object();
  exposure.set("unknown", static_cast<int>(lumicap::ExposureSource::Unknown));
  exposure.set("metadata", static_cast<int>(lumicap::ExposureSource::Metadata));
  exposure.set("requested", static_cast<int>(lumicap::ExposureSource::Requested));
  exposure.set("estimated", static_cast<int>(lumicap::ExposureSource::Estimated));
  out.set("ExposureSource", exposure);
  val motion = val::object();
  motion.set("Translation", static_cast<int>(lumicap::MotionModel::Translation));
  motion.set("Euclidean", static_cast<int>(lumicap::MotionModel::Euclidean));
  motion.set("Affine", static_cast<int>(lumicap::MotionModel::Affine));
  motion.set("Homography", static_cast<int>(lumicap::MotionModel::Homography));
  out.set("MotionModel", motion);
  val status = val::object();
  status.set("Ok", static_cast<int>(lumicap::FrameStatus::Ok));
  out.set("FrameStatus", status);
  return out;
}

// One direction of the core's cube-face table (the test of the face mapping evaluates it
// beside the TypeScript and GLSL copies on the same points).
val cubeFaceDirectionJs(int face, double s, double t) {
  const glm::dvec3 d = lumicap::cubeFaceDirection(face, s, t);
  return val::array(std::vector<double>{d.x, d.y, d.z});
}

val coneDirectionsJs() {
  std::vector<double> flat;
  for (const auto& d : lumicap::coneDirections()) flat.insert(flat.end(), {d.x, d.y, d.z});
  return val::array(flat);
}

val keptImageJs(int cone, const lumicap::KeptImage& img) {
  val o = val::object();
  o.set("cone", cone);
  o.set("imageId", static_cast<double>(img.imageId));
  o.set("timestampSeconds", img.timestampSeconds);
  const auto& p = img.worldFromCamera.position;
  const auto& q = img.worldFromCamera.orientation;
  o.set("position", val::array(std::vector<double>{p.x, p.y, p.z}));
  o.set("orientation", val::array(std::vector<double>{q.x, q.y, q.z, q.w}));
  const auto& k = img.intrinsics;
  o.set("intrinsics", val::array(std::vector<double>{k.fx, k.fy, k.cx, k.cy, static_cast<double>(k.width), static_cast<double>(k.height)}));
  o.set("exposureSeconds", img.exposure.seconds);
  o.set("exposureSource", static_cast<int>(img.exposure.source));
  o.set("distanceMetres", img.distanceMetres);
  return o;
}

class SchedulerBinding {
 public:
  explicit SchedulerBinding(const SchedulerConfig& config) : mScheduler(toParams(config)) {}

  val inputView() { return val(emscripten::typed_memory_view(mIn.size(), mIn.data())); }
  val outputView() { return val(emscripten::typed_memory_view(mOut.size(), mOut.data())); }

  int onFrame() {
    const double* in = mIn.data();
    lumicap::FrameInput f;
    f.timestampSeconds = in[0];
    f.imageId = static_cast<std::int64_t>(in[1]);
    f.worldFromCamera.position = {in[2], in[3], in[4]};
    f.worldFromCamera.orientation = glm::dquat(in[8], in[5], in[6], in[7]);  // (w, x, y, z)
    f.intrinsics = {in[9], in[10], in[11], in[12], toInt(in[13]), toInt(in[14])};
    f.exposure.seconds = in[15];
    f.exposure.iso = in[16];
    const int source = toInt(in[17]);
    f.exposure.source = source >= 0 && source <= static_cast<int>(lumicap::ExposureSource::Estimated) ? static_cast<lumicap::ExposureSource>(source) : lumicap::ExposureSource::Unknown;
    f.capabilities.canSetExposure = in[18] != 0.0;
    const lumicap::FrameDecision d = mScheduler.onFrame(f);
    double* o = mOut.data();
    o[0] = static_cast<double>(d.status);
    o[1] = d.probe;
    o[2] = d.probeCreated;
    o[3] = d.inRadius;
    o[4] = d.distanceMetres;
    o[5] = d.cone;
    o[6] = d.keep;
    o[7] = d.slot;
    o[8] = static_cast<double>(d.replacedImageId);
    o[9] = d.coneBecameReady;
    o[10] = d.buildNeeded;
    o[11] = d.requestBracket;
    o[12] = d.bracketSeconds[0];
    o[13] = d.bracketSeconds[1];
    o[14] = d.bracketSeconds[2];
    return static_cast<int>(d.status);
  }

  int probeCount() const { return mScheduler.probeCount(); }

  val probeInfo(int probe) const {
    if (probe < 0 || probe >= mScheduler.probeCount()) return val::null();
    const auto s = mScheduler.stats(probe);
    const auto& site = mScheduler.grid().site(probe);
    val o = val::object();
    o.set("probe", probe);
    o.set("cell", val::array(std::vector<int>{site.cell.i, site.cell.k}));
    o.set("centre", val::array(std::vector<double>{site.centre.x, site.centre.y, site.centre.z}));
    o.set("readyCones", s.readyCones);
    o.set("keptImages", s.keptImages);
    o.set("conesWithImages", s.conesWithImages);
    o.set("seenSolidAngleFraction", s.seenSolidAngleFraction);
    o.set("built", s.built);
    o.set("needsBuild", s.needsBuild);
    o.set("buildCount", s.buildCount);
    std::vector<int> ready, images;
    for (int c = 0; c < lumicap::kConeCount; ++c) {
      ready.push_back(mScheduler.coneReady(probe, c) ? 1 : 0);
      images.push_back(static_cast<int>(mScheduler.probe(probe).cones[static_cast<std::size_t>(c)].images.size()));
    }
    o.set("readyByCone", val::array(ready));
    o.set("imagesByCone", val::array(images));
    return o;
  }

  val pendingBuilds() const { return val::array(mScheduler.pendingBuilds()); }

  val buildPlan(int probe) const {
    val arr = val::array();
    if (probe < 0 || probe >= mScheduler.probeCount()) return arr;
    for (const auto& b : mScheduler.buildPlan(probe)) arr.call<void>("push", keptImageJs(b.cone, b.image));
    return arr;
  }

  // After a radiometry solve: ids and natural-log exposures (relative) of kept images.
  int setEstimatedExposures(const val& ids, const val& logExposures) {
    const auto i = emscripten::convertJSArrayToNumberVector<double>(ids);
    const auto e = emscripten::convertJSArrayToNumberVector<double>(logExposures);
    std::vector<std::pair<std::int64_t, double>> pairs;
    for (std::size_t k = 0; k < i.size() && k < e.size(); ++k) pairs.emplace_back(static_cast<std::int64_t>(i[k]), e[k]);
    return mScheduler.setEstimatedExposures(pairs);
  }

  val forgetImages(int probe) {
    val arr = val::array();
    if (probe < 0 || probe >= mScheduler.probeCount()) return arr;
    for (const auto id : mScheduler.forgetImages(probe)) arr.call<void>("push", static_cast<double>(id));
    return arr;
  }

  bool markBuilt(int probe) {
    if (probe < 0 || probe >= mScheduler.probeCount()) return false;
    mScheduler.markBuilt(probe);
    return true;
  }

  val nearestProbes(double x, double z, int k) const {
    val arr = val::array();
    for (const auto& p : mScheduler.grid().nearestProbes({x, 0.0, z}, k)) {
      val o = val::object();
      o.set("probe", p.probe);
      o.set("horizontalDistance", p.horizontalDistance);
      arr.call<void>("push", o);
    }
    return arr;
  }

  val serialize() const {
    const auto bytes = mScheduler.serialize();
    // Copy out: the view into wasm memory would not outlive this call.
    return val::global("Uint8Array").new_(val(emscripten::typed_memory_view(bytes.size(), bytes.data())));
  }

  std::string deserialize(const val& bytes) {
    const auto data = emscripten::convertJSArrayToNumberVector<std::uint8_t>(bytes);
    return mScheduler.deserialize(data.data(), data.size());
  }

 private:
  static int toInt(double v) { return std::isfinite(v) && std::abs(v) < 2e9 ? static_cast<int>(v) : -1; }

  lumicap::CaptureScheduler mScheduler;
  std::array<double, kInputSize> mIn{};
  std::array<double, kOutputSize> mOut{};
};

// ---- Radiometry (lumicap/radiometry.h, lumicap/bracket_calibration.h) ----
// Response models cross as { terms, a: [[...K], [...K], [...K]] } (R, G, B); tables as
// { r, g, b } arrays of 256 f^-1 values; poses as [px, py, pz, qx, qy, qz, qw] and
// intrinsics as [fx, fy, cx, cy, width, height], like the rest of the bindings.

val responseModelJs(const lumicap::ResponseModel& m) {
  val o = val::object();
  o.set("terms", m.terms);
  val a = val::array();
  for (int c = 0; c < 3; ++c) {
    std::vector<double> row(m.a[static_cast<std::size_t>(c)].begin(), m.a[static_cast<std::size_t>(c)].begin() + m.terms);
    a.call<void>("push", val::array(row));
  }
  o.set("a", a);
  return o;
}

lumicap::ResponseModel responseModelFrom(const val& o) {
  lumicap::ResponseModel m;
  m.terms = o["terms"].as<int>();
  if (m.terms < 1 || m.terms > lumicap::kMaxResponseTerms) return m;  // validate() reports it
  for (int c = 0; c < 3; ++c) {
    const auto row = emscripten::convertJSArrayToNumberVector<double>(o["a"][c]);
    for (int k = 0; k < m.terms && k < static_cast<int>(row.size()); ++k) m.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = row[static_cast<std::size_t>(k)];
  }
  return m;
}

val tableJs(const lumicap::ResponseTable& t) {
  val o = val::object();
  const char* names[] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c) o.set(names[c], val::array(std::vector<double>(t[static_cast<std::size_t>(c)].begin(), t[static_cast<std::size_t>(c)].end())));
  return o;
}

lumicap::Pose poseFrom(const val& p) {
  const auto v = emscripten::convertJSArrayToNumberVector<double>(p);
  lumicap::Pose pose;
  if (v.size() < 7) {
    pose.orientation = glm::dquat(std::nan(""), 0, 0, 0);  // refused by the store as non-finite
    return pose;
  }
  pose.position = {v[0], v[1], v[2]};
  pose.orientation = glm::dquat(v[6], v[3], v[4], v[5]);  // (w, x, y, z)
  return pose;
}

lumicap::Intrinsics intrinsicsFrom(const val& k) {
  const auto v = emscripten::convertJSArrayToNumberVector<double>(k);
  if (v.size() < 6) return {};
  auto toInt = [](double x) { return std::isfinite(x) && std::abs(x) < 2e9 ? static_cast<int>(x) : -1; };
  return {v[0], v[1], v[2], v[3], toInt(v[4]), toInt(v[5])};
}

val responseModelSrgbJs() { return responseModelJs(lumicap::ResponseModel::srgb()); }

val responseModelFromTableJs(const val& table) {
  lumicap::ResponseTable t{};
  const char* names[] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c) {
    const auto v = emscripten::convertJSArrayToNumberVector<double>(table[names[c]]);
    for (std::size_t i = 0; i < t[0].size() && i < v.size(); ++i) t[static_cast<std::size_t>(c)][i] = v[i];
  }
  const auto fit = lumicap::ResponseModel::fromTable(t);
  val o = val::object();
  o.set("ok", fit.ok);
  o.set("message", fit.message);
  o.set("model", responseModelJs(fit.model));
  o.set("rmsLog", val::array(std::vector<double>(fit.rmsLog.begin(), fit.rmsLog.end())));
  return o;
}

val responseInverseTableJs(const val& model) {
  const auto m = responseModelFrom(model);
  const auto problem = m.validate();
  if (!problem.empty()) return val(problem);
  return tableJs(m.inverseTable());
}

lumicap::RadiometryOptions radiometryOptionsFrom(const val& o) {
  lumicap::RadiometryOptions opt;
  if (o.hasOwnProperty("solveResponse")) opt.solveResponse = o["solveResponse"].as<bool>();
  if (o.hasOwnProperty("prior")) opt.prior = responseModelFrom(o["prior"]);
  if (o.hasOwnProperty("minExposureSpanStops")) opt.minExposureSpanStops = o["minExposureSpanStops"].as<double>();
  if (o.hasOwnProperty("robust")) opt.robust = o["robust"].as<bool>();
  return opt;
}

class RadiometryBinding {
 public:
  std::string addImage(double id, const val& pose, const val& intrinsics, const val& rgb, int width, int height, double knownSeconds, int group) {
    const auto pixels = emscripten::convertJSArrayToNumberVector<std::uint8_t>(rgb);
    const std::size_t expected = width > 0 && height > 0 ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3 : 0;
    if (pixels.size() != expected) return "thumbnail must hold width*height*3 bytes (RGB8)";
    return mStore.addImage(static_cast<std::int64_t>(id), poseFrom(pose), intrinsicsFrom(intrinsics), pixels.data(), width, height, knownSeconds, group);
  }
  bool removeImage(double id) { return mStore.removeImage(static_cast<std::int64_t>(id)); }
  bool hasImage(double id) const { return mStore.hasImage(static_cast<std::int64_t>(id)); }
  int imageCount() const { return mStore.imageCount(); }

  val solve(const val& options) {
    const auto r = mStore.solve(radiometryOptionsFrom(options));
    val o = val::object();
    o.set("ok", r.ok);
    o.set("message", r.message);
    val ids = val::array(), logs = val::array(), components = val::array(), imagePairs = val::array(), known = val::array();
    for (const auto& img : r.images) {
      ids.call<void>("push", static_cast<double>(img.id));
      logs.call<void>("push", img.logExposure);
      components.call<void>("push", img.component);
      imagePairs.call<void>("push", img.pairs);
      known.call<void>("push", img.known);
    }
    o.set("ids", ids);
    o.set("logExposures", logs);
    o.set("components", components);
    o.set("imagePairs", imagePairs);
    o.set("known", known);
    o.set("response", responseModelJs(r.response));
    o.set("responseSolved", r.responseSolved);
    o.set("scaleFromData", r.scaleFromData);
    o.set("exposureSpanStops", r.exposureSpanStops);
    o.set("pairs", r.pairs);
    o.set("rejectedPairs", r.rejectedPairs);
    o.set("samples", r.samples);
    o.set("residualRms", r.residualRms);
    o.set("componentCount", r.components);
    return o;
  }

  // A solve's answer from another store with the same images (the worker's), as
  // solve() returns it, and the options it was made with: estimates then match that
  // store's exactly. Doubles pass through JS numbers unchanged.
  void adopt(const val& solution, const val& options) {
    lumicap::RadiometryResult r;
    r.ok = solution["ok"].as<bool>();
    r.message = solution["message"].as<std::string>();
    const auto ids = emscripten::convertJSArrayToNumberVector<double>(solution["ids"]);
    const auto logs = emscripten::convertJSArrayToNumberVector<double>(solution["logExposures"]);
    const auto components = emscripten::convertJSArrayToNumberVector<int>(solution["components"]);
    const auto pairs = emscripten::convertJSArrayToNumberVector<int>(solution["imagePairs"]);
    const auto known = emscripten::convertJSArrayToNumberVector<int>(solution["known"]);
    for (std::size_t k = 0; k < ids.size() && k < logs.size() && k < components.size() && k < pairs.size() && k < known.size(); ++k) {
      lumicap::ImageExposure ie;
      ie.id = static_cast<std::int64_t>(ids[k]);
      ie.logExposure = logs[k];
      ie.component = components[k];
      ie.pairs = pairs[k];
      ie.known = known[k] != 0;
      r.images.push_back(ie);
    }
    r.response = responseModelFrom(solution["response"]);
    r.responseSolved = solution["responseSolved"].as<bool>();
    r.scaleFromData = solution["scaleFromData"].as<bool>();
    r.exposureSpanStops = solution["exposureSpanStops"].as<double>();
    r.pairs = solution["pairs"].as<int>();
    r.rejectedPairs = solution["rejectedPairs"].as<int>();
    r.samples = solution["samples"].as<int>();
    r.residualRms = solution["residualRms"].as<double>();
    r.components = solution["componentCount"].as<int>();
    lumicap::SamplingOptions sampling;
    if (options.hasOwnProperty("robust")) sampling.robust = options["robust"].as<bool>();
    mStore.adopt(r, sampling);
  }

  val estimateExposure(const val& pose, const val& intrinsics, const val& rgb, int width, int height, int group) const {
    const auto pixels = emscripten::convertJSArrayToNumberVector<std::uint8_t>(rgb);
    val o = val::object();
    const std::size_t expected = width > 0 && height > 0 ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3 : 0;
    if (pixels.size() != expected) {
      o.set("ok", false);
      o.set("message", std::string("thumbnail must hold width*height*3 bytes (RGB8)"));
      return o;
    }
    const auto e = mStore.estimateExposure(poseFrom(pose), intrinsicsFrom(intrinsics), pixels.data(), width, height, group);
    o.set("ok", e.ok);
    o.set("message", e.message);
    o.set("logExposure", e.logExposure);
    o.set("overlappingImages", e.overlappingImages);
    o.set("samples", e.samples);
    return o;
  }

 private:
  lumicap::RadiometryStore mStore;
};

// The thesis's calibration (3.3.1, 4.2): a bracket of a still view, AlignMTB, CalibrateDebevec.
val calibrateFromBracketJs(const val& images, int width, int height, int channels, const val& seconds, const std::string& debevecWeights) {
  const auto count = images["length"].as<unsigned>();
  std::vector<std::vector<std::uint8_t>> pixels;
  std::vector<lumicap::BracketImage> views;
  for (unsigned i = 0; i < count; ++i) pixels.push_back(emscripten::convertJSArrayToNumberVector<std::uint8_t>(images[i]));
  val o = val::object();
  const std::size_t expected = width > 0 && height > 0 && (channels == 3 || channels == 4) ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels) : 0;
  for (const auto& p : pixels) {
    if (p.size() != expected) {
      o.set("ok", false);
      o.set("message", std::string("every bracket image must hold width*height*channels bytes (channels 3 or 4)"));
      return o;
    }
    views.push_back({p.data(), width, height, channels});
  }
  lumicap::BracketOptions options;
  if (debevecWeights == "opencv") {
    options.debevecWeights = lumicap::DebevecWeights::OpenCv;
  } else if (debevecWeights != "paper") {
    o.set("ok", false);
    o.set("message", std::string("debevecWeights must be 'paper' or 'opencv'"));
    return o;
  }
  const auto r = lumicap::calibrateFromBracket(views, emscripten::convertJSArrayToNumberVector<double>(seconds), options);
  o.set("ok", r.ok);
  o.set("message", r.message);
  o.set("inverse", tableJs(r.inverse));
  o.set("model", responseModelJs(r.model));
  o.set("fitRmsLog", val::array(std::vector<double>(r.fitRmsLog.begin(), r.fitRmsLog.end())));
  o.set("normalisedByClipping", r.normalisedByClipping);
  val shifts = val::array();
  for (const auto& sft : r.alignment.shifts) shifts.call<void>("push", val::array(std::vector<int>{sft.dx, sft.dy}));
  o.set("shifts", shifts);
  return o;
}

// ---- glTF ----
template <typename T>
val typedCopy(const char* type, const std::vector<T>& v) {
  // A copy: views into wasm memory would not outlive the call.
  return val::global(type).new_(val(emscripten::typed_memory_view(v.size(), v.data())));
}

val textureRefJs(const lumicap::GltfTextureRef& t) {
  val o = val::object();
  o.set("image", t.image);
  o.set("texCoord", t.texCoord);
  o.set("wrapS", t.wrapS);
  o.set("wrapT", t.wrapT);
  o.set("minFilter", t.minFilter);
  o.set("magFilter", t.magFilter);
  o.set("uvFromTexcoord", val::array(std::vector<float>(t.uvFromTexcoord.begin(), t.uvFromTexcoord.end())));
  return o;
}

val loadGltfJs(const val& mainBytes, bool binary, const val& names, const val& files) {
  const auto bytes = emscripten::convertJSArrayToNumberVector<std::uint8_t>(mainBytes);
  lumicap::GltfExternalFiles external;
  const auto count = names["length"].as<unsigned>();
  for (unsigned i = 0; i < count; ++i)
    external[names[i].as<std::string>()] = emscripten::convertJSArrayToNumberVector<std::uint8_t>(files[i]);
  const lumicap::GltfScene scene = lumicap::loadGltf(bytes.data(), bytes.size(), binary, external);
  val out = val::object();
  out.set("error", scene.error);
  val warnings = val::array();
  for (const auto& w : scene.warnings) warnings.call<void>("push", w);
  out.set("warnings", warnings);
  val prims = val::array();
  for (const auto& p : scene.primitives) {
    val o = val::object();
    o.set("positions", typedCopy("Float32Array", p.positions));
    o.set("normals", typedCopy("Float32Array", p.normals));
    o.set("tangents", typedCopy("Float32Array", p.tangents));
    o.set("texcoords", typedCopy("Float32Array", p.texcoords));
    o.set("texcoords1", typedCopy("Float32Array", p.texcoords1));
    o.set("colors", typedCopy("Float32Array", p.colors));
    o.set("indices", typedCopy("Uint32Array", p.indices));
    o.set("material", p.material);
    o.set("worldFromModel", val::array(std::vector<float>(p.worldFromModel.begin(), p.worldFromModel.end())));
    o.set("tangentsDerived", p.tangentsDerived);
    o.set("node", p.node);
    o.set("skin", p.skin);
    o.set("joints", typedCopy("Float32Array", p.joints));
    o.set("weights", typedCopy("Float32Array", p.weights));
    val targetPositions = val::array(), targetNormals = val::array();
    for (const auto& t : p.targetPositions) targetPositions.call<void>("push", typedCopy("Float32Array", t));
    for (const auto& t : p.targetNormals) targetNormals.call<void>("push", typedCopy("Float32Array", t));
    o.set("targetPositions", targetPositions);
    o.set("targetNormals", targetNormals);
    prims.call<void>("push", o);
  }
  out.set("primitives", prims);
  val mats = val::array();
  for (const auto& m : scene.materials) {
    val o = val::object();
    o.set("name", m.name);
    o.set("baseColorFactor", val::array(std::vector<float>(m.baseColorFactor.begin(), m.baseColorFactor.end())));
    o.set("baseColorTexture", textureRefJs(m.baseColorTexture));
    o.set("metallicFactor", m.metallicFactor);
    o.set("roughnessFactor", m.roughnessFactor);
    o.set("metallicRoughnessTexture", textureRefJs(m.metallicRoughnessTexture));
    o.set("normalTexture", textureRefJs(m.normalTexture));
    o.set("normalScale", m.normalScale);
    o.set("occlusionTexture", textureRefJs(m.occlusionTexture));
    o.set("occlusionStrength", m.occlusionStrength);
    o.set("emissiveTexture", textureRefJs(m.emissiveTexture));
    o.set("emissiveFactor", val::array(std::vector<float>(m.emissiveFactor.begin(), m.emissiveFactor.end())));
    o.set("emissiveStrength", m.emissiveStrength);
    o.set("ior", m.ior);
    o.set("specularStrength", m.specularStrength);
    o.set("specularStrengthTexture", textureRefJs(m.specularStrengthTexture));
    o.set("specularColorFactor", val::array(std::vector<float>(m.specularColorFactor.begin(), m.specularColorFactor.end())));
    o.set("specularColorTexture", textureRefJs(m.specularColorTexture));
    o.set("clearcoatFactor", m.clearcoatFactor);
    o.set("clearcoatTexture", textureRefJs(m.clearcoatTexture));
    o.set("clearcoatRoughnessFactor", m.clearcoatRoughnessFactor);
    o.set("clearcoatRoughnessTexture", textureRefJs(m.clearcoatRoughnessTexture));
    o.set("clearcoatNormalTexture", textureRefJs(m.clearcoatNormalTexture));
    o.set("clearcoatNormalScale", m.clearcoatNormalScale);
    o.set("sheenColorFactor", val::array(std::vector<float>(m.sheenColorFactor.begin(), m.sheenColorFactor.end())));
    o.set("sheenColorTexture", textureRefJs(m.sheenColorTexture));
    o.set("sheenRoughnessFactor", m.sheenRoughnessFactor);
    o.set("sheenRoughnessTexture", textureRefJs(m.sheenRoughnessTexture));
    o.set("transmissionFactor", m.transmissionFactor);
    o.set("transmissionTexture", textureRefJs(m.transmissionTexture));
    o.set("thicknessFactor", m.thicknessFactor);
    o.set("thicknessTexture", textureRefJs(m.thicknessTexture));
    o.set("attenuationDistance", m.attenuationDistance);
    o.set("attenuationColor", val::array(std::vector<float>(m.attenuationColor.begin(), m.attenuationColor.end())));
    o.set("unlit", m.unlit);
    o.set("specularGlossiness", m.specularGlossiness);
    o.set("specularFactor", val::array(std::vector<float>(m.specularFactor.begin(), m.specularFactor.end())));
    o.set("glossinessFactor", m.glossinessFactor);
    // glTF's own spelling: no numbering to keep equal across languages.
    o.set("alphaMode", std::string(m.alphaMode == lumicap::AlphaMode::Mask ? "MASK" : m.alphaMode == lumicap::AlphaMode::Blend ? "BLEND" : "OPAQUE"));
    o.set("alphaCutoff", m.alphaCutoff);
    o.set("doubleSided", m.doubleSided);
    mats.call<void>("push", o);
  }
  out.set("materials", mats);
  val images = val::array();
  for (const auto& img : scene.images) {
    val o = val::object();
    o.set("name", img.name);
    o.set("mimeType", img.mimeType);
    o.set("bytes", typedCopy("Uint8Array", img.bytes));
    images.call<void>("push", o);
  }
  out.set("images", images);
  val nodes = val::array();
  for (const auto& n : scene.nodes) {
    val o = val::object();
    o.set("parent", n.parent);
    o.set("translation", val::array(std::vector<float>(n.translation.begin(), n.translation.end())));
    o.set("rotation", val::array(std::vector<float>(n.rotation.begin(), n.rotation.end())));
    o.set("scale", val::array(std::vector<float>(n.scale.begin(), n.scale.end())));
    o.set("matrix", n.hasMatrix ? val::array(std::vector<float>(n.matrix.begin(), n.matrix.end())) : val::null());
    o.set("weights", val::array(n.weights));
    nodes.call<void>("push", o);
  }
  out.set("nodes", nodes);
  val skins = val::array();
  for (const auto& k : scene.skins) {
    val o = val::object();
    o.set("joints", val::array(k.joints));
    o.set("inverseBindMatrices", typedCopy("Float32Array", k.inverseBindMatrices));
    skins.call<void>("push", o);
  }
  out.set("skins", skins);
  val animations = val::array();
  for (const auto& a : scene.animations) {
    val o = val::object();
    o.set("name", a.name);
    o.set("durationSeconds", a.durationSeconds);
    val channels = val::array();
    for (const auto& c : a.channels) {
      static const char* const kPaths[] = {"translation", "rotation", "scale", "weights"};
      static const char* const kInterpolations[] = {"STEP", "LINEAR", "CUBICSPLINE"};
      val ch = val::object();
      ch.set("node", c.node);
      ch.set("path", std::string(kPaths[static_cast<int>(c.path)]));
      ch.set("interpolation", std::string(kInterpolations[static_cast<int>(c.interpolation)]));
      ch.set("components", c.components);
      ch.set("times", typedCopy("Float32Array", c.times));
      ch.set("values", typedCopy("Float32Array", c.values));
      channels.call<void>("push", ch);
    }
    o.set("channels", channels);
    animations.call<void>("push", o);
  }
  out.set("animations", animations);
  out.set("boundsMin", val::array(std::vector<float>(scene.boundsMin.begin(), scene.boundsMin.end())));
  out.set("boundsMax", val::array(std::vector<float>(scene.boundsMax.begin(), scene.boundsMax.end())));
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(lumicap_core) {
  emscripten::function("loadGltf", &loadGltfJs);
  emscripten::value_object<SchedulerConfig>("SchedulerConfig")
      .field("spacingMetres", &SchedulerConfig::spacingMetres)
      .field("captureRadiusMetres", &SchedulerConfig::captureRadiusMetres)
      .field("reachAngleDegrees", &SchedulerConfig::reachAngleDegrees)
      .field("imagesPerCone", &SchedulerConfig::imagesPerCone)
      .field("minIntervalSeconds", &SchedulerConfig::minIntervalSeconds)
      .field("firstBuildReadyCones", &SchedulerConfig::firstBuildReadyCones)
      .field("rebuildNewReadyCones", &SchedulerConfig::rebuildNewReadyCones)
      .field("bracketStopsEv", &SchedulerConfig::bracketStopsEv)
      .field("farFieldFrames", &SchedulerConfig::farFieldFrames)
      .field("refreshSeconds", &SchedulerConfig::refreshSeconds)
      .field("firstBuildSeconds", &SchedulerConfig::firstBuildSeconds);
  emscripten::function("defaultSchedulerConfig", &defaultSchedulerConfig);
  emscripten::function("validateSchedulerConfig", &validateSchedulerConfig);
  emscripten::function("frameLayout", &frameLayout);
  emscripten::function("frameStatusText", &frameStatusText);
  emscripten::function("enumValues", &enumValues);
  emscripten::function("coneDirections", &coneDirectionsJs);
  emscripten::function("cubeFaceDirection", &cubeFaceDirectionJs);
  emscripten::function("coneCoveringRadiusDegrees", +[] { return lumicap::coneCoveringRadius() * 180.0 / M_PI; });
  emscripten::class_<SchedulerBinding>("CaptureScheduler")
      .constructor<const SchedulerConfig&>()
      .function("inputView", &SchedulerBinding::inputView)
      .function("outputView", &SchedulerBinding::outputView)
      .function("onFrame", &SchedulerBinding::onFrame)
      .function("probeCount", &SchedulerBinding::probeCount)
      .function("probeInfo", &SchedulerBinding::probeInfo)
      .function("pendingBuilds", &SchedulerBinding::pendingBuilds)
      .function("buildPlan", &SchedulerBinding::buildPlan)
      .function("markBuilt", &SchedulerBinding::markBuilt)
      .function("setEstimatedExposures", &SchedulerBinding::setEstimatedExposures)
      .function("forgetImages", &SchedulerBinding::forgetImages)
      .function("nearestProbes", &SchedulerBinding::nearestProbes)
      .function("serialize", &SchedulerBinding::serialize)
      .function("deserialize", &SchedulerBinding::deserialize);

  emscripten::value_object<lumicap::BuildInfo>("BuildInfo")
      .field("coreVersion", &lumicap::BuildInfo::coreVersion)
      .field("opencvVersion", &lumicap::BuildInfo::opencvVersion)
      .field("compiler", &lumicap::BuildInfo::compiler)
      .field("buildType", &lumicap::BuildInfo::buildType)
      .field("target", &lumicap::BuildInfo::target);
  emscripten::function("buildInfo", &lumicap::buildInfo);
  emscripten::function("alignEcc", &alignEccJs);
  emscripten::function("registerRotation", &registerRotationJs);
  emscripten::function("estimateClippedSources", &estimateClippedSourcesJs);

  emscripten::function("responseModelSrgb", &responseModelSrgbJs);
  emscripten::function("responseModelFromTable", &responseModelFromTableJs);
  emscripten::function("responseInverseTable", &responseInverseTableJs);
  emscripten::function("calibrateFromBracket", &calibrateFromBracketJs);
  emscripten::class_<RadiometryBinding>("RadiometryStore")
      .constructor<>()
      .function("addImage", &RadiometryBinding::addImage)
      .function("removeImage", &RadiometryBinding::removeImage)
      .function("hasImage", &RadiometryBinding::hasImage)
      .function("imageCount", &RadiometryBinding::imageCount)
      .function("solve", &RadiometryBinding::solve)
      .function("estimateExposure", &RadiometryBinding::estimateExposure)
      .function("adopt", &RadiometryBinding::adopt);
  emscripten::function("openCvEntryCount", +[] { return static_cast<double>(lumicap::openCvEntryCount()); });
}
