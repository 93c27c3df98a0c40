// Capture scheduling (thesis 3.3.4, 4.3, 4.5, figure 4.4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "frame_helpers.h"
#include "lumicap/capture_scheduler.h"
#include "test_pattern.h"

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
  // The N rule alone: with the default time rule (4 s) cone 0, ready at 1.2 s, would make
  // the first build due at 4.2 s, while cone 2 fills (SchedulerFirstBuildByTime below).
  p.firstBuildSeconds = std::numeric_limits<double>::infinity();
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

TEST(Scheduler, StrictRadiusFramesOutsideTheCaptureRadiusOrAnyConeAreNotKept) {
  // The thesis's capture radius (3.3.2): with far-field frames off, a frame beyond r is
  // dropped before the cone classification, as before far frames existed.
  SchedulerParams p;
  p.farFieldFrames = false;
  CaptureScheduler s(p);
  s.onFrame(frameAt(0, kHere, coneDir(4)));
  auto d = s.onFrame(frameAt(1, kHere + glm::dvec3(0.7, 0, 0), coneDir(4)));
  EXPECT_EQ(d.probe, 0);
  EXPECT_FALSE(d.inRadius);
  EXPECT_DOUBLE_EQ(d.distanceMetres, 0.7);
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

// ---- Far frames (SchedulerParams::farFieldFrames) ----

// A point `metres` from probe 0's centre (kHere, the anchor), diagonally so that up to
// 1.41 m stays inside cell (0, 0).
glm::dvec3 farAt(double metres) { return kHere + glm::dvec3(metres / std::sqrt(2.0), 0, metres / std::sqrt(2.0)); }

double plannedDistance(const CaptureScheduler& s, std::int64_t id) {
  for (const auto& b : s.buildPlan(0))
    if (b.image.imageId == id) return b.image.distanceMetres;
  return -1;
}

TEST(SchedulerFarFrames, AFarFrameIsKeptWithItsDistanceWhileTheConeHasRoomAndCountsTowardsReadiness) {
  SchedulerParams p;
  p.firstBuildReadyCones = 1;
  CaptureScheduler s(p);
  ASSERT_TRUE(s.params().farFieldFrames) << "the default";
  const auto anchor = frameAt(0, kHere, coneDir(0));
  auto d = s.onFrame(anchor);  // anchors the grid here: distance 0
  EXPECT_TRUE(d.inRadius);
  EXPECT_DOUBLE_EQ(d.distanceMetres, 0.0);
  d = s.onFrame(frameAt(0.6, kHere + glm::dvec3(0.5, 0, 0), coneDir(0)));
  EXPECT_TRUE(d.inRadius) << "0.5 m is within r = 0.5 m";
  EXPECT_DOUBLE_EQ(d.distanceMetres, 0.5);
  EXPECT_TRUE(d.keep);

  const glm::dvec3 centre = kHere;
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 3; ++i) {
    const auto f = frameAt(2.0 + i, centre + glm::dvec3(0.6 + 0.1 * i, 0, 0.8), coneDir(4));
    d = s.onFrame(f);
    EXPECT_EQ(d.probe, 0);
    EXPECT_FALSE(d.inRadius);
    EXPECT_NEAR(d.distanceMetres, std::hypot(0.6 + 0.1 * i, 0.8), 1e-12);
    EXPECT_EQ(d.cone, 4);
    EXPECT_TRUE(d.keep) << "far frame " << i;
    EXPECT_EQ(d.slot, i);
    ids.push_back(f.imageId);
  }
  EXPECT_TRUE(d.coneBecameReady) << "far images count towards a ready cone";
  EXPECT_TRUE(d.buildNeeded) << "N = 1: a walk outside the radius builds";
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(plannedDistance(s, ids[static_cast<std::size_t>(i)]), std::hypot(0.6 + 0.1 * i, 0.8), 1e-12);
  EXPECT_NEAR(plannedDistance(s, anchor.imageId), 0.0, 1e-12);
}

