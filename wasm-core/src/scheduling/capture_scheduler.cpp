#include "lumicap/capture_scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <glm/geometric.hpp>

#include "lumicap/cube_faces.h"

namespace lumicap {
namespace {

constexpr double kUnitQuaternionTolerance = 1e-3;  // float32 poses from WebXR are unit to ~1e-6
constexpr int kMaxImageSide = 16384;
// Kept frames whose exposures differ by less than this (in stops) count as the same
// exposure, measured or estimated: 0.1 stop is 2.5x the estimates' 90th-percentile
// error (1-4%, 0.01-0.04 stops, in the radiometry tests and the eval), so noise alone
// rarely makes two views of one moment.
constexpr double kSameExposureStops = 0.1;

bool finite(double v) { return std::isfinite(v); }

int popcount64(std::uint64_t v) { return static_cast<int>(std::bitset<64>(v).count()); }

// Does the pinhole camera see world direction w? (camera looks down -Z, image y down)
bool imageSees(const KeptImage& img, const glm::dquat& cameraFromWorld, const glm::dvec3& w) {
  const glm::dvec3 c = cameraFromWorld * w;
  if (c.z >= 0.0) return false;
  const double u = img.intrinsics.cx + img.intrinsics.fx * (c.x / -c.z);
  const double v = img.intrinsics.cy - img.intrinsics.fy * (c.y / -c.z);
  return u >= 0.0 && u < img.intrinsics.width && v >= 0.0 && v < img.intrinsics.height;
}

// Spread of a set of log2 exposure times: (range, smallest gap between neighbours).
struct ExposureSpread {
  double range = 0, minGap = 0;
  bool betterThan(const ExposureSpread& o) const {
    if (range > o.range + 1e-9) return true;
    if (range < o.range - 1e-9) return false;
    return minGap > o.minGap + 1e-9;
  }
};

ExposureSpread spreadOf(std::vector<double> stops) {
  ExposureSpread s;
  if (stops.size() < 2) return s;
  std::sort(stops.begin(), stops.end());
  s.range = stops.back() - stops.front();
  s.minGap = stops[1] - stops[0];
  for (std::size_t i = 2; i < stops.size(); ++i) s.minGap = std::min(s.minGap, stops[i] - stops[i - 1]);
  return s;
}

}  // namespace

const char* frameStatusMessage(FrameStatus status) {
  switch (status) {
    case FrameStatus::Ok: return "ok";
    case FrameStatus::NonFiniteTimestamp: return "timestamp is not a finite number";
    case FrameStatus::TimestampWentBackwards: return "timestamp is earlier than the previous frame's";
    case FrameStatus::NonFinitePosition: return "position has a NaN or infinite coordinate";
    case FrameStatus::BadOrientation: return "orientation is not a finite unit quaternion";
    case FrameStatus::BadExposure: return "exposure time or ISO is negative or not finite";
    case FrameStatus::BadIntrinsics: return "intrinsics are not a plausible pinhole camera";
    case FrameStatus::BadParams: return "scheduler parameters are invalid";
  }
  return "unknown status";
}

std::string CaptureScheduler::validate(const SchedulerParams& p) {
  if (!(p.grid.spacingMetres > 0.0) || !finite(p.grid.spacingMetres)) return "grid spacing must be a positive number of metres";
  if (!(p.grid.captureRadiusMetres > 0.0) || p.grid.captureRadiusMetres > p.grid.spacingMetres / 2.0)
    return "capture radius must be positive and at most half the grid spacing";
  if (!(p.reachAngleRadians > 0.0) || p.reachAngleRadians > M_PI / 2.0) return "reach angle must be in (0, 90] degrees";
  if (p.imagesPerCone < 1 || p.imagesPerCone > 16) return "images per cone must be 1..16";
  if (!(p.minIntervalSeconds >= 0.0) || !finite(p.minIntervalSeconds)) return "minimum interval must be >= 0 seconds";
  if (p.firstBuildReadyCones < 1 || p.firstBuildReadyCones > kConeCount) return "N (first build) must be 1..54 ready cones";
  if (p.rebuildNewReadyCones < 1 || p.rebuildNewReadyCones > kConeCount) return "M (rebuild) must be 1..54 new ready cones";
  if (!(p.bracketStopsEv > 0.0) || p.bracketStopsEv > 8.0) return "bracket stops must be in (0, 8] EV";
  if (!(p.refreshSeconds >= 0.0)) return "unknown-exposure refresh must be >= 0 seconds (infinity: never)";
  if (!(p.firstBuildSeconds >= 0.0)) return "first-build time must be >= 0 seconds (infinity: N ready cones only)";
  return {};
}

CaptureScheduler::CaptureScheduler(SchedulerParams params)
    : mParams(params), mParamsOk(validate(params).empty()), mGrid(params.grid) {}

FrameStatus CaptureScheduler::check(const FrameInput& f) const {
  if (!mParamsOk) return FrameStatus::BadParams;
  if (!finite(f.timestampSeconds)) return FrameStatus::NonFiniteTimestamp;
  if (mHasLastFrame && f.timestampSeconds < mLastTimestamp) return FrameStatus::TimestampWentBackwards;
  const auto& p = f.worldFromCamera.position;
  if (!finite(p.x) || !finite(p.y) || !finite(p.z)) return FrameStatus::NonFinitePosition;
  const auto& q = f.worldFromCamera.orientation;
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!finite(n) || std::abs(n - 1.0) > kUnitQuaternionTolerance) return FrameStatus::BadOrientation;
  const auto& e = f.exposure;
  if (!finite(e.seconds) || e.seconds < 0.0 || !finite(e.iso) || e.iso < 0.0) return FrameStatus::BadExposure;
  const auto& k = f.intrinsics;
  if (!finite(k.fx) || !finite(k.fy) || !finite(k.cx) || !finite(k.cy) || k.fx <= 0 || k.fy <= 0 || k.width < 1 ||
      k.height < 1 || k.width > kMaxImageSide || k.height > kMaxImageSide)
    return FrameStatus::BadIntrinsics;
  return FrameStatus::Ok;
}

