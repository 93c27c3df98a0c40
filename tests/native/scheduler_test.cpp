// Capture scheduling (thesis 3.3.4, 4.3, 4.5, figure 4.4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "frame_helpers.h"
#include "lumicap/capture_scheduler.h"

namespace lumicap {
namespace {

using testing::frameAt;
const glm::dvec3 kHere(0, 1.5, 0);

// A view direction exactly on cone c.
glm::dvec3 coneDir(int c) { return coneDirections()[static_cast<std::size_t>(c)]; }

TEST(Scheduler, UnknownExposureKeepsDistinctFramesAtLeastTheMinimumIntervalApart) {
  CaptureScheduler s;  // Z = 3, interval 0.5 s
  auto d = s.onFrame(frameAt(0.0, kHere, coneDir(4)));
  EXPECT_TRUE(d.probeCreated);
  EXPECT_EQ(d.cone, 4);
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 0);
  EXPECT_FALSE(s.onFrame(frameAt(0.2, kHere, coneDir(4))).keep) << "0.2 s after a kept frame";
  EXPECT_EQ(s.onFrame(frameAt(0.5, kHere, coneDir(4))).slot, 1);
  d = s.onFrame(frameAt(1.0, kHere, coneDir(4)));
  EXPECT_EQ(d.slot, 2);
  EXPECT_TRUE(d.coneBecameReady);
  EXPECT_TRUE(s.coneReady(0, 4));
  d = s.onFrame(frameAt(5.0, kHere, coneDir(4)));
  EXPECT_FALSE(d.keep) << "a ready cone with unknown exposures keeps what it has";
  EXPECT_EQ(d.cone, 4);
}

TEST(Scheduler, KnownExposureKeepsTheWidestLogExposureSpan) {
  CaptureScheduler s;
  const auto meta = ExposureSource::Metadata;
  for (double e : {1.0 / 100, 1.0 / 200, 1.0 / 400}) ASSERT_TRUE(s.onFrame(frameAt(0.1, kHere, coneDir(7), 0, e, meta)).keep);
  EXPECT_TRUE(s.coneReady(0, 7));
  // Same exposure again shortly after: a near-duplicate of slot 0, not kept.
  EXPECT_FALSE(s.onFrame(frameAt(0.2, kHere, coneDir(7), 0, 1.0 / 100, meta)).keep);
  // 1/25 s widens the span from 2 to 4 stops. Replacing 1/200 keeps the largest
  // smallest gap (2 stops, vs 1 for replacing 1/100): slot 1.
  auto d = s.onFrame(frameAt(1.0, kHere, coneDir(7), 0, 1.0 / 25, meta));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 1);
  EXPECT_NE(d.replacedImageId, -1);
  EXPECT_FALSE(d.coneBecameReady) << "it was ready already";
  // Now {1/100, 1/25, 1/400}: 1/200 neither widens the span nor enlarges the smallest gap.
  EXPECT_FALSE(s.onFrame(frameAt(2.0, kHere, coneDir(7), 0, 1.0 / 200, meta)).keep);
  // 1/1600 widens it to 6 stops.
  EXPECT_TRUE(s.onFrame(frameAt(3.0, kHere, coneDir(7), 0, 1.0 / 1600, meta)).keep);
  double lo = 1, hi = 0;
  for (const auto& img : s.probe(0).cones[7].images) lo = std::min(lo, img.exposure.seconds), hi = std::max(hi, img.exposure.seconds);
  EXPECT_DOUBLE_EQ(std::log2(hi / lo), 6.0);
}

TEST(Scheduler, KnownExposureReplacesAnUnknownOneFirst) {
  CaptureScheduler s;
  for (double t : {0.0, 1.0, 2.0}) s.onFrame(frameAt(t, kHere, coneDir(0)));
  const auto d = s.onFrame(frameAt(3.0, kHere, coneDir(0), 0, 1.0 / 60, ExposureSource::Metadata));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 0);
}