TEST(SchedulerFarFrames, AnInRadiusFrameReplacesTheFarthestFarImageBeforeTheExposureRules) {
  CaptureScheduler s;
  s.onFrame(frameAt(0, kHere, coneDir(0)));
  const auto meta = ExposureSource::Metadata;
  const auto a = frameAt(1, farAt(0.7), coneDir(4), 0, 1.0 / 100, meta);
  const auto b = frameAt(2, farAt(1.2), coneDir(4), 0, 1.0 / 200, meta);
  const auto c = frameAt(3, farAt(0.9), coneDir(4));  // Unknown exposure
  for (const auto& f : {a, b, c}) ASSERT_TRUE(s.onFrame(f).keep);
  ASSERT_TRUE(s.coneReady(0, 4));
  // A measured in-radius frame: the exposure rules alone would replace the Unknown image
  // (slot 2); the farthest far image (1.2 m, slot 1) goes first.
  auto d = s.onFrame(frameAt(4, kHere, coneDir(4), 0, 1.0 / 400, meta));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 1);
  EXPECT_EQ(d.replacedImageId, b.imageId);
  EXPECT_FALSE(d.coneBecameReady) << "it was ready already";
  // An Unknown in-radius frame replaces a measured far image: distance before exposure.
  d = s.onFrame(frameAt(5, kHere + glm::dvec3(0.2, 0, 0), coneDir(4)));
  EXPECT_EQ(d.slot, 2) << "0.9 m, the farthest left";
  d = s.onFrame(frameAt(6, kHere, coneDir(4)));
  EXPECT_EQ(d.slot, 0) << "0.7 m";
  EXPECT_EQ(d.replacedImageId, a.imageId);
  for (const auto& img : s.probe(0).cones[4].images) EXPECT_LE(img.distanceMetres, 0.5);
  // All in radius now: the exposure rules (an Unknown frame within refreshSeconds of the
  // oldest Unknown image is not kept).
  EXPECT_FALSE(s.onFrame(frameAt(7, kHere, coneDir(4))).keep);
}

TEST(SchedulerFarFrames, AFarFrameNeverReplacesAnInRadiusImage) {
  CaptureScheduler s;
  const auto meta = ExposureSource::Metadata;
  for (double t : {0.0, 1.0, 2.0}) ASSERT_TRUE(s.onFrame(frameAt(t, kHere, coneDir(4))).keep);
  // Measured and far: the exposure rules would replace an Unknown image, but it is far.
  auto d = s.onFrame(frameAt(3, farAt(1.3), coneDir(4), 0, 1.0 / 100, meta));
  EXPECT_EQ(d.cone, 4);
  EXPECT_FALSE(d.keep);
  // Unknown, far and long after (past refreshSeconds): not a refresh of an in-radius image.
  EXPECT_FALSE(s.onFrame(frameAt(30, farAt(0.6), coneDir(4))).keep);
  // A mixed cone: two in-radius images and one far; a much nearer far frame takes the far slot only.
  s.onFrame(frameAt(31, kHere, coneDir(9), 0, 1.0 / 100, meta));
  s.onFrame(frameAt(32, kHere, coneDir(9), 0, 1.0 / 400, meta));
  ASSERT_TRUE(s.onFrame(frameAt(33, farAt(1.35), coneDir(9), 0, 1.0 / 1600, meta)).keep);
  d = s.onFrame(frameAt(34, farAt(0.55), coneDir(9), 0, 1.0 / 25, meta));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 2);
  EXPECT_FALSE(s.onFrame(frameAt(35, farAt(0.51), coneDir(9), 0, 1.0 / 6400, meta)).keep) << "the far image is only 0.04 m farther";
  const auto& imgs = s.probe(0).cones[9].images;
  EXPECT_DOUBLE_EQ(imgs[0].exposure.seconds, 1.0 / 100);
  EXPECT_DOUBLE_EQ(imgs[1].exposure.seconds, 1.0 / 400);
}