// Slot policy: see the header. In-radius frames in a cone of in-radius images follow
// the exposure rules (measured frames exactly as originally, a kept Estimated image
// only adding "replace it after an Unknown one"); distance precedes them when full.
bool CaptureScheduler::chooseSlot(const ConeImages& cone, const FrameInput& f, double distanceMetres, int& slot) const {
  const auto& imgs = cone.images;
  const int count = static_cast<int>(imgs.size());
  const double radius = mParams.grid.captureRadiusMetres;
  const bool far = distanceMetres > radius;  // as ProbeGrid::locate's inRadius
  auto isFar = [&](const KeptImage& k) { return k.distanceMetres > radius; };
  auto tooClose = [&](const KeptImage& k) { return std::abs(f.timestampSeconds - k.timestampSeconds) < mParams.minIntervalSeconds; };
  auto firstUnknown = [&] {
    for (int i = 0; i < count; ++i)
      if (!imgs[static_cast<std::size_t>(i)].exposure.known()) return i;
    return -1;
  };
  // The oldest Unknown image the frame may refresh (far frame: far images at least as
  // far as it), if the frame is at least refreshSeconds newer; else -1.
  auto staleUnknown = [&] {
    int oldest = -1;
    for (int i = 0; i < count; ++i) {
      const KeptImage& k = imgs[static_cast<std::size_t>(i)];
      if (k.exposure.known() || (far && !(isFar(k) && k.distanceMetres >= distanceMetres))) continue;
      if (oldest < 0 || k.timestampSeconds < imgs[static_cast<std::size_t>(oldest)].timestampSeconds) oldest = i;
    }
    if (oldest >= 0 && f.timestampSeconds - imgs[static_cast<std::size_t>(oldest)].timestampSeconds >= mParams.refreshSeconds) return oldest;
    return -1;
  };
  // Among the slots `candidates`, the one whose replacement by `stop` gives the best
  // spread of the set `stops` (parallel to imgs, only candidates' entries replaced), if
  // it strictly improves; else -1.
  auto bestSpreadSlot = [&](const std::vector<double>& stops, const std::vector<int>& candidates, double stop) {
    ExposureSpread best = spreadOf(stops);
    int bestSlot = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      std::vector<double> candidate = stops;
      candidate[c] = stop;
      const ExposureSpread s = spreadOf(candidate);
      if (s.betterThan(best)) best = s, bestSlot = candidates[c];
    }
    return bestSlot;
  };

  // Near-duplicates, by the frame's exposure source (whatever the distances).
  const bool known = f.exposure.known();
  const bool estimated = known && f.exposure.source == ExposureSource::Estimated;
  const double stop = known ? std::log2(f.exposure.seconds) : 0.0;
  for (const auto& k : imgs) {
    if (!tooClose(k)) continue;
    if (!known) return false;
    const bool sameStop = k.exposure.known() && std::abs(std::log2(k.exposure.seconds) - stop) < kSameExposureStops;
    // Estimated: an Unknown image or an estimate within kSameExposureStops (estimates
    // are noisy). Auto-exposure moving as the view turns brackets naturally, so a frame
    // close in time with a clearly different exposure is worth keeping, as for measured
    // exposures. Measured: a measured image at the same exposure.
    if (estimated ? (!k.exposure.known() || sameStop) : (k.exposure.measured() && sameStop)) return false;
  }
  if (count < mParams.imagesPerCone) return slot = count, true;

  // Full: distance first. The farthest far image the frame may replace (in radius: any).
  const double farEnough = far ? distanceMetres + kFarReplaceMarginMetres : radius;
  int farthest = -1;
  for (int i = 0; i < count; ++i) {
    const KeptImage& k = imgs[static_cast<std::size_t>(i)];
    if (isFar(k) && k.distanceMetres >= farEnough && (farthest < 0 || k.distanceMetres > imgs[static_cast<std::size_t>(farthest)].distanceMetres)) farthest = i;
  }
  if (farthest >= 0) return slot = farthest, true;
  if (far) {
    if (known) return false;
    const int u = staleUnknown();
    if (u < 0) return false;
    return slot = u, true;
  }

  // In radius, every image in radius: the exposure rules.
  if (!known) {
    const int u = staleUnknown();
    if (u < 0) return false;
    return slot = u, true;
  }
  if (const int u = firstUnknown(); u >= 0) return slot = u, true;
  if (estimated) {
    // Compete with the Estimated images only: they share the solve's gauge.
    std::vector<double> stops;
    std::vector<int> candidates;
    for (int i = 0; i < count; ++i) {
      const Exposure& e = imgs[static_cast<std::size_t>(i)].exposure;
      if (e.source == ExposureSource::Estimated) stops.push_back(std::log2(e.seconds)), candidates.push_back(i);
    }
    const int best = bestSpreadSlot(stops, candidates, stop);
    if (best < 0) return false;
    return slot = best, true;
  }
  for (int i = 0; i < count; ++i)
    if (imgs[static_cast<std::size_t>(i)].exposure.source == ExposureSource::Estimated) return slot = i, true;

  std::vector<double> stops;
  std::vector<int> candidates;
  for (int i = 0; i < count; ++i) stops.push_back(std::log2(imgs[static_cast<std::size_t>(i)].exposure.seconds)), candidates.push_back(i);
  const int best = bestSpreadSlot(stops, candidates, stop);
  if (best < 0) return false;
  slot = best;
  return true;
}

