// Serialised scheduler state, format version 3 (all little-endian):
//   "LMCS" | u32 version | u64 payload size | payload | u32 CRC-32 of the payload
// payload: params, the last-frame memory, the grid (anchor, origin), then per probe:
//   cell i, k (i32), centre (3 f64), flags, build count, ready/changed masks (u64),
//   last frame time, first kept time, and for each of the 54 cones its kept images.
// Derived state (coverage bits) is recomputed on load, not stored.
// Versions: 1 had exposure sources 0..2; 2 (same layout) adds 3 = Estimated; 3 adds
// the params farFieldFrames (u8), refreshSeconds and firstBuildSeconds (f64) after
// bracketStopsEv, each probe's firstKeptSeconds (f64, NaN: none yet) after its last
// frame time, and each kept image's distanceMetres (f64) after its exposure source.
// Versions 1 and 2 still decode, as the scheduler that wrote them behaved: every kept
// image was within the radius (read as distance 0), far frames dropped (farFieldFrames
// false), a full cone of Unknown images never refreshed (refreshSeconds infinity), a
// first build only at N ready cones (firstBuildSeconds infinity; first kept times
// unknown, NaN). Older readers refuse newer versions by their number instead of
// misreading them.
#include <cmath>
#include <cstring>
#include <limits>

#include "lumicap/capture_scheduler.h"

namespace lumicap {
namespace {

constexpr std::uint32_t kStateVersion = 3;
constexpr std::uint32_t kOldestStateVersion = 1;
constexpr char kMagic[4] = {'L', 'M', 'C', 'S'};

// CRC-32 (IEEE 802.3, zlib's polynomial 0xEDB88320), table-driven.
std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  std::vector<std::uint8_t> bytes;
  template <typename T>
  void put(T v) {
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &v, sizeof(T));  // wasm32 and x86-64 are little-endian
  }
};

class Reader {
 public:
  Reader(const std::uint8_t* d, std::size_t n) : mData(d), mSize(n) {}
  template <typename T>
  bool get(T& v) {
    if (mSize - mPos < sizeof(T)) return false;
    std::memcpy(&v, mData + mPos, sizeof(T));
    mPos += sizeof(T);
    return true;
  }
  bool done() const { return mPos == mSize; }

 private:
  const std::uint8_t* mData;
  std::size_t mSize, mPos = 0;
};

}  // namespace

std::uint32_t stateCrc32ForTests(const std::uint8_t* data, std::size_t n) { return crc32(data, n); }

struct StateCodec {
  static void writePayload(const CaptureScheduler& s, Writer& w) {
    const SchedulerParams& p = s.mParams;
    w.put(p.grid.spacingMetres);
    w.put(p.grid.captureRadiusMetres);
    w.put(p.reachAngleRadians);
    w.put(static_cast<std::int32_t>(p.imagesPerCone));
    w.put(p.minIntervalSeconds);
    w.put(static_cast<std::int32_t>(p.firstBuildReadyCones));
    w.put(static_cast<std::int32_t>(p.rebuildNewReadyCones));
    w.put(p.bracketStopsEv);
    w.put(static_cast<std::uint8_t>(p.farFieldFrames));
    w.put(p.refreshSeconds);
    w.put(p.firstBuildSeconds);
    w.put(static_cast<std::uint8_t>(s.mHasLastFrame));
    w.put(s.mLastTimestamp);
    w.put(static_cast<std::int32_t>(s.mLastProbe));
    w.put(static_cast<std::int32_t>(s.mLastCone));
    w.put(s.mLastMeteredSeconds);
    w.put(static_cast<std::uint8_t>(s.mGrid.anchored()));
    w.put(s.mGrid.origin().x);
    w.put(s.mGrid.origin().z);
    w.put(static_cast<std::uint32_t>(s.mProbes.size()));
    for (std::size_t i = 0; i < s.mProbes.size(); ++i) {
      const ProbeSite& site = s.mGrid.site(static_cast<int>(i));
      const ProbeState& pr = s.mProbes[i];
      w.put(site.cell.i);
      w.put(site.cell.k);
      w.put(site.centre.y);
      w.put(static_cast<std::uint8_t>((pr.built ? 1 : 0) | (pr.needsBuild ? 2 : 0)));
      w.put(static_cast<std::int32_t>(pr.buildCount));
      w.put(pr.readyAtLastBuild);
      w.put(pr.changedSinceBuild);
      w.put(pr.lastFrameSeconds);
      w.put(pr.firstKeptSeconds);
      for (const auto& cone : pr.cones) {
        w.put(static_cast<std::uint8_t>(cone.images.size()));
        for (const auto& img : cone.images) {
          w.put(img.imageId);
          w.put(img.timestampSeconds);
          const auto& pos = img.worldFromCamera.position;
          const auto& q = img.worldFromCamera.orientation;
          for (double v : {pos.x, pos.y, pos.z, q.w, q.x, q.y, q.z}) w.put(v);
          const auto& k = img.intrinsics;
          for (double v : {k.fx, k.fy, k.cx, k.cy}) w.put(v);
          w.put(static_cast<std::int32_t>(k.width));
          w.put(static_cast<std::int32_t>(k.height));
          w.put(img.exposure.seconds);
          w.put(img.exposure.iso);
          w.put(static_cast<std::uint8_t>(img.exposure.source));
          w.put(img.distanceMetres);
        }
      }
    }
  }