TEST(SchedulerFarFrames, AFarFrameReplacesAFarImageOnlyWhenAtLeastTheMarginNearer) {
  ASSERT_EQ(kFarReplaceMarginMetres, 0.25);
  CaptureScheduler s;
  s.onFrame(frameAt(0, kHere, coneDir(0)));
  const auto meta = ExposureSource::Metadata;
  const auto a = frameAt(1, farAt(1.3), coneDir(4), 0, 1.0 / 100, meta);
  const auto b = frameAt(2, farAt(1.0), coneDir(4), 0, 1.0 / 200, meta);
  const auto c = frameAt(3, farAt(1.2), coneDir(4), 0, 1.0 / 400, meta);
  for (const auto& f : {a, b, c}) ASSERT_TRUE(s.onFrame(f).keep);
  // 0.2 m nearer than the farthest, and widening the span to 4 stops: far frames do not
  // compete on exposure, and 0.2 m is inside the margin.
  EXPECT_FALSE(s.onFrame(frameAt(4, farAt(1.1), coneDir(4), 0, 1.0 / 25, meta)).keep);
  // 0.9 m: 0.4 m nearer than a (1.3) and 0.3 m nearer than c (1.2): the farthest goes.
  auto d = s.onFrame(frameAt(5, farAt(0.9), coneDir(4), 0, 1.0 / 100, meta));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 0);
  EXPECT_EQ(d.replacedImageId, a.imageId);
  EXPECT_NEAR(s.probe(0).cones[4].images[0].distanceMetres, 0.9, 1e-12);
  // Now {0.9, 1.0, 1.2}: 0.96 m is 0.24 m nearer than c, 0.94 m is 0.26 m nearer.
  EXPECT_FALSE(s.onFrame(frameAt(6, farAt(0.96), coneDir(4), 0, 1.0 / 50, meta)).keep);
  d = s.onFrame(frameAt(7, farAt(0.94), coneDir(4), 0, 1.0 / 50, meta));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 2);
  EXPECT_EQ(d.replacedImageId, c.imageId);
}

TEST(SchedulerFarFrames, StrictRadiusKeepsOnlyInRadiusFramesOnAWalk) {
  // The thesis's radius: over a walk through several cells, no far frame reaches a cone
  // (cone -1, not kept, no bracket), while the far-field scheduler keeps some.
  SchedulerParams strictParams;
  strictParams.farFieldFrames = false;
  CaptureScheduler strict(strictParams), farField;
  testing::SplitMix64 rng(5);
  int keptFar = 0, farSeen = 0, keptStrict = 0;
  for (int i = 0; i < 400; ++i) {
    const glm::dvec3 pos(rng.uniform(-3, 3), 1.5, rng.uniform(-3, 3));
    const auto f = frameAt(i * 0.3, pos, coneDirections()[static_cast<std::size_t>(rng.uniform(0, 54))], 0, 1.0 / 100,
                           ExposureSource::Metadata, true);
    const auto ds = strict.onFrame(f), df = farField.onFrame(f);
    EXPECT_EQ(ds.probe, df.probe);
    EXPECT_EQ(ds.inRadius, df.inRadius);
    EXPECT_EQ(ds.distanceMetres, df.distanceMetres);
    if (!ds.inRadius) {
      ++farSeen;
      EXPECT_EQ(ds.cone, -1);
      EXPECT_FALSE(ds.keep);
      EXPECT_FALSE(ds.requestBracket);
      keptFar += df.keep;
    }
    keptStrict += ds.keep;
  }
  EXPECT_GT(farSeen, 200) << "most of a 2 m cell is outside r = 0.5 m";
  EXPECT_GT(keptFar, 0);
  EXPECT_GT(keptStrict, 0);
  for (int p = 0; p < strict.probeCount(); ++p)
    for (const auto& b : strict.buildPlan(p)) EXPECT_LE(b.image.distanceMetres, 0.5);
}

