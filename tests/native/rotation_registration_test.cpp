// Registration of a camera image to the map rendered into its view (issue #16): a smooth
// radiance field on the sphere (synthetic_camera.h, independent of the core) rendered
// twice through the same pinhole, once with the reported orientation (the "map") and once
// with a known rotation offset, noise, 8-bit rounding and another exposure (the
// "camera"). The offsets and the tolerance are the issue's: 0.2-3 degrees, 0.05 degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "lumicap/rotation_registration.h"
#include "synthetic_camera.h"

namespace {

using lumicap::testing::RadianceField;
using lumicap::testing::SplitMix64;
using lumicap::testing::SyntheticView;

constexpr double kRad = M_PI / 180.0;

SyntheticView smallView(const glm::dquat& worldFromCamera) {
  SyntheticView v;
  v.worldFromCamera = worldFromCamera;
  v.width = 160;
  v.height = 120;
  v.fx = 80.0 / std::tan(32.0 * kRad);
  v.cx = 80.0;
  v.cy = 60.0;
  return v;
}

// Grey as the capture feeds it: linear luminance x exposure, clipped at 1, ^(1/2.2);
// the camera's with additive linear noise and 8-bit rounding.
std::vector<float> grey(const std::vector<glm::dvec3>& radiance, double exposure, double noise, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<float> out(radiance.size());
  for (std::size_t i = 0; i < radiance.size(); ++i) {
    const glm::dvec3& L = radiance[i];
    double v = (0.2126 * L.x + 0.7152 * L.y + 0.0722 * L.z) * exposure;
    if (noise > 0) {
      // Box-Muller from two uniforms (portable across standard libraries).
      const double u1 = std::max(rng.uniform(), 1e-12), u2 = rng.uniform();
      v += noise * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    }
    double g = std::pow(std::clamp(v, 0.0, 1.0), 1 / 2.2);
    if (noise > 0) g = std::round(g * 255) / 255;
    out[i] = static_cast<float>(g);
  }
  return out;
}

// OpenCV-convention intrinsics of a SyntheticView (its pixel centres are at x + 0.5).
lumicap::PinholeIntrinsics cvIntrinsics(const SyntheticView& v) { return {v.fx, v.fx, v.cx - 0.5, v.cy - 0.5}; }

// The OpenCV-axes camera rotation as the GL-axes one (x right, y up, z back): conjugation
// by diag(1, -1, -1), a half-turn about x.
glm::dquat glCameraRotation(const std::array<double, 4>& q) { return glm::dquat(q[3], q[0], -q[1], -q[2]); }

double angleBetweenDegrees(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::abs(glm::dot(glm::normalize(a), glm::normalize(b)));
  return 2 * std::acos(std::min(1.0, d)) / kRad;
}

glm::dquat randomOrientation(SplitMix64& rng) {
  // Looking roughly at the horizon (pitch -30..45 degrees), any heading, a little roll.
  const double yaw = rng.uniform(0, 2 * M_PI), pitch = rng.uniform(-30, 45) * kRad, roll = rng.uniform(-10, 10) * kRad;
  return glm::angleAxis(yaw, glm::dvec3(0, 1, 0)) * glm::angleAxis(pitch, glm::dvec3(1, 0, 0)) * glm::angleAxis(roll, glm::dvec3(0, 0, 1));
}

glm::dvec3 randomAxis(SplitMix64& rng) { return glm::normalize(glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))); }

TEST(RotationRegistration, RecoversKnownOffsetsWithinFiveHundredthsOfADegree) {
  const RadianceField field(11);
  SplitMix64 rng(5);
  double worst = 0;
  int cases = 0;
  for (double offsetDegrees : {0.2, 0.5, 1.0, 2.0, 3.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      const glm::dquat reported = randomOrientation(rng);
      const glm::dquat offset = glm::angleAxis(offsetDegrees * kRad, randomAxis(rng));  // camera frame, GL axes
      const SyntheticView mapView = smallView(reported), cameraView = smallView(reported * offset);
      const auto mapRadiance = lumicap::testing::renderRadiance(field, mapView);
      const auto camRadiance = lumicap::testing::renderRadiance(field, cameraView);
      const double t = lumicap::testing::autoExposure(mapRadiance);
      const auto mapGrey = grey(mapRadiance, t, 0, 0);
      const auto camGrey = grey(camRadiance, 1.6 * t, 0.003, 100 + cases);  // another exposure, noise, 8 bits
      const auto r = lumicap::registerRotation({camGrey.data(), 160, 120}, {mapGrey.data(), 160, 120}, nullptr, cvIntrinsics(mapView));
      ASSERT_TRUE(r.ok) << offsetDegrees << " deg trial " << trial << ": " << r.error;
      const double error = angleBetweenDegrees(glCameraRotation(r.rotation), offset);
      worst = std::max(worst, error);
      ++cases;
      std::printf("  %.1f deg trial %d: error %.4f deg, rho %.5f, grey/deg %.4f\n", offsetDegrees, trial, error, r.correlation, r.greyPerDegree);
      EXPECT_LT(error, 0.05) << offsetDegrees << " deg trial " << trial << ": recovered " << r.angleDegrees << " deg, correlation " << r.correlation;
    }
  }
  std::printf("rotation registration: %d cases (0.2-3 deg), worst error %.4f deg\n", cases, worst);
}