TEST(Scheduler, BracketRequestedOnlyWhenEnteringANonReadyConeAndTheSourceCanSetExposure) {
  CaptureScheduler s;
  const auto meta = ExposureSource::Metadata, req = ExposureSource::Requested;
  // Cannot set exposure: never a request.
  EXPECT_FALSE(s.onFrame(frameAt(0.0, kHere, coneDir(10), 0, 1.0 / 120, meta, false)).requestBracket);
  // Can: entering cone 11 asks for EV -2/0/+2 around the metered 1/120 s.
  auto d = s.onFrame(frameAt(0.1, kHere, coneDir(11), 0, 1.0 / 120, meta, true));
  ASSERT_TRUE(d.requestBracket);
  EXPECT_DOUBLE_EQ(d.bracketSeconds[0], 1.0 / 480);
  EXPECT_DOUBLE_EQ(d.bracketSeconds[1], 1.0 / 120);
  EXPECT_DOUBLE_EQ(d.bracketSeconds[2], 1.0 / 30);
  // Staying in the cone (the bracket's own frames): no new request.
  const auto bracket = d.bracketSeconds;
  for (int i = 0; i < 3; ++i) {
    d = s.onFrame(frameAt(0.15 + 0.03 * i, kHere, coneDir(11), 0, bracket[static_cast<std::size_t>(i)], req, true));
    EXPECT_FALSE(d.requestBracket);
  }
  EXPECT_TRUE(s.coneReady(0, 11));
  // Leaving and re-entering a ready cone: no request; entering another: request.
  EXPECT_TRUE(s.onFrame(frameAt(0.5, kHere, coneDir(12), 0, 1.0 / 120, meta, true)).requestBracket);
  EXPECT_FALSE(s.onFrame(frameAt(0.6, kHere, coneDir(11), 0, 1.0 / 120, meta, true)).requestBracket);
  // Unknown metered exposure and nothing known before: no centre, no request.
  CaptureScheduler blind;
  EXPECT_FALSE(blind.onFrame(frameAt(0.0, kHere, coneDir(3), 0, 0, ExposureSource::Unknown, true)).requestBracket);
}

void fillCone(CaptureScheduler& s, double& t, int cone) {
  for (int i = 0; i < 3; ++i, t += 0.6) s.onFrame(frameAt(t, kHere, coneDir(cone)));
}

TEST(Scheduler, EstimatedExposureKeepsTheWidestSpanOfDistinctViews) {
  CaptureScheduler s;  // Z = 3, interval 0.5 s
  const auto est = ExposureSource::Estimated;
  ASSERT_TRUE(s.onFrame(frameAt(0.0, kHere, coneDir(7), 0, 1.0 / 100, est)).keep);
  // 0.2 s later, 2 stops darker (auto-exposure turning to a window): kept, as a measured
  // frame would be; 0.07 stops off (within an estimate's noise margin): not kept.
  EXPECT_EQ(s.onFrame(frameAt(0.2, kHere, coneDir(7), 0, 1.0 / 400, est)).slot, 1);
  EXPECT_FALSE(s.onFrame(frameAt(0.3, kHere, coneDir(7), 0, 1.0 / 105, est)).keep) << "same moment, same exposure within 0.1 stops";
  CaptureScheduler measured;
  measured.onFrame(frameAt(0.0, kHere, coneDir(7), 0, 1.0 / 100, ExposureSource::Metadata));
  EXPECT_TRUE(measured.onFrame(frameAt(0.2, kHere, coneDir(7), 0, 1.0 / 400, ExposureSource::Metadata)).keep);
  EXPECT_EQ(s.onFrame(frameAt(0.8, kHere, coneDir(7), 0, 1.0 / 200, est)).slot, 2);
  EXPECT_TRUE(s.coneReady(0, 7));
  // Full {1/100, 1/400, 1/200}: 1/25 widens the span to 4 stops; replacing 1/200 keeps
  // the largest smallest gap, as for measured exposures.
  auto d = s.onFrame(frameAt(2.0, kHere, coneDir(7), 0, 1.0 / 25, est));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 2);
  EXPECT_FALSE(s.onFrame(frameAt(3.0, kHere, coneDir(7), 0, 1.0 / 200, est)).keep) << "no better spread";
  EXPECT_TRUE(s.onFrame(frameAt(4.0, kHere, coneDir(7), 0, 1.0 / 1600, est)).keep) << "6 stops";
  for (const auto& img : s.probe(0).cones[7].images) EXPECT_EQ(img.exposure.source, est);
}