TEST(SchedulerFarFrames, StrictRadiusReEnteringTheRadiusAsksForABracketAgain) {
  // As before far frames existed: a dropped far frame has no cone, so coming back into
  // the same non-ready cone counts as entering it.
  const auto meta = ExposureSource::Metadata;
  SchedulerParams p;
  p.farFieldFrames = false;
  CaptureScheduler strict(p), farField;
  for (CaptureScheduler* s : {&strict, &farField}) {
    EXPECT_TRUE(s->onFrame(frameAt(0, kHere, coneDir(4), 0, 1.0 / 100, meta, true)).requestBracket);
    s->onFrame(frameAt(1, farAt(0.8), coneDir(4), 0, 1.0 / 100, meta, true));
  }
  EXPECT_TRUE(strict.onFrame(frameAt(2, kHere, coneDir(4), 0, 1.0 / 100, meta, true)).requestBracket);
  EXPECT_FALSE(farField.onFrame(frameAt(2, kHere, coneDir(4), 0, 1.0 / 100, meta, true)).requestBracket)
      << "the far frame was in cone 4 already";
}

// ---- First build by time (SchedulerParams::firstBuildSeconds) ----

TEST(SchedulerFirstBuildByTime, OneReadyConeMakesTheFirstBuildDueAfterFirstBuildSecondsWhateverTheFrame) {
  ASSERT_EQ(SchedulerParams{}.firstBuildSeconds, 4.0) << "the default";
  ASSERT_EQ(SchedulerParams{}.firstBuildReadyCones, 4);
  // The frame at 4 s after the first kept image (t = 0.5) may be of any kind: a frame in
  // the ready cone that is not kept, a far frame in another cone, a frame between cones.
  const glm::dvec3 between = glm::normalize(coneDir(4) + coneDir(5) + 0.9 * (coneDir(1) - coneDir(4)));
  ASSERT_EQ(classifyDirection(between, defaultReachAngle()), -1) << "the fixture direction is between cones";
  const std::vector<std::pair<const char*, FrameInput>> triggers = {
      {"not kept, the ready cone", frameAt(4.5, kHere, coneDir(4))},
      {"far, kept in another cone", frameAt(4.5, farAt(0.9), coneDir(20))},
      {"between cones", frameAt(4.5, kHere, between)},
  };
  for (const auto& [what, trigger] : triggers) {
    CaptureScheduler s;
    for (double t : {0.5, 1.1, 1.7}) {
      const auto d = s.onFrame(frameAt(t, kHere, coneDir(4)));
      ASSERT_TRUE(d.keep);
      EXPECT_FALSE(d.buildNeeded) << what;
    }
    ASSERT_TRUE(s.coneReady(0, 4));
    for (double t : {2.0, 3.0, 4.4}) EXPECT_FALSE(s.onFrame(frameAt(t, kHere, coneDir(4))).buildNeeded) << what << ", t = " << t;
    EXPECT_TRUE(s.pendingBuilds().empty()) << what << ": 3.9 s after the first kept image";
    const auto d = s.onFrame(trigger);
    EXPECT_EQ(d.probe, 0);
    EXPECT_TRUE(d.buildNeeded) << what << ": 4 s after the first kept image, 1 ready cone < N = 4";
    EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << what;
    EXPECT_EQ(s.stats(0).readyCones, 1) << what;
    EXPECT_FALSE(s.onFrame(frameAt(5.0, kHere, coneDir(4))).buildNeeded) << what << ": already due, reported once";
  }
}

TEST(SchedulerFirstBuildByTime, AProbeTheUserWalkedOutOfIsDueByTheClockFromFramesElsewhere) {
  // Cone 4 of probe 0 fills at 0.5-1.7 s, then every frame is in another cell (probe 1,
  // 2.1 m away). Probe 0 is due 4 s after its first kept image all the same; probe 1,
  // with no ready cone of its own, is not; the frame's decision reports its own probe.
  CaptureScheduler s;
  for (double t : {0.5, 1.1, 1.7}) ASSERT_TRUE(s.onFrame(frameAt(t, kHere, coneDir(4))).keep);
  const glm::dvec3 there = kHere + glm::dvec3(2.1, 0, 0);
  for (double t : {2.0, 3.0, 4.4}) {
    const auto d = s.onFrame(frameAt(t, there, coneDir(9 + static_cast<int>(t))));
    ASSERT_EQ(d.probe, 1);
    EXPECT_FALSE(d.buildNeeded);
  }
  EXPECT_TRUE(s.pendingBuilds().empty()) << "3.9 s after probe 0's first kept image";
  const auto d = s.onFrame(frameAt(4.5, there, coneDir(20)));
  EXPECT_EQ(d.probe, 1);
  EXPECT_FALSE(d.buildNeeded) << "the frame's own probe has no ready cone";
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << "4 s after probe 0's first kept image, from a frame in probe 1's cell";
  EXPECT_FALSE(s.stats(1).needsBuild);
}

