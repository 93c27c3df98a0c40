#pragma once
// Per-frame capture decisions (thesis 3.3.4, 4.3, 4.5 and figure 4.4): which probe a
// frame belongs to, which direction cone it falls in, whether the cone still needs
// images and which it keeps, when to ask the source for an exposure bracket, and
// when a probe must be (re)built.
//
// Build rule (thesis 3.3.4): a probe needs building when it was never built and has
// at least N ready cones, or was built and has at least M cones that became ready
// since. The thesis leaves N and M open; our defaults:
//   N = 4: with the ambient fill of the extraction pass (thesis 4.5.3) a map is
//     usable from the first build, so light arrives after about four looks around
//     (a few seconds) instead of waiting for a face to fill;
//   M = 4: a rebuild (accumulate every kept image, extract, prefilter) costs about
//     the same whatever changed, so batching four new cones caps a probe at about
//     13 rebuilds over its 54 cones while still refining the map every few seconds.
// Time rule (SchedulerParams::firstBuildSeconds, 4 s; not in the thesis): a probe that
// was never built is also due when it has at least one ready cone and at least that long
// has passed since its first kept image (session time, the frames' timestamps), whichever
// of N and this comes first. Looking mostly at one placed object fills few distinct
// cones, so N alone delayed the first light by 30-45 s in the eval; the extraction now
// fills the unseen sphere (pull-push over a prior and other probes' maps), so a map from
// one or two cones is already usable within seconds. 4 s: after a second or two of
// looking around, one cone holds three images 0.5 s apart. It is checked for every
// never-built probe on every valid frame, wherever the frame is (kept or not, in radius or
// far, in another cell, even one the strict radius drops), not only when a cone becomes
// ready, and only until the first build: rebuilds follow M alone. (Checking only the
// frame's own cell left a probe the user walked out of unbuilt: rooitou_park's walk in
// the eval left its first cell at 2.5 s with three ready cones, and the first light came
// from the next cell at 10.1 s.) FrameDecision::buildNeeded reports the frame's own
// probe; pendingBuilds() lists every due probe. Infinity: off (the thesis-like rule, N only). Forgetting a never-built
// probe's images restarts its clock from the next kept image.
//
// Far frames (SchedulerParams::farFieldFrames, the default): a frame outside the
// capture radius r is not dropped but assigned to its cell's probe (the nearest centre)
// as a far frame, with its horizontal distance kept: with r = 0.5 m in 2 m cells about
// 80% of the floor is outside r, so a walk would otherwise feed a probe almost nothing.
// The accumulation down-weights far images by distance (on the GPU, from the build
// plan's distanceMetres). Far images count towards a cone being ready, so a first build
// comes within seconds on a walk that leaves the radius; in-radius frames then replace
// them. farFieldFrames = false is the thesis's strict radius (3.3.2): far frames dropped.
//
// Slot policy (which Z images a cone keeps; thesis 3.3.4 leaves it open). A frame that
// is not a near-duplicate (by exposure source, below) takes a free slot, far or not.
// In a full cone, distance comes first:
// - an in-radius frame replaces the farthest far image, before the exposure rules: an
//   image taken within r beats any exposure gain from one taken away;
// - a far frame only replaces a far image at least kFarReplaceMarginMetres (0.25 m)
//   farther than itself (the farthest such), never an in-radius one, and does not
//   compete on exposure (the Unknown refresh below aside): nearer is less parallax,
//   and the margin keeps a walker's wobble from churning the cone.
// A full cone of in-radius images then follows the frame's exposure source:
// - Metadata / Requested (measured seconds): while the cone has room, keep every frame
//   except a near-duplicate (same exposure within 0.1 stop and within the minimum
//   interval of a measured kept image); when full, replace an Unknown image first, then
//   an Estimated one, else the image whose replacement widens the log-exposure range
//   the most (then the smallest gap between neighbours), only if it strictly improves.
// - Estimated (relative, noisy: radiometry.h): like measured, with a near-duplicate
//   being a frame within the minimum interval of a kept image that is Unknown or whose
//   estimate is within 0.1 stop (2.5x an estimate's p90 error): auto-exposure moving
//   as the view turns brackets naturally, and those frames are kept. It replaces an
//   Unknown image first, and it competes on span only with the cone's Estimated images
//   (one gauge), never replacing a measured one.
// - Unknown: keep frames at least minIntervalSeconds from every kept one while the cone
//   has room; in a full cone, replace the oldest Unknown image once the frame is at
//   least refreshSeconds newer (else a revisited probe without exposures would never
//   change). A far Unknown frame refreshes only a far Unknown image at least as far.
//
// Unknown exposure on a phone (WebXR gives none): the caller estimates each frame's
// exposure against the radiometry store (RadiometryStore::estimateExposure) and passes
// it as Estimated; after each solve it updates the kept images with
// setEstimatedExposures.
#include <array>
#include <bitset>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lumicap/cube_faces.h"
#include "lumicap/direction_cones.h"
#include "lumicap/frame.h"
#include "lumicap/probe_grid.h"