TEST(Scheduler, EstimatedReplacesUnknownFirstAndNeverAMeasuredImage) {
  const auto est = ExposureSource::Estimated, meta = ExposureSource::Metadata;
  CaptureScheduler s;
  for (double t : {0.0, 1.0, 2.0}) s.onFrame(frameAt(t, kHere, coneDir(0)));
  auto d = s.onFrame(frameAt(3.0, kHere, coneDir(0), 0, 1.0 / 60, est));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 0);
  EXPECT_EQ(s.onFrame(frameAt(3.2, kHere, coneDir(0), 0, 1.0 / 64, est)).keep, false) << "within the interval of slot 0, the same exposure";
  EXPECT_EQ(s.onFrame(frameAt(4.0, kHere, coneDir(0), 0, 1.0 / 500, est)).slot, 1) << "the next Unknown one";
  // A cone of measured images: an estimated frame never replaces one, however wide.
  for (double e : {1.0 / 100, 1.0 / 200, 1.0 / 400}) s.onFrame(frameAt(5.0, kHere, coneDir(9), 0, e, meta));
  ASSERT_TRUE(s.coneReady(0, 9));
  EXPECT_FALSE(s.onFrame(frameAt(9.0, kHere, coneDir(9), 0, 1.0 / 4, est)).keep);
  // A measured frame replaces Unknown first (slot 2 of cone 0), then Estimated (slot 0).
  d = s.onFrame(frameAt(10.0, kHere, coneDir(0), 0, 1.0 / 60, meta));
  EXPECT_EQ(d.slot, 2);
  d = s.onFrame(frameAt(11.0, kHere, coneDir(0), 0, 1.0 / 250, meta));
  EXPECT_EQ(d.slot, 0);
  EXPECT_EQ(s.probe(0).cones[0].images[1].exposure.source, est);
}

TEST(Scheduler, SetEstimatedExposuresUpdatesUnmeasuredKeptImagesOnly) {
  CaptureScheduler s;
  const auto a = frameAt(0.0, kHere, coneDir(3)), b = frameAt(1.0, kHere, coneDir(3));
  const auto m = frameAt(2.0, kHere, coneDir(3), 0, 1.0 / 50, ExposureSource::Metadata);
  for (const auto& f : {a, b, m}) ASSERT_TRUE(s.onFrame(f).keep);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int n = s.setEstimatedExposures({{a.imageId, -1.5}, {b.imageId, nan}, {m.imageId, 0.0}, {999999, 0.0}});
  EXPECT_EQ(n, 1) << "b: NaN skipped; m: measured; 999999: not kept";
  const auto& imgs = s.probe(0).cones[3].images;
  EXPECT_EQ(imgs[0].exposure.source, ExposureSource::Estimated);
  EXPECT_DOUBLE_EQ(imgs[0].exposure.seconds, std::exp(-1.5));
  EXPECT_EQ(imgs[1].exposure.source, ExposureSource::Unknown);
  EXPECT_EQ(imgs[2].exposure.source, ExposureSource::Metadata);
  EXPECT_DOUBLE_EQ(imgs[2].exposure.seconds, 1.0 / 50);
  EXPECT_EQ(s.setEstimatedExposures({{a.imageId, 0.25}, {b.imageId, 701.0}}), 1) << "re-estimate a; 701 overflows";
  EXPECT_DOUBLE_EQ(imgs[0].exposure.seconds, std::exp(0.25));
}

TEST(Scheduler, ForgetImagesEmptiesAProbeButKeepsItsBuildsAndRebuildsAfterMNewCones) {
  SchedulerParams p;
  p.firstBuildReadyCones = 2;
  p.rebuildNewReadyCones = 2;
  CaptureScheduler s(p);
  double t = 0;
  fillCone(s, t, 0);
  fillCone(s, t, 1);
  ASSERT_EQ(s.pendingBuilds(), std::vector<int>{0});
  s.markBuilt(0);
  fillCone(s, t, 2);
  s.onFrame(frameAt(t, kHere, coneDir(30)));
  t += 0.6;
  const auto plan = s.buildPlan(0);
  const double seenBefore = s.stats(0).seenSolidAngleFraction;
  const auto ids = s.forgetImages(0);
  ASSERT_EQ(ids.size(), plan.size());
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], plan[i].image.imageId);
  auto st = s.stats(0);
  EXPECT_EQ(st.keptImages, 0);
  EXPECT_EQ(st.readyCones, 0);
  EXPECT_EQ(st.seenSolidAngleFraction, 0.0);
  EXPECT_TRUE(st.built);
  EXPECT_EQ(st.buildCount, 1);
  EXPECT_TRUE(s.forgetImages(7).empty()) << "no probe 7";
  EXPECT_TRUE(s.forgetImages(-1).empty());
  // Cone 0 was ready at the last build; refilled after forgetting it counts as new.
  fillCone(s, t, 0);
  EXPECT_TRUE(s.pendingBuilds().empty()) << "1 new ready cone < M = 2";
  EXPECT_GT(s.stats(0).seenSolidAngleFraction, 0.0);
  fillCone(s, t, 1);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << "M = 2 new ready cones since forgetting";
  EXPECT_LT(s.stats(0).seenSolidAngleFraction, seenBefore) << "coverage regrows from new images only";
  // A pending build is cancelled by forgetting (its images are gone), and the state
  // survives a round trip.
  s.forgetImages(0);
  EXPECT_TRUE(s.pendingBuilds().empty());
  const auto bytes = s.serialize();
  CaptureScheduler r;
  ASSERT_EQ(r.deserialize(bytes.data(), bytes.size()), "");
  EXPECT_EQ(r.serialize(), bytes);
  EXPECT_EQ(r.stats(0).buildCount, 1);
  EXPECT_TRUE(r.stats(0).built);
}

