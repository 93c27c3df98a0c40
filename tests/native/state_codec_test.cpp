// Serialisation of the whole scheduler state: round trip and rejection of bad bytes.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lumicap