namespace lumicap {

struct SchedulerParams {
  GridParams grid;
  double reachAngleRadians = defaultReachAngle();
  int imagesPerCone = 3;             // Z (thesis 3.3.4)
  double minIntervalSeconds = 0.5;   // unknown or estimated exposure: kept frames at least this far apart
  int firstBuildReadyCones = 4;      // N
  int rebuildNewReadyCones = 4;      // M
  double bracketStopsEv = 2.0;       // bracket at EV -s, 0, +s around the metered exposure
  bool farFieldFrames = true;        // keep frames outside r as far frames (false: thesis 3.3.2, dropped)
  double refreshSeconds = 10.0;      // unknown exposure, full cone: replace an image this much older; >= 0, infinity = never
  double firstBuildSeconds = 4.0;    // never built: due with >= 1 ready cone this long after its first kept image; >= 0, infinity = N only
};

// A far frame replaces a far image of a full cone only when at least this much nearer.
constexpr double kFarReplaceMarginMetres = 0.25;

// Why a frame was rejected; the state is unchanged for every code but Ok.
enum class FrameStatus : int {
  Ok = 0,
  NonFiniteTimestamp = 1,
  TimestampWentBackwards = 2,
  NonFinitePosition = 3,
  BadOrientation = 4,  // zero, non-finite or not unit length (|1 - |q|| > 1e-3)
  BadExposure = 5,     // negative or non-finite seconds or ISO
  BadIntrinsics = 6,   // non-positive or non-finite focal length or centre, size outside 1..16384
  BadParams = 7,       // the scheduler was configured with invalid parameters
};

const char* frameStatusMessage(FrameStatus status);

struct FrameDecision {
  FrameStatus status = FrameStatus::Ok;
  int probe = -1;              // the probe of the frame's grid cell
  bool probeCreated = false;
  bool inRadius = false;       // within the capture radius (else a far frame, or dropped if farFieldFrames is off)
  double distanceMetres = 0;   // horizontal distance to the probe's centre
  int cone = -1;               // cone the view direction falls in, or -1
  bool keep = false;           // store this frame's image for the cone
  int slot = -1;               // slot it goes into, 0 .. Z-1
  std::int64_t replacedImageId = -1;  // image dropped from that slot, or -1
  bool coneBecameReady = false;
  bool buildNeeded = false;    // the probe now needs a (re)build
  bool requestBracket = false; // ask the source for a 3-frame bracket
  std::array<double, 3> bracketSeconds{0, 0, 0};
};

struct KeptImage {
  std::int64_t imageId = -1;
  double timestampSeconds = 0;
  Pose worldFromCamera;
  Intrinsics intrinsics;
  Exposure exposure;
  double distanceMetres = 0;  // horizontal distance to the probe's centre when kept (> r: a far image)
};

struct ConeImages {
  std::vector<KeptImage> images;  // up to Z, reserved at probe creation
};

// Coarse direction grid for the coverage estimate: 16x16 texels per cube face.
constexpr int kCoverageFaceSize = 16;
constexpr int kCoverageTexels = kFaceCount * kCoverageFaceSize * kCoverageFaceSize;
using CoverageBits = std::bitset<kCoverageTexels>;

struct ProbeState {
  std::array<ConeImages, kConeCount> cones;
  std::uint64_t readyAtLastBuild = 0;   // bit per cone
  std::uint64_t changedSinceBuild = 0;  // cones whose image set changed since the last build
  bool built = false;
  bool needsBuild = false;
  int buildCount = 0;
  double lastFrameSeconds = 0;          // last frame assigned to this probe
  // Time of the first image kept since the probe was created (or its images forgotten
  // before any build); NaN until then, or unknown (states of versions 1 and 2).
  double firstKeptSeconds = std::numeric_limits<double>::quiet_NaN();
  // Derived (not serialised): per-cone texels of the coverage grid seen by its images.
  std::array<CoverageBits, kConeCount> coneCoverage;
};

struct ProbeStats {
  int readyCones = 0;
  int keptImages = 0;
  int conesWithImages = 0;
  double seenSolidAngleFraction = 0;  // share of the sphere inside some kept image (coarse grid)
  bool built = false;
  bool needsBuild = false;
  int buildCount = 0;
};

struct BuildImage {
  int cone = -1;
  KeptImage image;
};

class CaptureScheduler {
 public:
  explicit CaptureScheduler(SchedulerParams params = {});