TEST(SchedulerFirstBuildByTime, NotWithoutAReadyConeThenAtOnceWhenOneBecomesReady) {
  CaptureScheduler s;
  double t = 0;
  for (int c = 0; c < 10; ++c)
    for (int i = 0; i < 2; ++i, t += 0.6) {
      const auto d = s.onFrame(frameAt(t, kHere, coneDir(c)));
      ASSERT_TRUE(d.keep);
      EXPECT_FALSE(d.buildNeeded) << "t = " << t << ": no ready cone";
    }
  EXPECT_GT(t, 10.0);
  EXPECT_TRUE(s.pendingBuilds().empty());
  EXPECT_EQ(s.stats(0).readyCones, 0);
  const auto d = s.onFrame(frameAt(t, kHere, coneDir(9)));
  EXPECT_TRUE(d.coneBecameReady);
  EXPECT_TRUE(d.buildNeeded) << "long past 4 s: the first ready cone makes it due";
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0});
}

TEST(SchedulerFirstBuildByTime, InfinityKeepsTheNReadyConesRuleOnly) {
  SchedulerParams p;
  p.firstBuildSeconds = std::numeric_limits<double>::infinity();
  CaptureScheduler s(p), timed;
  for (CaptureScheduler* x : {&s, &timed}) {
    double u = 0;
    fillCone(*x, u, 4);
  }
  for (double u : {5.0, 50.0, 1e6}) {
    EXPECT_FALSE(s.onFrame(frameAt(u, kHere, coneDir(4))).buildNeeded) << u;
    timed.onFrame(frameAt(u, kHere, coneDir(4)));
  }
  EXPECT_TRUE(s.pendingBuilds().empty()) << "one ready cone, a million seconds on";
  EXPECT_EQ(timed.pendingBuilds(), std::vector<int>{0}) << "the default would be due";
  double t = 1e6 + 1;
  for (int c = 5; c < 7; ++c) fillCone(s, t, c);
  EXPECT_TRUE(s.pendingBuilds().empty()) << "3 ready cones < N";
  fillCone(s, t, 7);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << "N = 4 ready cones";
}

TEST(SchedulerFirstBuildByTime, NReadyConesStillTriggerBeforeTheTime) {
  SchedulerParams p;
  p.firstBuildReadyCones = 2;
  p.firstBuildSeconds = 100;
  CaptureScheduler s(p);
  double t = 0;
  fillCone(s, t, 0);
  EXPECT_TRUE(s.pendingBuilds().empty());
  fillCone(s, t, 1);
  EXPECT_LT(t, 100.0);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << "N = 2 at 3 s, whichever comes first";
}