  // Parses into fresh objects; the caller swaps them in only on success.
  static std::string readPayload(Reader& r, std::uint32_t version, CaptureScheduler& out) {
    const std::uint8_t maxSource = version >= 2 ? 3 : 2;
    SchedulerParams p;
    std::int32_t z = 0, n = 0, m = 0;
    if (!(r.get(p.grid.spacingMetres) && r.get(p.grid.captureRadiusMetres) && r.get(p.reachAngleRadians) && r.get(z) &&
          r.get(p.minIntervalSeconds) && r.get(n) && r.get(m) && r.get(p.bracketStopsEv)))
      return "state is truncated (parameters)";
    if (version >= 3) {
      std::uint8_t far = 0;
      if (!(r.get(far) && r.get(p.refreshSeconds) && r.get(p.firstBuildSeconds))) return "state is truncated (parameters)";
      if (far > 1) return "state has invalid parameters: far-field flag must be 0 or 1";
      p.farFieldFrames = far != 0;
    } else {
      p.farFieldFrames = false;
      p.refreshSeconds = std::numeric_limits<double>::infinity();
      p.firstBuildSeconds = std::numeric_limits<double>::infinity();
    }
    p.imagesPerCone = z;
    p.firstBuildReadyCones = n;
    p.rebuildNewReadyCones = m;
    if (auto e = CaptureScheduler::validate(p); !e.empty()) return "state has invalid parameters: " + e;
    CaptureScheduler s(p);
    std::uint8_t hasLast = 0, anchored = 0;
    std::int32_t lastProbe = 0, lastCone = 0;
    double ox = 0, oz = 0;
    std::uint32_t probeCount = 0;
    if (!(r.get(hasLast) && r.get(s.mLastTimestamp) && r.get(lastProbe) && r.get(lastCone) && r.get(s.mLastMeteredSeconds) &&
          r.get(anchored) && r.get(ox) && r.get(oz) && r.get(probeCount)))
      return "state is truncated (header)";
    s.mHasLastFrame = hasLast != 0;
    s.mLastProbe = lastProbe;
    s.mLastCone = lastCone;
    if (probeCount > 10'000'000u) return "state declares an implausible probe count";
    if (lastProbe < -1 || lastProbe >= static_cast<std::int64_t>(probeCount) || lastCone < -1 || lastCone >= kConeCount)
      return "state has an out-of-range last probe or cone";
    std::vector<ProbeSite> sites;
    for (std::uint32_t i = 0; i < probeCount; ++i) {
      ProbeSite site;
      std::uint8_t flags = 0;
      std::int32_t builds = 0;
      s.newProbe();
      ProbeState& pr = s.mProbes.back();
      if (!(r.get(site.cell.i) && r.get(site.cell.k) && r.get(site.centre.y) && r.get(flags) && r.get(builds) &&
            r.get(pr.readyAtLastBuild) && r.get(pr.changedSinceBuild) && r.get(pr.lastFrameSeconds)))
        return "state is truncated (probe)";
      if (version >= 3 && !r.get(pr.firstKeptSeconds)) return "state is truncated (probe)";
      if (std::isinf(pr.firstKeptSeconds)) return "state has an invalid first kept time";
      site.centre.x = ox + site.cell.i * p.grid.spacingMetres;
      site.centre.z = oz + site.cell.k * p.grid.spacingMetres;
      pr.built = flags & 1;
      pr.needsBuild = flags & 2;
      pr.buildCount = builds;
      for (int c = 0; c < kConeCount; ++c) {
        std::uint8_t count = 0;
        if (!r.get(count)) return "state is truncated (cone)";
        if (count > p.imagesPerCone) return "state has a cone with more images than Z";
        for (int k = 0; k < count; ++k) {
          KeptImage img;
          double v[7];
          std::int32_t width = 0, height = 0;
          std::uint8_t source = 0;
          bool ok = r.get(img.imageId) && r.get(img.timestampSeconds);
          for (double& x : v) ok = ok && r.get(x);
          ok = ok && r.get(img.intrinsics.fx) && r.get(img.intrinsics.fy) && r.get(img.intrinsics.cx) && r.get(img.intrinsics.cy) &&
               r.get(width) && r.get(height) && r.get(img.exposure.seconds) && r.get(img.exposure.iso) && r.get(source);
          if (ok && version >= 3) ok = r.get(img.distanceMetres);
          if (!ok) return "state is truncated (image)";
          if (source > maxSource) return "state has an unknown exposure source";
          if (!(img.distanceMetres >= 0.0) || !std::isfinite(img.distanceMetres)) return "state has an invalid image distance";
          img.worldFromCamera.position = {v[0], v[1], v[2]};
          img.worldFromCamera.orientation = glm::dquat(v[3], v[4], v[5], v[6]);
          img.intrinsics.width = width;
          img.intrinsics.height = height;
          img.exposure.source = static_cast<ExposureSource>(source);
          for (double x : v)
            if (!std::isfinite(x)) return "state has a non-finite pose";
          pr.cones[static_cast<std::size_t>(c)].images.push_back(img);
        }
        s.recomputeConeCoverage(pr, c);
      }
      sites.push_back(site);
    }
    if (!r.done()) return "state has trailing bytes";
    s.mGrid.restore(anchored != 0, {ox, 0.0, oz}, std::move(sites));
    out = std::move(s);
    return {};
  }
};