void CaptureScheduler::newProbe() {
  ProbeState p;
  for (auto& c : p.cones) c.images.reserve(static_cast<std::size_t>(mParams.imagesPerCone));
  mProbes.push_back(std::move(p));
}

FrameDecision CaptureScheduler::onFrame(const FrameInput& f) {
  FrameDecision d;
  d.status = check(f);
  if (d.status != FrameStatus::Ok) return d;
  place(f, d);
  // After the slot decision, whatever it was: the time rule depends on the clock, not
  // only on a cone becoming ready, and not on where this frame is: a probe the user
  // walked out of before its 4 s had passed is due all the same (its images are there,
  // and it may be the one nearest the object). The frame's own probe reports it in d.
  checkFirstBuildByTime(d.probe, f.timestampSeconds, d);
  FrameDecision elsewhere;
  for (int probe = 0; probe < static_cast<int>(mProbes.size()); ++probe)
    if (probe != d.probe) checkFirstBuildByTime(probe, f.timestampSeconds, elsewhere);
  return d;
}

// The time rule for a first build (header): a never-built probe with a ready cone is due
// once firstBuildSeconds have passed since its first kept image. Allocation-free; the
// ready-cone scan runs only once the time has passed, until the build is due.
void CaptureScheduler::checkFirstBuildByTime(int probe, double seconds, FrameDecision& d) {
  ProbeState& p = mProbes[static_cast<std::size_t>(probe)];
  if (p.built || p.needsBuild || std::isnan(p.firstKeptSeconds)) return;
  if (!(seconds - p.firstKeptSeconds >= mParams.firstBuildSeconds)) return;  // infinity: never
  for (const auto& cone : p.cones)
    if (static_cast<int>(cone.images.size()) >= mParams.imagesPerCone) {
      p.needsBuild = d.buildNeeded = true;
      return;
    }
}