TEST(SchedulerFirstBuildByTime, ABuiltProbeIsNeverReTriggeredByTimeOnlyByM) {
  CaptureScheduler s;  // N = 4, M = 4, 4 s
  double t = 0;
  fillCone(s, t, 4);
  s.onFrame(frameAt(4.0, kHere, coneDir(4)));
  ASSERT_EQ(s.pendingBuilds(), std::vector<int>{0});
  s.markBuilt(0);
  t = 4.6;
  fillCone(s, t, 5);  // a new ready cone, 1 < M
  for (double u : {10.0, 50.0, 100.0}) EXPECT_FALSE(s.onFrame(frameAt(u, kHere, coneDir(5))).buildNeeded) << u;
  EXPECT_TRUE(s.pendingBuilds().empty()) << "built: the time rule does not apply";
  // Memory eviction keeps `built`: refilled cones count towards M, never the time rule.
  s.forgetImages(0);
  t = 101;
  fillCone(s, t, 4);
  for (double u : {110.0, 200.0}) EXPECT_FALSE(s.onFrame(frameAt(u, kHere, coneDir(4))).buildNeeded) << u;
  EXPECT_TRUE(s.pendingBuilds().empty()) << "1 new ready cone after forgetting, a built probe";
  t = 201;
  for (int c = 5; c < 7; ++c) fillCone(s, t, c);
  EXPECT_TRUE(s.pendingBuilds().empty()) << "3 < M";
  fillCone(s, t, 7);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0}) << "M = 4 new ready cones";
  EXPECT_EQ(s.stats(0).buildCount, 1);
}

TEST(SchedulerFirstBuildByTime, ForgettingANeverBuiltProbeRestartsItsClockFromTheNextKeptImage) {
  CaptureScheduler s;
  double t = 0;
  fillCone(s, t, 4);  // kept at 0, 0.6, 1.2
  ASSERT_EQ(s.probe(0).firstKeptSeconds, 0.0);
  s.forgetImages(0);
  EXPECT_TRUE(std::isnan(s.probe(0).firstKeptSeconds));
  EXPECT_FALSE(s.stats(0).built);
  t = 2.5;
  fillCone(s, t, 4);  // kept at 2.5, 3.1, 3.7: ready again
  EXPECT_EQ(s.probe(0).firstKeptSeconds, 2.5);
  EXPECT_FALSE(s.onFrame(frameAt(6.4, kHere, coneDir(4))).buildNeeded) << "3.9 s after the first image kept since forgetting";
  EXPECT_TRUE(s.onFrame(frameAt(6.5, kHere, coneDir(4))).buildNeeded) << "4 s after it";
}

// ---- Unknown exposure: refresh of a full cone ----

TEST(SchedulerRefresh, AnUnknownFrameReplacesTheOldestUnknownImageAfterRefreshSeconds) {
  SchedulerParams p;
  ASSERT_EQ(p.refreshSeconds, 10.0) << "the default";
  CaptureScheduler s(p);
  std::vector<std::int64_t> ids;
  for (double t : {0.0, 1.0, 2.0}) {
    const auto f = frameAt(t, kHere, coneDir(4));
    ASSERT_TRUE(s.onFrame(f).keep);
    ids.push_back(f.imageId);
  }
  EXPECT_FALSE(s.onFrame(frameAt(9.5, kHere, coneDir(4))).keep) << "9.5 s after the oldest";
  auto d = s.onFrame(frameAt(10.0, kHere, coneDir(4)));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.slot, 0);
  EXPECT_EQ(d.replacedImageId, ids[0]);
  EXPECT_FALSE(d.coneBecameReady);
  EXPECT_FALSE(s.onFrame(frameAt(10.6, kHere, coneDir(4))).keep) << "the oldest is now t = 1: 9.6 s";
  d = s.onFrame(frameAt(11.0, kHere, coneDir(4)));
  EXPECT_EQ(d.slot, 1);
  EXPECT_EQ(d.replacedImageId, ids[1]);
  EXPECT_FALSE(s.onFrame(frameAt(11.2, kHere, coneDir(4))).keep) << "a near-duplicate of the frame at 11 s";
  // Measured images are not refreshed by an Unknown frame, however old.
  for (double e : {1.0 / 100, 1.0 / 200, 1.0 / 400}) s.onFrame(frameAt(12, kHere, coneDir(9), 0, e, ExposureSource::Metadata));
  ASSERT_TRUE(s.coneReady(0, 9));
  EXPECT_FALSE(s.onFrame(frameAt(100, kHere, coneDir(9))).keep);
  // refreshSeconds = infinity: a full cone keeps what it has (the rule before the refresh).
  SchedulerParams never;
  never.refreshSeconds = std::numeric_limits<double>::infinity();
  CaptureScheduler n(never);
  for (double t : {0.0, 1.0, 2.0}) n.onFrame(frameAt(t, kHere, coneDir(4)));
  EXPECT_FALSE(n.onFrame(frameAt(1e6, kHere, coneDir(4))).keep);
}