std::vector<std::uint8_t> CaptureScheduler::serialize() const {
  Writer payload;
  StateCodec::writePayload(*this, payload);
  Writer w;
  for (char c : kMagic) w.put(static_cast<std::uint8_t>(c));
  w.put(kStateVersion);
  w.put(static_cast<std::uint64_t>(payload.bytes.size()));
  w.bytes.insert(w.bytes.end(), payload.bytes.begin(), payload.bytes.end());
  w.put(crc32(payload.bytes.data(), payload.bytes.size()));
  return w.bytes;
}

std::string CaptureScheduler::deserialize(const std::uint8_t* bytes, std::size_t size) {
  constexpr std::size_t kHeader = 4 + 4 + 8, kTrailer = 4;
  if (bytes == nullptr || size < kHeader + kTrailer) return "state is too short to be a lumicap state";
  if (std::memcmp(bytes, kMagic, 4) != 0) return "not a lumicap state (bad magic)";
  std::uint32_t version = 0;
  std::uint64_t payloadSize = 0;
  std::memcpy(&version, bytes + 4, 4);
  std::memcpy(&payloadSize, bytes + 8, 8);
  if (version < kOldestStateVersion || version > kStateVersion) return "unsupported state version " + std::to_string(version);
  if (payloadSize != size - kHeader - kTrailer) return "state is truncated or has the wrong length";
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes + kHeader + payloadSize, 4);
  if (crc32(bytes + kHeader, payloadSize) != stored) return "state checksum mismatch (corrupted)";
  Reader r(bytes + kHeader, payloadSize);
  CaptureScheduler fresh;
  std::string error = StateCodec::readPayload(r, version, fresh);
  if (!error.empty()) return error;
  *this = std::move(fresh);
  return {};
}

}  // namespace lumicap