// Locates the frame and decides its cone and slot (everything but the time rule).
void CaptureScheduler::place(const FrameInput& f, FrameDecision& d) {
  const GridLookup where = mGrid.locate(f.worldFromCamera.position);
  if (where.created) newProbe();
  d.probe = where.probe;
  d.probeCreated = where.created;
  d.inRadius = where.inRadius;
  d.distanceMetres = where.horizontalDistance;
  const int previousProbe = mLastProbe, previousCone = mLastCone;
  mHasLastFrame = true;
  mLastTimestamp = f.timestampSeconds;
  if (f.exposure.known() && f.exposure.source == ExposureSource::Metadata) mLastMeteredSeconds = f.exposure.seconds;
  mLastProbe = d.probe;
  mLastCone = -1;
  if (!where.inRadius && !mParams.farFieldFrames) return;  // the thesis's strict radius

  ProbeState& probe = mProbes[static_cast<std::size_t>(d.probe)];
  probe.lastFrameSeconds = f.timestampSeconds;
  d.cone = classifyDirection(viewDirection(f.worldFromCamera.orientation), mParams.reachAngleRadians);
  mLastCone = d.cone;
  if (d.cone < 0) return;

  ConeImages& cone = probe.cones[static_cast<std::size_t>(d.cone)];
  const bool wasReady = static_cast<int>(cone.images.size()) >= mParams.imagesPerCone;
  const bool entering = d.probe != previousProbe || d.cone != previousCone;
  if (entering && !wasReady && f.capabilities.canSetExposure && mLastMeteredSeconds > 0.0) {
    d.requestBracket = true;
    const double s = mParams.bracketStopsEv;
    d.bracketSeconds = {mLastMeteredSeconds * std::exp2(-s), mLastMeteredSeconds, mLastMeteredSeconds * std::exp2(s)};
  }

  int slot = -1;
  if (!chooseSlot(cone, f, d.distanceMetres, slot)) return;
  d.keep = true;
  d.slot = slot;
  const KeptImage kept{f.imageId, f.timestampSeconds, f.worldFromCamera, f.intrinsics, f.exposure, d.distanceMetres};
  if (slot < static_cast<int>(cone.images.size())) {
    d.replacedImageId = cone.images[static_cast<std::size_t>(slot)].imageId;
    cone.images[static_cast<std::size_t>(slot)] = kept;
  } else {
    cone.images.push_back(kept);
  }
  recomputeConeCoverage(probe, d.cone);
  probe.changedSinceBuild |= 1ull << d.cone;
  if (std::isnan(probe.firstKeptSeconds)) probe.firstKeptSeconds = f.timestampSeconds;

  d.coneBecameReady = !wasReady && static_cast<int>(cone.images.size()) >= mParams.imagesPerCone;
  if (d.coneBecameReady && !probe.needsBuild) {
    const std::uint64_t ready = readyMask(d.probe);
    const bool due = probe.built ? popcount64(ready & ~probe.readyAtLastBuild) >= mParams.rebuildNewReadyCones
                                 : popcount64(ready) >= mParams.firstBuildReadyCones;
    if (due) probe.needsBuild = d.buildNeeded = true;
  }
}

bool CaptureScheduler::coneReady(int probe, int cone) const {
  return static_cast<int>(mProbes[static_cast<std::size_t>(probe)].cones[static_cast<std::size_t>(cone)].images.size()) >=
         mParams.imagesPerCone;
}

std::uint64_t CaptureScheduler::readyMask(int probe) const {
  std::uint64_t mask = 0;
  for (int c = 0; c < kConeCount; ++c)
    if (coneReady(probe, c)) mask |= 1ull << c;
  return mask;
}

ProbeStats CaptureScheduler::stats(int probe) const {
  const ProbeState& p = mProbes[static_cast<std::size_t>(probe)];
  ProbeStats s;
  CoverageBits seen;
  for (int c = 0; c < kConeCount; ++c) {
    const auto n = static_cast<int>(p.cones[static_cast<std::size_t>(c)].images.size());
    s.keptImages += n;
    s.conesWithImages += n > 0;
    s.readyCones += n >= mParams.imagesPerCone;
    seen |= p.coneCoverage[static_cast<std::size_t>(c)];
  }
  double solidAngle = 0;
  for (int t = 0; t < kCoverageTexels; ++t)
    if (seen[static_cast<std::size_t>(t)]) solidAngle += coverageTexelSolidAngle(t);
  s.seenSolidAngleFraction = solidAngle / (4.0 * M_PI);
  s.built = p.built;
  s.needsBuild = p.needsBuild;
  s.buildCount = p.buildCount;
  return s;
}