TEST(RotationRegistration, MapHolesAreMaskedOut) {
  // Half the map is a hole holding a wrong (flat) fill value: masked, the rest decides.
  const RadianceField field(12);
  SplitMix64 rng(6);
  const glm::dquat reported = randomOrientation(rng);
  const glm::dquat offset = glm::angleAxis(1.5 * kRad, randomAxis(rng));
  const SyntheticView mapView = smallView(reported), cameraView = smallView(reported * offset);
  const auto mapRadiance = lumicap::testing::renderRadiance(field, mapView);
  const double t = lumicap::testing::autoExposure(mapRadiance);
  auto mapGrey = grey(mapRadiance, t, 0, 0);
  const auto camGrey = grey(lumicap::testing::renderRadiance(field, cameraView), t, 0.003, 7);
  std::vector<std::uint8_t> mask(mapGrey.size(), 1);
  for (int y = 0; y < 120; ++y)
    for (int x = 100; x < 160; ++x) mapGrey[static_cast<std::size_t>(y * 160 + x)] = 0.5f, mask[static_cast<std::size_t>(y * 160 + x)] = 0;
  const auto r = lumicap::registerRotation({camGrey.data(), 160, 120}, {mapGrey.data(), 160, 120}, mask.data(), cvIntrinsics(mapView));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(angleBetweenDegrees(glCameraRotation(r.rotation), offset), 0.05);
  EXPECT_NEAR(r.overlap, 0.6, 0.06);  // the 60% of columns with data, less the eroded edge
  // With no data at all the view is refused, not trusted.
  std::fill(mask.begin(), mask.end(), 0);
  const auto none = lumicap::registerRotation({camGrey.data(), 160, 120}, {mapGrey.data(), 160, 120}, mask.data(), cvIntrinsics(mapView));
  EXPECT_FALSE(none.ok);
}

TEST(RotationRegistration, TexturelessViewsAreRejectedNotTrusted) {
  const SyntheticView v = smallView(glm::dquat(1, 0, 0, 0));
  // A uniform wall, and a smooth vertical gradient (a clear sky: yaw about the gradient is unobservable).
  std::vector<float> flat(160 * 120, 0.4f), gradient(160 * 120);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) gradient[static_cast<std::size_t>(y * 160 + x)] = 0.3f + 0.3f * y / 120.0f;
  for (const auto* img : {&flat, &gradient}) {
    const auto r = lumicap::registerRotation({img->data(), 160, 120}, {img->data(), 160, 120}, nullptr, cvIntrinsics(v));
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("texture"), std::string::npos) << r.error;
    std::printf("textureless view: %.5f grey per degree\n", r.greyPerDegree);
  }
}

TEST(RotationRegistration, AnotherPlaceIsRejectedByCorrelation) {
  // The camera sees a different scene from the map (a wrong probe, a changed room).
  SplitMix64 rng(8);
  const glm::dquat reported = randomOrientation(rng);
  const SyntheticView v = smallView(reported);
  const auto mapRadiance = lumicap::testing::renderRadiance(RadianceField(13), v);
  const double t = lumicap::testing::autoExposure(mapRadiance);
  const auto mapGrey = grey(mapRadiance, t, 0, 0);
  const auto camGrey = grey(lumicap::testing::renderRadiance(RadianceField(14), v), t, 0.003, 9);
  const auto r = lumicap::registerRotation({camGrey.data(), 160, 120}, {mapGrey.data(), 160, 120}, nullptr, cvIntrinsics(v));
  EXPECT_FALSE(r.ok) << "accepted a " << r.angleDegrees << " deg rotation at correlation " << r.correlation;
}

