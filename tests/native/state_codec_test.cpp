// Serialisation of the whole scheduler state: round trip and rejection of bad bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "frame_helpers.h"
#include "lumicap/capture_scheduler.h"
#include "test_pattern.h"

namespace lumicap {
std::uint32_t stateCrc32ForTests(const std::uint8_t* data, std::size_t n);
namespace {

using testing::frameAt;

CaptureScheduler busyScheduler() {
  SchedulerParams p;
  p.firstBuildReadyCones = 2;
  CaptureScheduler s(p);
  testing::SplitMix64 rng(17);
  double t = 0;
  for (int i = 0; i < 600; ++i, t += 0.1) {
    const glm::dvec3 pos(rng.uniform(-3, 3), 1.5 + rng.uniform(-0.1, 0.1), rng.uniform(-3, 3));
    const glm::dvec3 dir = coneDirections()[static_cast<std::size_t>(rng.uniform(0, 54))];
    const bool known = i % 2 == 0;
    s.onFrame(frameAt(t, pos, dir + glm::dvec3(rng.uniform(-0.1, 0.1)), rng.uniform(-3, 3), known ? std::exp2(rng.uniform(-12, -4)) : 0.0,
                      known ? ExposureSource::Metadata : ExposureSource::Unknown, known));
    if (!s.pendingBuilds().empty() && i % 7 == 0) s.markBuilt(s.pendingBuilds().front());
  }
  return s;
}

TEST(StateCodec, Crc32MatchesTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(stateCrc32ForTests(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0xCBF43926u);
}

TEST(StateCodec, RoundTripGivesEqualBytesAndEqualFutureDecisions) {
  CaptureScheduler a = busyScheduler();
  ASSERT_GT(a.probeCount(), 3);
  const auto bytes = a.serialize();
  CaptureScheduler b;
  ASSERT_EQ(b.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(b.serialize(), bytes);
  EXPECT_EQ(b.probeCount(), a.probeCount());
  for (int p = 0; p < a.probeCount(); ++p) {
    EXPECT_EQ(b.stats(p).seenSolidAngleFraction, a.stats(p).seenSolidAngleFraction) << "derived coverage is rebuilt";
    EXPECT_EQ(b.readyMask(p), a.readyMask(p));
  }
  // Both continue identically.
  testing::SplitMix64 rng(4);
  for (int i = 0; i < 200; ++i) {
    const auto f = frameAt(100 + i * 0.2, {rng.uniform(-5, 5), 1.5, rng.uniform(-5, 5)}, coneDirections()[static_cast<std::size_t>(rng.uniform(0, 54))]);
    const auto da = a.onFrame(f), db = b.onFrame(f);
    ASSERT_EQ(da.keep, db.keep);
    ASSERT_EQ(da.slot, db.slot);
    ASSERT_EQ(da.probe, db.probe);
    ASSERT_EQ(da.buildNeeded, db.buildNeeded);
  }
  EXPECT_EQ(a.serialize(), b.serialize());
}

TEST(StateCodec, CorruptedTruncatedOrForeignBytesAreRejectedAndTheStateKept) {
  CaptureScheduler s = busyScheduler();
  const auto good = s.serialize();
  CaptureScheduler target;
  target.onFrame(frameAt(0, {0, 1, 0}, coneDirections()[0]));
  const auto before = target.serialize();
  auto rejects = [&](std::vector<std::uint8_t> bytes, const std::string& want) {
    const std::string error = target.deserialize(bytes.data(), bytes.size());
    EXPECT_EQ(error.rfind(want, 0), 0u) << "got: " << error;
    EXPECT_EQ(target.serialize(), before);
  };
  auto flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  rejects(flipped, "state checksum mismatch");
  rejects({good.begin(), good.end() - 1}, "state is truncated");
  rejects({good.begin(), good.begin() + 10}, "state is too short");
  auto magic = good;
  magic[0] = 'X';
  rejects(magic, "not a lumicap state");
  auto version = good;
  version[4] = 9;
  rejects(version, "unsupported state version 9");
  // Every truncation is rejected without a crash.
  for (std::size_t n = 0; n < good.size(); n += 97) EXPECT_NE(target.deserialize(good.data(), n), "");
}


// A genuine version-1 state, written by the version-1 encoder (commit 5953f02) from: Z = 3,
// N = 1; three Unknown frames (ids 1-3) in cone 4 at t = 0, 1, 2 s; markBuilt(0); then
// cone 7: id 4 Metadata 1/100 s at t = 3 and id 5 Requested 1/400 s at t = 4.
const char* const kVersion1State =
    "4c4d4353010000004a030000000000000000000000000040000000000000e03fe0f09c762f1bd43f03000000000000000000e03f0100000004000000"
    "000000000000004001000000000000104000000000070000007b14ae47e17a843f010000000000000000000000000000000001000000000000000000"
    "0000000000000000f83f0101000000100000000000000080000000000000000000000000001040000000000301000000000000000000000000000000"
    "0000000000000000000000000000f83f0000000000000000cd3b7f669ea0e63f0000000000000000cc3b7f669ea0e6bf0000000000000000a3e8a83c"
    "db008040a3e8a83cdb00804000000000000074400000000000006e4080020000e0010000000000000000000000000000000000000002000000000000"
    "00000000000000f03f0000000000000000000000000000f83f000000000000000009af6d06ae83e63fd94e45186012b2bf08af6d06ae83e6bfda4e45"
    "186012b23fa3e8a83cdb008040a3e8a83cdb00804000000000000074400000000000006e4080020000e0010000000000000000000000000000000000"
    "0000030000000000000000000000000000400000000000000000000000000000f83f0000000000000000c33cddeb262de63f522d7a4443fbc1bfc23c"
    "ddeb262de6bf532d7a4443fbc13fa3e8a83cdb008040a3e8a83cdb00804000000000000074400000000000006e4080020000e0010000000000000000"
    "0000000000000000000000000002040000000000000000000000000008400000000000000000000000000000f83f00000000000000000f0d5fb811a8"
    "e53fbcd739b66f3acabf0f0d5fb811a8e5bfbcd739b66f3acabfa3e8a83cdb008040a3e8a83cdb00804000000000000074400000000000006e408002"
    "0000e00100007b14ae47e17a843f000000000000000001050000000000000000000000000010400000000000000000000000000000f83f0000000000"
    "0000000f0d5fb811a8e53fbcd739b66f3acabf0f0d5fb811a8e5bfbcd739b66f3acabfa3e8a83cdb008040a3e8a83cdb008040000000000000744000"
    "00000000006e4080020000e00100007b14ae47e17a643f00000000000000000200000000000000000000000000000000000000000000000000000000"
    "000000000000000000000000000000000000d7514a2f";

std::vector<std::uint8_t> fromHex(const char* hex) {
  std::vector<std::uint8_t> out;
  for (const char* p = hex; p[0] && p[1]; p += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(std::string(p, 2), nullptr, 16)));
  return out;
}

TEST(StateCodec, Version1StatesStillDecode) {
  const auto v1 = fromHex(kVersion1State);
  ASSERT_EQ(v1.size(), 862u);
  ASSERT_EQ(v1[4], 1) << "the fixture is version 1";
  CaptureScheduler s;
  ASSERT_EQ(s.deserialize(v1.data(), v1.size()), "");
  ASSERT_EQ(s.probeCount(), 1);
  const auto& cones = s.probe(0).cones;
  ASSERT_EQ(cones[4].images.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cones[4].images[static_cast<std::size_t>(i)].imageId, i + 1);
    EXPECT_EQ(cones[4].images[static_cast<std::size_t>(i)].exposure.source, ExposureSource::Unknown);
  }
  ASSERT_EQ(cones[7].images.size(), 2u);
  EXPECT_EQ(cones[7].images[0].exposure.source, ExposureSource::Metadata);
  EXPECT_DOUBLE_EQ(cones[7].images[0].exposure.seconds, 1.0 / 100);
  EXPECT_EQ(cones[7].images[1].exposure.source, ExposureSource::Requested);
  EXPECT_DOUBLE_EQ(cones[7].images[1].exposure.seconds, 1.0 / 400);
  EXPECT_TRUE(s.stats(0).built);
  EXPECT_EQ(s.stats(0).buildCount, 1);
  // Decoded as the version-1 scheduler behaved: every kept image within the radius
  // (distance 0), far frames dropped, a full Unknown cone never refreshed.
  EXPECT_FALSE(s.params().farFieldFrames);
  EXPECT_EQ(s.params().refreshSeconds, std::numeric_limits<double>::infinity());
  for (const auto& cone : cones)
    for (const auto& img : cone.images) EXPECT_EQ(img.distanceMetres, 0.0);
  // A first build only at N ready cones (no time rule then), first kept times unknown.
  EXPECT_EQ(s.params().firstBuildSeconds, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(s.probe(0).firstKeptSeconds));
  // Re-encoded as version 3: 17 more parameter bytes (flag, refresh, first-build time),
  // 8 per probe (first kept time) and 8 per image (distance); it decodes to the same state.
  const auto v3 = s.serialize();
  ASSERT_EQ(v3.size(), v1.size() + 17 + 1 * 8 + 5 * 8);
  EXPECT_EQ(v3[4], 3);
  CaptureScheduler again;
  ASSERT_EQ(again.deserialize(v3.data(), v3.size()), "");
  EXPECT_EQ(again.serialize(), v3);
  // Version 2 has version 1's layout: the same bytes labelled 2 decode alike.
  auto v2 = v1;
  v2[4] = 2;
  CaptureScheduler fromV2;
  ASSERT_EQ(fromV2.deserialize(v2.data(), v2.size()), "");
  EXPECT_EQ(fromV2.serialize(), v3);
}

// Rewrites the checksum after a deliberate edit of the payload.
void resign(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t crc = stateCrc32ForTests(bytes.data() + 16, bytes.size() - 20);
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
}

TEST(StateCodec, FarImageDistancesAndTheNewParametersSurviveARoundTrip) {
  for (const bool farField : {true, false}) {
    SchedulerParams p;
    p.farFieldFrames = farField;
    p.refreshSeconds = 7.5;
    p.firstBuildSeconds = 2.5;
    CaptureScheduler a(p);
    testing::SplitMix64 rng(23);
    for (int i = 0; i < 300; ++i) {
      const glm::dvec3 pos(rng.uniform(-1, 1), 1.5, rng.uniform(-1, 1));  // mostly far from probe 0's centre
      a.onFrame(frameAt(i * 0.6, pos, coneDirections()[static_cast<std::size_t>(rng.uniform(0, 8))]));
    }
    const auto bytes = a.serialize();
    EXPECT_EQ(bytes[4], 3);
    CaptureScheduler b;
    ASSERT_EQ(b.deserialize(bytes.data(), bytes.size()), "");
    EXPECT_EQ(b.serialize(), bytes);
    EXPECT_EQ(b.params().farFieldFrames, farField);
    EXPECT_EQ(b.params().refreshSeconds, 7.5);
    EXPECT_EQ(b.params().firstBuildSeconds, 2.5);
    int farImages = 0;
    for (int q = 0; q < a.probeCount(); ++q) {
      const double ta = a.probe(q).firstKeptSeconds, tb = b.probe(q).firstKeptSeconds;
      EXPECT_TRUE(ta == tb || (std::isnan(ta) && std::isnan(tb))) << "probe " << q << ": " << ta << " vs " << tb;
      const auto pa = a.buildPlan(q), pb = b.buildPlan(q);
      ASSERT_EQ(pa.size(), pb.size());
      for (std::size_t i = 0; i < pa.size(); ++i) {
        EXPECT_EQ(pb[i].image.imageId, pa[i].image.imageId);
        EXPECT_EQ(pb[i].image.distanceMetres, pa[i].image.distanceMetres);
        farImages += pa[i].image.distanceMetres > p.grid.captureRadiusMetres;
      }
    }
    if (farField) {
      EXPECT_GT(farImages, 10);
    } else {
      EXPECT_EQ(farImages, 0);
    }
    // Both continue identically, far frames and refreshes included (Unknown frames, 0.6 s apart).
    for (int i = 0; i < 300; ++i) {
      const glm::dvec3 pos(rng.uniform(-1, 1), 1.5, rng.uniform(-1, 1));
      const auto f = frameAt(200 + i * 0.6, pos, coneDirections()[static_cast<std::size_t>(rng.uniform(0, 8))]);
      const auto da = a.onFrame(f), db = b.onFrame(f);
      ASSERT_EQ(da.keep, db.keep);
      ASSERT_EQ(da.slot, db.slot);
      ASSERT_EQ(da.replacedImageId, db.replacedImageId);
      ASSERT_EQ(da.buildNeeded, db.buildNeeded);
    }
    EXPECT_EQ(a.serialize(), b.serialize());
  }
}

TEST(StateCodec, TheFirstKeptTimeSurvivesARoundTripAndStillDecidesTheFirstBuild) {
  // One ready cone since 1.2 s, first image kept at 0.5 s: not due yet when saved at 2 s.
  CaptureScheduler a;
  for (double t : {0.5, 1.1, 1.7, 2.0}) a.onFrame(frameAt(t, {0, 1.5, 0}, coneDirections()[4]));
  // A second probe that kept nothing yet (a frame between cones), and a third whose
  // images were forgotten before any build: no first kept time (NaN).
  const glm::dvec3 between = glm::normalize(coneDirections()[4] + coneDirections()[5] + 0.9 * (coneDirections()[1] - coneDirections()[4]));
  ASSERT_EQ(a.onFrame(frameAt(2.1, {2.1, 1.5, 0}, between)).cone, -1);
  ASSERT_TRUE(a.onFrame(frameAt(2.2, {0, 1.5, 2.1}, coneDirections()[9])).keep);
  a.forgetImages(2);
  ASSERT_EQ(a.probeCount(), 3);
  ASSERT_TRUE(a.pendingBuilds().empty());
  ASSERT_EQ(a.probe(0).firstKeptSeconds, 0.5);
  const auto bytes = a.serialize();
  CaptureScheduler b;
  ASSERT_EQ(b.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(b.serialize(), bytes);
  EXPECT_EQ(b.params().firstBuildSeconds, 4.0);
  EXPECT_EQ(b.probe(0).firstKeptSeconds, 0.5);
  EXPECT_TRUE(std::isnan(b.probe(1).firstKeptSeconds));
  EXPECT_TRUE(std::isnan(b.probe(2).firstKeptSeconds));
  // 4 s after the first kept image, in probe 0: both due, by the time rule (1 ready cone).
  for (CaptureScheduler* s : {&a, &b}) {
    EXPECT_FALSE(s->onFrame(frameAt(4.4, {0, 1.5, 0}, coneDirections()[4])).buildNeeded);
    EXPECT_TRUE(s->onFrame(frameAt(4.5, {0, 1.5, 0}, coneDirections()[4])).buildNeeded);
    EXPECT_EQ(s->pendingBuilds(), std::vector<int>{0});
  }
  EXPECT_EQ(a.serialize(), b.serialize());
}

TEST(StateCodec, InvalidDistancesOrNewParametersAreRejected) {
  CaptureScheduler a;
  a.onFrame(frameAt(2.5, {0, 1.5, 0}, coneDirections()[53]));  // one image, in the last cone
  const auto good = a.serialize();
  CaptureScheduler target;
  // Layout: header 16 bytes, then 52 bytes of the original parameters, the far-field flag
  // at 68, refreshSeconds at 69 and firstBuildSeconds at 77; 46 bytes of last-frame and
  // grid header, the probe's 45 bytes up to its last frame time (at 168), its first kept
  // time at 176; the one image's distance is the payload's last 8 bytes.
  ASSERT_EQ(good[68], 1);
  auto f64At = [&](std::size_t at) {
    double v = 0;
    std::memcpy(&v, good.data() + at, 8);
    return v;
  };
  ASSERT_EQ(f64At(69), 10.0);
  ASSERT_EQ(f64At(77), 4.0);
  ASSERT_EQ(f64At(168), 2.5) << "last frame time";
  ASSERT_EQ(f64At(176), 2.5) << "first kept time";
  const std::size_t distanceAt = good.size() - 4 - 8;
  auto rejects = [&](std::size_t at, const void* value, std::size_t n, const std::string& want) {
    auto bytes = good;
    std::memcpy(bytes.data() + at, value, n);
    resign(bytes);
    EXPECT_EQ(target.deserialize(bytes.data(), bytes.size()), want);
  };
  const std::uint8_t two = 2;
  rejects(68, &two, 1, "state has invalid parameters: far-field flag must be 0 or 1");
  const double minusOne = -1.0, nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  rejects(69, &minusOne, 8, "state has invalid parameters: unknown-exposure refresh must be >= 0 seconds (infinity: never)");
  rejects(77, &minusOne, 8, "state has invalid parameters: first-build time must be >= 0 seconds (infinity: N ready cones only)");
  rejects(77, &nan, 8, "state has invalid parameters: first-build time must be >= 0 seconds (infinity: N ready cones only)");
  rejects(176, &inf, 8, "state has an invalid first kept time");
  const double minusInf = -inf;
  rejects(176, &minusInf, 8, "state has an invalid first kept time");
  rejects(distanceAt, &minusOne, 8, "state has an invalid image distance");
  rejects(distanceAt, &nan, 8, "state has an invalid image distance");
  rejects(distanceAt, &inf, 8, "state has an invalid image distance");
  // The edit itself is sound: a plausible distance decodes.
  auto bytes = good;
  const double metres = 0.75;
  std::memcpy(bytes.data() + distanceAt, &metres, 8);
  resign(bytes);
  ASSERT_EQ(target.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(target.probe(0).cones[53].images[0].distanceMetres, 0.75);
  // So are an infinite first-build time (the N-only rule) and a NaN first kept time.
  bytes = good;
  std::memcpy(bytes.data() + 77, &inf, 8);
  std::memcpy(bytes.data() + 176, &nan, 8);
  resign(bytes);
  ASSERT_EQ(target.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(target.params().firstBuildSeconds, inf);
  EXPECT_TRUE(std::isnan(target.probe(0).firstKeptSeconds));
}

TEST(StateCodec, EstimatedExposuresSurviveARoundTripAndAreRefusedInAVersion1State) {
  CaptureScheduler a;
  const auto f = frameAt(0, {0, 1.5, 0}, coneDirections()[5]);
  const auto g = frameAt(1, {0, 1.5, 0}, coneDirections()[5], 0, std::exp(0.7), ExposureSource::Estimated);
  ASSERT_TRUE(a.onFrame(f).keep);
  ASSERT_TRUE(a.onFrame(g).keep);
  ASSERT_EQ(a.setEstimatedExposures({{f.imageId, -2.25}}), 1);
  const auto bytes = a.serialize();
  EXPECT_EQ(bytes[4], 3);
  CaptureScheduler b;
  ASSERT_EQ(b.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(b.serialize(), bytes);
  const auto& imgs = b.probe(0).cones[5].images;
  ASSERT_EQ(imgs.size(), 2u);
  for (const auto& img : imgs) EXPECT_EQ(img.exposure.source, ExposureSource::Estimated);
  EXPECT_DOUBLE_EQ(imgs[0].exposure.seconds, std::exp(-2.25));
  EXPECT_DOUBLE_EQ(imgs[1].exposure.seconds, std::exp(0.7));
  // Source 3 did not exist in version 1: the version-1 fixture with image 4's source
  // (Metadata, at byte 682: 16 header + 143 before the cones + 5 count bytes + 4 images
  // of 129 bytes, its last byte) turned into 3 is refused as version 1, read as version 2.
  auto estimatedV1 = fromHex(kVersion1State);
  ASSERT_EQ(estimatedV1[682], 1);
  ASSERT_EQ(estimatedV1[682 + 129], 2) << "image 5, Requested";
  estimatedV1[682] = 3;
  resign(estimatedV1);
  EXPECT_EQ(b.deserialize(estimatedV1.data(), estimatedV1.size()), "state has an unknown exposure source");
  auto estimatedV2 = estimatedV1;
  estimatedV2[4] = 2;
  CaptureScheduler c;
  ASSERT_EQ(c.deserialize(estimatedV2.data(), estimatedV2.size()), "");
  EXPECT_EQ(c.probe(0).cones[7].images[0].exposure.source, ExposureSource::Estimated);
  auto v0 = bytes;
  v0[4] = 0;
  EXPECT_EQ(b.deserialize(v0.data(), v0.size()), "unsupported state version 0");
}

}  // namespace
}  // namespace lumicap