std::vector<int> CaptureScheduler::pendingBuilds() const {
  std::vector<int> out;
  for (int p = 0; p < probeCount(); ++p)
    if (mProbes[static_cast<std::size_t>(p)].needsBuild) out.push_back(p);
  return out;
}

std::vector<BuildImage> CaptureScheduler::buildPlan(int probe) const {
  std::vector<BuildImage> out;
  const ProbeState& p = mProbes[static_cast<std::size_t>(probe)];
  for (int c = 0; c < kConeCount; ++c)
    for (const auto& img : p.cones[static_cast<std::size_t>(c)].images) out.push_back({c, img});
  return out;
}

void CaptureScheduler::markBuilt(int probe) {
  ProbeState& p = mProbes[static_cast<std::size_t>(probe)];
  p.built = true;
  p.needsBuild = false;
  p.buildCount += 1;
  p.readyAtLastBuild = readyMask(probe);
  p.changedSinceBuild = 0;
}

int CaptureScheduler::setEstimatedExposures(const std::vector<std::pair<std::int64_t, double>>& logExposures) {
  constexpr double kMaxAbsLog = 700.0;  // exp(709) is the largest finite double
  std::unordered_map<std::int64_t, double> byId;
  byId.reserve(logExposures.size());
  for (const auto& [id, logE] : logExposures)
    if (std::isfinite(logE) && std::abs(logE) <= kMaxAbsLog) byId[id] = logE;
  int updated = 0;
  for (auto& p : mProbes)
    for (auto& cone : p.cones)
      for (auto& img : cone.images) {
        if (img.exposure.measured()) continue;
        const auto it = byId.find(img.imageId);
        if (it == byId.end()) continue;
        img.exposure.seconds = std::exp(it->second);
        img.exposure.source = ExposureSource::Estimated;
        ++updated;
      }
  return updated;
}

std::vector<std::int64_t> CaptureScheduler::forgetImages(int probe) {
  std::vector<std::int64_t> ids;
  if (probe < 0 || probe >= probeCount()) return ids;
  ProbeState& p = mProbes[static_cast<std::size_t>(probe)];
  for (int c = 0; c < kConeCount; ++c) {
    auto& images = p.cones[static_cast<std::size_t>(c)].images;
    if (images.empty()) continue;
    for (const auto& img : images) ids.push_back(img.imageId);
    images.clear();  // keeps the reserved capacity
    p.coneCoverage[static_cast<std::size_t>(c)].reset();
    p.changedSinceBuild |= 1ull << c;
  }
  p.readyAtLastBuild = 0;
  p.needsBuild = false;
  // Never built: the time rule counts from the next kept image. Built: it no longer
  // applies (only M), so the time is kept as it was.
  if (!p.built) p.firstKeptSeconds = std::numeric_limits<double>::quiet_NaN();
  return ids;
}

glm::dvec3 CaptureScheduler::coverageTexelDirection(int texel) {
  const int face = texel / (kCoverageFaceSize * kCoverageFaceSize);
  const int rem = texel % (kCoverageFaceSize * kCoverageFaceSize);
  const double s = (2.0 * (rem % kCoverageFaceSize) + 1.0) / kCoverageFaceSize - 1.0;
  const double t = (2.0 * (rem / kCoverageFaceSize) + 1.0) / kCoverageFaceSize - 1.0;
  return glm::normalize(cubeFaceDirection(face, s, t));
}

double CaptureScheduler::coverageTexelSolidAngle(int texel) {
  const int rem = texel % (kCoverageFaceSize * kCoverageFaceSize);
  const double step = 2.0 / kCoverageFaceSize;
  const double s0 = -1.0 + step * (rem % kCoverageFaceSize), t0 = -1.0 + step * (rem / kCoverageFaceSize);
  return cubeFaceSolidAngle(s0, t0, s0 + step, t0 + step);
}

void CaptureScheduler::recomputeConeCoverage(ProbeState& p, int cone) const {
  CoverageBits bits;
  for (const auto& img : p.cones[static_cast<std::size_t>(cone)].images) {
    const glm::dquat cameraFromWorld = glm::inverse(glm::normalize(img.worldFromCamera.orientation));
    for (int t = 0; t < kCoverageTexels; ++t)
      if (!bits[static_cast<std::size_t>(t)] && imageSees(img, cameraFromWorld, coverageTexelDirection(t))) bits.set(static_cast<std::size_t>(t));
  }
  p.coneCoverage[static_cast<std::size_t>(cone)] = bits;
}

}  // namespace lumicap