TEST(RotationRegistration, BadInputGetsSpecificErrors) {
  std::vector<float> img(160 * 120, 0.5f), small(8 * 8, 0.5f);
  const lumicap::PinholeIntrinsics k{100, 100, 79.5, 59.5};
  EXPECT_NE(lumicap::registerRotation({small.data(), 8, 8}, {small.data(), 8, 8}, nullptr, k).error.find("smaller than 16x16"), std::string::npos);
  EXPECT_NE(lumicap::registerRotation({img.data(), 160, 120}, {img.data(), 120, 160}, nullptr, k).error.find("differ in size"), std::string::npos);
  EXPECT_NE(lumicap::registerRotation({img.data(), 160, 120}, {img.data(), 160, 120}, nullptr, {0, 100, 0, 0}).error.find("intrinsics"), std::string::npos);
  img[77] = std::nanf("");
  EXPECT_NE(lumicap::registerRotation({img.data(), 160, 120}, {img.data(), 160, 120}, nullptr, k).error.find("non-finite"), std::string::npos);
}

// The covariance's claim (rotation_registration.h): s^2 H^-1 predicts the spread of the
// rotation's error. Over 30 noisy views the mean of e^T C^-1 e (chi-square with 3 degrees
// of freedom when C is right: mean 3) is within 0.75..12, the standard deviation right
// within a factor of 2 (the correlation area is a model of the blur; 8-bit rounding and
// resampling add error that is not white). Measured: 5.6 at noise 0.004, 8.9 at 0.008
// (errors about 1.4-1.7 times the prediction). Doubling the noise doubles the predicted
// standard deviation (within 30%; measured 2.14).
TEST(RotationRegistration, CovariancePredictsTheErrorSpread) {
  const RadianceField field(13);
  auto run = [&](double noise, std::uint64_t seed, double& meanChi2, double& meanSigmaDeg) {
    SplitMix64 rng(seed);
    meanChi2 = 0, meanSigmaDeg = 0;
    const int trials = 30;
    for (int trial = 0; trial < trials; ++trial) {
      const glm::dquat reported = randomOrientation(rng);
      const glm::dquat offset = glm::angleAxis(1.0 * kRad, randomAxis(rng));  // GL axes
      const SyntheticView mapView = smallView(reported), cameraView = smallView(reported * offset);
      const auto mapRadiance = lumicap::testing::renderRadiance(field, mapView);
      const double t = lumicap::testing::autoExposure(mapRadiance);
      const auto mapGrey = grey(mapRadiance, t, 0, 0);
      const auto camGrey = grey(lumicap::testing::renderRadiance(field, cameraView), t, noise, seed * 1000 + static_cast<std::uint64_t>(trial));
      const auto r = lumicap::registerRotation({camGrey.data(), 160, 120}, {mapGrey.data(), 160, 120}, nullptr, cvIntrinsics(mapView));
      ASSERT_TRUE(r.ok) << r.error;
      // The error as a rotation vector in OpenCV camera axes: r = offset exp(e).
      const glm::dquat offsetCv(offset.w, offset.x, -offset.y, -offset.z);
      const glm::dquat q = glm::conjugate(offsetCv) * glm::dquat(r.rotation[3], r.rotation[0], r.rotation[1], r.rotation[2]);
      const double sgn = q.w < 0 ? -1 : 1;
      const glm::dvec3 e(2 * sgn * q.x, 2 * sgn * q.y, 2 * sgn * q.z);
      const glm::dmat3 C(r.covariance[0], r.covariance[3], r.covariance[6], r.covariance[1], r.covariance[4], r.covariance[7], r.covariance[2], r.covariance[5], r.covariance[8]);
      ASSERT_GT(glm::determinant(C), 0) << "the covariance is positive definite";
      meanChi2 += glm::dot(e, glm::inverse(C) * e) / trials;
      meanSigmaDeg += std::sqrt((r.covariance[0] + r.covariance[4] + r.covariance[8]) / 3) / kRad / trials;
    }
  };
  double chi2Low = 0, sigmaLow = 0, chi2High = 0, sigmaHigh = 0;
  run(0.004, 21, chi2Low, sigmaLow);
  run(0.008, 22, chi2High, sigmaHigh);
  std::printf("covariance: noise 0.004 mean chi2 %.2f (3 if right), sigma %.4f deg; noise 0.008 mean chi2 %.2f, sigma %.4f deg\n", chi2Low, sigmaLow, chi2High, sigmaHigh);
  EXPECT_GT(chi2Low, 0.75);
  EXPECT_LT(chi2Low, 12.0);
  EXPECT_GT(chi2High, 0.75);
  EXPECT_LT(chi2High, 12.0);
  EXPECT_NEAR(sigmaHigh / sigmaLow, 2.0, 0.6);
}

}  // namespace