TEST(Scheduler, FirstBuildAfterNReadyConesThenEveryMNewOnes) {
  SchedulerParams p;
  p.firstBuildReadyCones = 4;
  p.rebuildNewReadyCones = 3;
  CaptureScheduler s(p);
  double t = 0;
  for (int c = 0; c < 3; ++c) fillCone(s, t, c);
  EXPECT_TRUE(s.pendingBuilds().empty());
  EXPECT_FALSE(s.stats(0).needsBuild);
  s.onFrame(frameAt(t, kHere, coneDir(20)));  // a partial cone: counts in the plan, not in N
  t += 0.6;
  fillCone(s, t, 3);
  ASSERT_EQ(s.pendingBuilds(), std::vector<int>{0});
  const auto plan = s.buildPlan(0);
  EXPECT_EQ(plan.size(), 13u);  // 4 ready cones x 3 + the partial one
  s.markBuilt(0);
  EXPECT_TRUE(s.pendingBuilds().empty());
  EXPECT_TRUE(s.stats(0).built);
  fillCone(s, t, 4);
  fillCone(s, t, 5);
  EXPECT_TRUE(s.pendingBuilds().empty()) << "2 new ready cones < M = 3";
  fillCone(s, t, 6);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0});
  s.markBuilt(0);
  EXPECT_EQ(s.stats(0).buildCount, 2);
}

TEST(Scheduler, FramesOutsideTheCaptureRadiusOrAnyConeAreNotKept) {
  CaptureScheduler s;
  s.onFrame(frameAt(0, kHere, coneDir(4)));
  auto d = s.onFrame(frameAt(1, kHere + glm::dvec3(0.7, 0, 0), coneDir(4)));
  EXPECT_EQ(d.probe, 0);
  EXPECT_FALSE(d.inRadius);
  EXPECT_EQ(d.cone, -1);
  EXPECT_FALSE(d.keep);
  // Between cones 4 and 5 (more than the 18-degree reach from both).
  const glm::dvec3 between = glm::normalize(coneDir(4) + coneDir(5) + 0.9 * (coneDir(1) - coneDir(4)));
  if (classifyDirection(between, defaultReachAngle()) < 0) {
    d = s.onFrame(frameAt(2, kHere, between));
    EXPECT_EQ(d.cone, -1);
    EXPECT_FALSE(d.keep);
  }
  // A frame in a new cell creates a probe there, with its own cones.
  d = s.onFrame(frameAt(3, kHere + glm::dvec3(2.1, 0, 0), coneDir(4)));
  EXPECT_TRUE(d.probeCreated);
  EXPECT_EQ(d.probe, 1);
  EXPECT_TRUE(d.keep);
}

