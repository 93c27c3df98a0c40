// Serialisation of the whole scheduler state: round trip and rejection of bad bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
  // Re-encoded as version 2: same payload and checksum, new version number.
  const auto v2 = s.serialize();
  ASSERT_EQ(v2.size(), v1.size());
  EXPECT_EQ(v2[4], 2);
  EXPECT_TRUE(std::equal(v1.begin() + 8, v1.end(), v2.begin() + 8));
}

TEST(StateCodec, EstimatedExposuresSurviveARoundTripAndAreRefusedInAVersion1State) {
  CaptureScheduler a;
  const auto f = frameAt(0, {0, 1.5, 0}, coneDirections()[5]);
  const auto g = frameAt(1, {0, 1.5, 0}, coneDirections()[5], 0, std::exp(0.7), ExposureSource::Estimated);
  ASSERT_TRUE(a.onFrame(f).keep);
  ASSERT_TRUE(a.onFrame(g).keep);
  ASSERT_EQ(a.setEstimatedExposures({{f.imageId, -2.25}}), 1);
  const auto bytes = a.serialize();
  EXPECT_EQ(bytes[4], 2);
  CaptureScheduler b;
  ASSERT_EQ(b.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(b.serialize(), bytes);
  const auto& imgs = b.probe(0).cones[5].images;
  ASSERT_EQ(imgs.size(), 2u);
  for (const auto& img : imgs) EXPECT_EQ(img.exposure.source, ExposureSource::Estimated);
  EXPECT_DOUBLE_EQ(imgs[0].exposure.seconds, std::exp(-2.25));
  EXPECT_DOUBLE_EQ(imgs[1].exposure.seconds, std::exp(0.7));
  // The same bytes labelled version 1 (the checksum covers the payload only): source 3
  // did not exist then.
  auto asV1 = bytes;
  asV1[4] = 1;
  EXPECT_EQ(b.deserialize(asV1.data(), asV1.size()), "state has an unknown exposure source");
  auto v0 = bytes;
  v0[4] = 0;
  EXPECT_EQ(b.deserialize(v0.data(), v0.size()), "unsupported state version 0");
}

}  // namespace
}  // namespace lumicap