TEST(SchedulerRefresh, AFarUnknownFrameRefreshesOnlyAFarUnknownImageAtLeastAsFar) {
  CaptureScheduler s;
  s.onFrame(frameAt(0, kHere, coneDir(0)));
  const auto a = frameAt(1, farAt(0.8), coneDir(4));
  const auto b = frameAt(2, farAt(0.9), coneDir(4));
  const auto c = frameAt(3, farAt(1.0), coneDir(4));
  for (const auto& f : {a, b, c}) ASSERT_TRUE(s.onFrame(f).keep);
  // 1.05 m, 20 s later: the only images at least as far are none (all nearer); not kept.
  EXPECT_FALSE(s.onFrame(frameAt(21, farAt(1.05), coneDir(4))).keep);
  // 0.85 m: b (0.9) and c (1.0) qualify, b is the older: refreshed although not 0.25 m farther.
  auto d = s.onFrame(frameAt(22, farAt(0.85), coneDir(4)));
  EXPECT_TRUE(d.keep);
  EXPECT_EQ(d.replacedImageId, b.imageId);
  EXPECT_EQ(d.slot, 1);
  // An in-radius Unknown frame takes the farthest far image at once (no refresh wait).
  d = s.onFrame(frameAt(22.6, kHere, coneDir(4)));
  EXPECT_EQ(d.replacedImageId, c.imageId);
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

TEST(Scheduler, RefreshSecondsMustBeANonNegativeNumberInfinityMeaningNever) {
  EXPECT_EQ(CaptureScheduler::validate({}), "");
  const std::string message = "unknown-exposure refresh must be >= 0 seconds (infinity: never)";
  for (double bad : {-0.1, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    SchedulerParams p;
    p.refreshSeconds = bad;
    EXPECT_EQ(CaptureScheduler::validate(p), message) << bad;
    EXPECT_EQ(CaptureScheduler(p).onFrame(frameAt(0, kHere, coneDir(0))).status, FrameStatus::BadParams);
  }
  for (double good : {0.0, 10.0, std::numeric_limits<double>::infinity()}) {
    SchedulerParams p;
    p.refreshSeconds = good;
    EXPECT_EQ(CaptureScheduler::validate(p), "") << good;
  }
  // farFieldFrames is a bool: both values valid, with the other checks unchanged.
  SchedulerParams strict;
  strict.farFieldFrames = false;
  EXPECT_EQ(CaptureScheduler::validate(strict), "");
  strict.minIntervalSeconds = -1;
  EXPECT_EQ(CaptureScheduler::validate(strict), "minimum interval must be >= 0 seconds");
}

TEST(Scheduler, FirstBuildSecondsMustBeANonNegativeNumberInfinityMeaningNOnly) {
  const std::string message = "first-build time must be >= 0 seconds (infinity: N ready cones only)";
  for (double bad : {-0.1, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    SchedulerParams p;
    p.firstBuildSeconds = bad;
    EXPECT_EQ(CaptureScheduler::validate(p), message) << bad;
    EXPECT_EQ(CaptureScheduler(p).onFrame(frameAt(0, kHere, coneDir(0))).status, FrameStatus::BadParams);
  }
  for (double good : {0.0, 4.0, std::numeric_limits<double>::infinity()}) {
    SchedulerParams p;
    p.firstBuildSeconds = good;
    EXPECT_EQ(CaptureScheduler::validate(p), "") << good;
  }
  // 0: due as soon as a cone is ready.
  SchedulerParams now;
  now.firstBuildSeconds = 0;
  CaptureScheduler s(now);
  double t = 0;
  fillCone(s, t, 4);
  EXPECT_EQ(s.pendingBuilds(), std::vector<int>{0});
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
