// ECC alignment (thesis 3.3.3 / 4.5.1) against a known sub-pixel warp of an analytic texture.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lumicap/alignment.h"
#include "test_pattern.h"

namespace lumicap {
namespace {

constexpr int kSize = 128;

// A small homography: 1.3/0.7 px shift, 1 degree rotation, 1% scale, slight perspective.
Mat3 knownWarp() {
  const double a = 1.0 * M_PI / 180.0, s = 1.01;
  return {s * std::cos(a), -s * std::sin(a), 1.3, s * std::sin(a), s * std::cos(a), 0.7, 2e-5, -1.5e-5, 1.0};
}

TEST(EccAlignment, RecoversKnownSubPixelHomography) {
  const auto waves = testing::makeTexture(7);
  const Mat3 truth = knownWarp();
  const auto templ = testing::renderWarped(waves, kIdentity3, kSize, kSize);
  const auto input = testing::renderWarped(waves, truth, kSize, kSize);

  const EccResult r = alignEcc({templ.data(), kSize, kSize}, {input.data(), kSize, kSize});
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("ECC homography: corner error %.4f px, correlation %.6f\n", maxCornerDistance(r.warp, truth, kSize, kSize), r.correlation);
  // 0.05 px at the corners is the acceptance bound; exact analytic images leave only
  // the aligner's own error (float32 warp, smoothing, border effects).
  EXPECT_LT(maxCornerDistance(r.warp, truth, kSize, kSize), 0.05);
  EXPECT_GT(r.correlation, 0.99);
  // The identity is far from the truth: the test can fail.
  EXPECT_GT(maxCornerDistance(kIdentity3, truth, kSize, kSize), 1.0);
}

TEST(EccAlignment, RecoversAffineWarp) {
  const auto waves = testing::makeTexture(11);
  const Mat3 truth = {0.995, 0.02, -0.8, -0.015, 1.005, 1.1, 0, 0, 1};
  const auto templ = testing::renderWarped(waves, kIdentity3, kSize, kSize);
  const auto input = testing::renderWarped(waves, truth, kSize, kSize);
  EccOptions opts;
  opts.motion = MotionModel::Affine;
  const EccResult r = alignEcc({templ.data(), kSize, kSize}, {input.data(), kSize, kSize}, opts);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(maxCornerDistance(r.warp, truth, kSize, kSize), 0.05);
}

TEST(EccAlignment, RejectsBadInputWithSpecificErrors) {
  std::vector<float> a(kSize * kSize, 0.5f), b(64 * 64, 0.5f);
  EXPECT_EQ(alignEcc({nullptr, 0, 0}, {a.data(), kSize, kSize}).error, "template image is empty");
  EXPECT_EQ(alignEcc({a.data(), kSize, kSize}, {b.data(), 64, 64}).error, "template and input images differ in size");
  auto nan = a;
  nan[100] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(alignEcc({a.data(), kSize, kSize}, {nan.data(), kSize, kSize}).error, "input image has a non-finite pixel");
  EccOptions bad;
  bad.gaussianFilterSize = 4;
  EXPECT_EQ(alignEcc({a.data(), kSize, kSize}, {a.data(), kSize, kSize}, bad).error, "gaussianFilterSize must be 0, 1 or odd");
}

TEST(EccAlignment, ReportsNonConvergenceOnFlatImages) {
  // A constant image has no gradient: OpenCV throws, we report it.
  std::vector<float> flat(kSize * kSize, 0.5f);
  const EccResult r = alignEcc({flat.data(), kSize, kSize}, {flat.data(), kSize, kSize});
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.error.empty());
  EXPECT_EQ(r.warp, kIdentity3);
}

TEST(WarpMaths, CornerDistanceOfPureShiftIsTheShift) {
  const Mat3 shift = {1, 0, 0.3, 0, 1, 0.4, 0, 0, 1};
  EXPECT_NEAR(maxCornerDistance(kIdentity3, shift, 10, 10), 0.5, 1e-12);
}

}  // namespace
}  // namespace lumicap