TEST(Scheduler, BadInputIsRejectedWithASpecificCodeAndLeavesTheStateUnchanged) {
  CaptureScheduler s;
  s.onFrame(frameAt(1.0, kHere, coneDir(4)));
  const auto before = s.serialize();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto expectRejected = [&](FrameInput f, FrameStatus want) {
    const auto d = s.onFrame(f);
    EXPECT_EQ(d.status, want) << frameStatusMessage(want);
    EXPECT_FALSE(d.keep);
    EXPECT_EQ(s.serialize(), before) << frameStatusMessage(want);
  };
  auto f = [&] { return frameAt(2.0, kHere, coneDir(5)); };
  auto x = f();
  x.worldFromCamera.position.x = nan;
  expectRejected(x, FrameStatus::NonFinitePosition);
  x = f();
  x.worldFromCamera.position.z = inf;
  expectRejected(x, FrameStatus::NonFinitePosition);
  x = f();
  x.worldFromCamera.orientation = glm::dquat(0, 0, 0, 0);
  expectRejected(x, FrameStatus::BadOrientation);
  x = f();
  x.worldFromCamera.orientation = x.worldFromCamera.orientation * 1.01;
  expectRejected(x, FrameStatus::BadOrientation);
  x = f();
  x.worldFromCamera.orientation.w = nan;
  expectRejected(x, FrameStatus::BadOrientation);
  x = f();
  x.exposure.seconds = -0.01;
  expectRejected(x, FrameStatus::BadExposure);
  x = f();
  x.timestampSeconds = nan;
  expectRejected(x, FrameStatus::NonFiniteTimestamp);
  x = f();
  x.timestampSeconds = 0.5;
  expectRejected(x, FrameStatus::TimestampWentBackwards);
  x = f();
  x.intrinsics.fx = 0;
  expectRejected(x, FrameStatus::BadIntrinsics);
  x = f();
  x.intrinsics.width = 100000;
  expectRejected(x, FrameStatus::BadIntrinsics);
  // A slightly non-unit float32 quaternion from WebXR is accepted.
  x = f();
  x.worldFromCamera.orientation = x.worldFromCamera.orientation * (1.0 + 2e-7);
  EXPECT_EQ(s.onFrame(x).status, FrameStatus::Ok);
}

TEST(Scheduler, InvalidParametersAreReportedAndEveryFrameRefused) {
  SchedulerParams p;
  p.grid.captureRadiusMetres = 1.5;  // > d / 2
  EXPECT_EQ(CaptureScheduler::validate(p), "capture radius must be positive and at most half the grid spacing");
  CaptureScheduler s(p);
  EXPECT_EQ(s.onFrame(frameAt(0, kHere, coneDir(0))).status, FrameStatus::BadParams);
  EXPECT_EQ(s.probeCount(), 0);
}

TEST(Scheduler, CoverageEstimateOfOneImageMatchesThePinholeFrustumSolidAngle) {
  CaptureScheduler s;
  s.onFrame(frameAt(0, kHere, coneDir(4), 0.3));
  // Exact solid angle of a centred pinhole rectangle: 4 asin(sin a sin b) with
  // tan a = (w/2)/f, tan b = (h/2)/f.
  const auto k = testing::phoneCamera();
  const double a = std::atan(k.width / 2.0 / k.fx), b = std::atan(k.height / 2.0 / k.fy);
  const double exact = 4.0 * std::asin(std::sin(a) * std::sin(b)) / (4.0 * M_PI);
  const auto st = s.stats(0);
  std::printf("coverage of one image: estimate %.4f, exact %.4f\n", st.seenSolidAngleFraction, exact);
  // 16x16 texels per face (5.6 degrees): a texel counts when its centre is inside, so
  // the estimate errs by part of a texel band along the image border; 10% allows it.
  EXPECT_NEAR(st.seenSolidAngleFraction, exact, 0.10 * exact);
  EXPECT_EQ(st.keptImages, 1);
  EXPECT_EQ(st.conesWithImages, 1);
  EXPECT_EQ(st.readyCones, 0);
  // Every texel's solid angle sums to the sphere.
  double total = 0;
  for (int t = 0; t < kCoverageTexels; ++t) total += CaptureScheduler::coverageTexelSolidAngle(t);
  EXPECT_NEAR(total, 4 * M_PI, 1e-12);
}

TEST(Scheduler, LookingAroundEverywhereFillsEveryCone) {
  CaptureScheduler s;
  double t = 0;
  for (int round = 0; round < 3; ++round)
    for (int c = 0; c < kConeCount; ++c, t += 0.6) s.onFrame(frameAt(t, kHere, coneDir(c), round * 0.7));
  const auto st = s.stats(0);
  EXPECT_EQ(st.readyCones, 54);
  EXPECT_EQ(st.keptImages, 162);
  EXPECT_NEAR(st.seenSolidAngleFraction, 1.0, 1e-12);
}

}  // namespace
}  // namespace lumicap