  // Empty when the parameters are usable, else what is wrong with them.
  static std::string validate(const SchedulerParams& params);

  const SchedulerParams& params() const { return mParams; }
  const ProbeGrid& grid() const { return mGrid; }

  // The per-frame call. Allocates nothing except when a frame enters a new grid cell.
  FrameDecision onFrame(const FrameInput& frame);

  int probeCount() const { return mGrid.probeCount(); }
  const ProbeState& probe(int id) const { return mProbes[static_cast<std::size_t>(id)]; }
  bool coneReady(int probe, int cone) const;
  std::uint64_t readyMask(int probe) const;
  ProbeStats stats(int probe) const;

  // Probes whose build is due, in id order.
  std::vector<int> pendingBuilds() const;
  // Every kept image of the probe (all cones, ready or not), cone by cone.
  std::vector<BuildImage> buildPlan(int probe) const;
  // The caller finished building the probe from buildPlan(probe).
  void markBuilt(int probe);

  // After a radiometric solve: every kept image named here whose exposure was not
  // measured (source Unknown or Estimated) gets seconds = exp(logExposure), source
  // Estimated. Entries with a non-finite logExposure or |logExposure| > 700 (exp would
  // overflow or underflow) are skipped, as are ids not kept. Returns how many kept
  // images were updated. The build state is left alone: the caller decides whether new
  // exposures warrant a rebuild.
  int setEstimatedExposures(const std::vector<std::pair<std::int64_t, double>>& logExposures);

  // Drops every kept image of the probe (their pixels were evicted for the memory
  // budget, or lost with the GPU context) and returns their ids, in buildPlan order.
  // The probe keeps `built` and its build count, so its map stays usable; its cones
  // refill from new frames, and since no cone counts as ready at the last build any
  // more, a rebuild is due after M (rebuildNewReadyCones) newly ready cones, as after
  // any build (N, or the time rule counted from the next kept image, if it was never
  // built). A pending build is cancelled (its images are gone). Out-of-range probe:
  // nothing happens, empty result.
  std::vector<std::int64_t> forgetImages(int probe);

  // Versioned, checksummed state (see state_codec.cpp). deserialize returns an empty
  // string on success, else why the bytes were rejected (state then unchanged).
  std::vector<std::uint8_t> serialize() const;
  std::string deserialize(const std::uint8_t* bytes, std::size_t size);

  // Coverage texel helpers (exposed for tests): direction and solid angle of texel t.
  static glm::dvec3 coverageTexelDirection(int texel);
  static double coverageTexelSolidAngle(int texel);

 private:
  FrameStatus check(const FrameInput& f) const;
  void place(const FrameInput& f, FrameDecision& d);
  void checkFirstBuildByTime(int probe, double seconds, FrameDecision& d);
  bool chooseSlot(const ConeImages& cone, const FrameInput& f, double distanceMetres, int& slot) const;
  void recomputeConeCoverage(ProbeState& p, int cone) const;
  void newProbe();

  SchedulerParams mParams;
  bool mParamsOk = true;
  ProbeGrid mGrid;
  std::vector<ProbeState> mProbes;
  bool mHasLastFrame = false;
  double mLastTimestamp = 0;
  int mLastProbe = -1;
  int mLastCone = -1;
  double mLastMeteredSeconds = 0;  // last known exposure, centre of bracket requests

  friend struct StateCodec;
};

}  // namespace lumicap
