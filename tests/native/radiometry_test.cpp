// Radiometric self-calibration (radiometry.h) against an independent synthetic camera
// (synthetic_camera.h): known radiance, exposures and responses.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <tuple>

#include "lumicap/bracket_calibration.h"
#include "lumicap/opencv_entries.h"
#include "lumicap/radiometry.h"
#include "synthetic_camera.h"

namespace lumicap {
namespace {

using testing::Shot;
using testing::TestCurve;

constexpr int kLo = 16, kHi = 240;  // codes of every response figure below (as the model's K was chosen)

// ---- Ground-truth comparisons ----

struct CurveErrors {
  std::array<double, 3> rmse{};
  double gamma = 1.0;
};

// RMSE over codes 16..240 of gamma g_c + b_c against log f^-1 of the truth, with
// mode 0: gamma = 1, b = 0 (absolute); 1: best gamma, b = 0 (the exponential ambiguity);
// 2: best gamma and b_c (the ambiguities of the data: gamma and a constant per channel).
CurveErrors curveErrors(const ResponseModel& m, const ResponseTable& truth, int mode) {
  const int n = kHi - kLo + 1;
  double sgt = 0, sgg = 0, S[3] = {}, T[3] = {};
  for (int c = 0; c < 3; ++c)
    for (int code = kLo; code <= kHi; ++code) {
      const double g = m.logInverse(c, code / 255.0), t = std::log(truth[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)]);
      sgt += g * t, sgg += g * g, S[c] += g, T[c] += t;
    }
  CurveErrors e;
  std::array<double, 3> b{};
  if (mode == 1) e.gamma = sgt / sgg;
  if (mode == 2) {
    double num = sgt, den = sgg;
    for (int c = 0; c < 3; ++c) num -= S[c] * T[c] / n, den -= S[c] * S[c] / n;
    e.gamma = num / den;
    for (int c = 0; c < 3; ++c) b[static_cast<std::size_t>(c)] = (T[c] - e.gamma * S[c]) / n;
  }
  for (int c = 0; c < 3; ++c) {
    double sum2 = 0;
    for (int code = kLo; code <= kHi; ++code) {
      const double d = e.gamma * m.logInverse(c, code / 255.0) + b[static_cast<std::size_t>(c)] -
                       std::log(truth[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)]);
      sum2 += d * d;
    }
    e.rmse[static_cast<std::size_t>(c)] = std::sqrt(sum2 / n);
  }
  return e;
}

// |t_i / t_0 estimated / (t_i / t_0 true) - 1| for every image but the gauge (image 0),
// the estimated log ratios scaled by gamma.
std::vector<double> ratioErrors(const RadiometryResult& r, const std::vector<Shot>& shots, double gamma = 1.0) {
  std::vector<double> out;
  for (std::size_t i = 1; i < shots.size(); ++i) {
    const double est = gamma * (r.images[i].logExposure - r.images[0].logExposure);
    const double truth = std::log(shots[i].exposureSeconds / shots[0].exposureSeconds);
    out.push_back(std::abs(std::exp(est - truth) - 1.0));
  }
  return out;
}

// ---- Sequences ----

struct Sequence {
  std::vector<Shot> shots;
  double spanStops = 0;  // true spread of the exposures
};

// A look-around of n views with auto-exposure through the curve, as 64x48 thumbnails of
// 320x240 renders; optionally with outliers: every tenth image (from the sixth) reports
// a rotation 3..6 degrees off, and images 20 and 21 see a bright object (radiance 300,
// 6 degrees) that moved between them. Cached: several tests use the same sequences.
const Sequence& lookAround(TestCurve curve, int n, bool outliers = false, std::uint64_t seed = 7) {
  static std::map<std::tuple<int, int, bool, std::uint64_t>, Sequence> cache;
  const auto key = std::make_tuple(static_cast<int>(curve), n, outliers, seed);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  static const testing::RadianceField field(42);
  const testing::Quantiser q(curve);
  testing::SplitMix64 rng(seed * 31 + 3), poseRng(seed * 17 + 99);
  Sequence s;
  const auto rotations = testing::lookAround(n, seed);
  double lo = 1e9, hi = 0;
  for (int i = 0; i < n; ++i) {
    testing::SyntheticView v;
    v.worldFromCamera = rotations[static_cast<std::size_t>(i)];
    if (outliers && (i == 20 || i == 21)) {
      v.hasExtraLobe = true;
      v.extraLobe = {glm::normalize(v.worldFromCamera * glm::dvec3(i == 20 ? -0.2 : 0.2, 0.05, -1.0)), 6.0 * M_PI / 180.0, glm::dvec3(300.0)};
    }
    s.shots.push_back(testing::renderShot(field, v, q, rng));
    if (outliers && i % 10 == 5)
      s.shots.back().reportedRotation = testing::randomRotationError(poseRng, poseRng.uniform(3.0, 6.0)) * s.shots.back().trueRotation;
    lo = std::min(lo, s.shots.back().exposureSeconds), hi = std::max(hi, s.shots.back().exposureSeconds);
  }
  s.spanStops = std::log2(hi / lo);
  return cache[key] = std::move(s);
}

void fill(RadiometryStore& store, const std::vector<Shot>& shots, std::int64_t firstId = 0) {
  for (std::size_t i = 0; i < shots.size(); ++i) {
    Pose p;
    p.orientation = shots[i].reportedRotation;
    ASSERT_EQ(store.addImage(firstId + static_cast<std::int64_t>(i), p, shots[i].intrinsics, shots[i].rgb.data(), shots[i].width, shots[i].height), "");
  }
}

// "Known response": the model fitted with 8 terms to the true curve over every usable
// code (6..249), within 0.005 in log f^-1 there for these curves.
ResponseModel knownResponse(TestCurve curve) { return ResponseModel::fromTable(testing::trueInverseTable(curve), 8, 6, 249).model; }

// Solve options for exposures only, the camera's true response given.
RadiometryOptions exposuresOnly(TestCurve curve) {
  RadiometryOptions o;
  o.solveResponse = false;
  o.prior = knownResponse(curve);
  return o;
}

double median(const std::vector<double>& v) { return testing::quantile(v, 0.5); }
double p90(const std::vector<double>& v) { return testing::quantile(v, 0.9); }

// ---- The response model ----

TEST(ResponseModel, FiveTermsFitTheTestCurvesAndSrgb) {
  // The reference the K = 5 default was chosen on: best fit over codes 16..240 within
  // 0.022 in log f^-1 of each test curve (bisection-inverted, independent of the model).
  for (TestCurve curve : {TestCurve::Srgb, TestCurve::SCurve, TestCurve::PerChannelS, TestCurve::Shoulder}) {
    const auto truth = testing::trueInverseTable(curve);
    const ResponseFit fit = ResponseModel::fromTable(truth);
    ASSERT_TRUE(fit.ok) << fit.message;
    const auto e = curveErrors(fit.model, truth, 0);
    const ResponseFit k1 = ResponseModel::fromTable(truth, 1);
    const auto e1 = curveErrors(k1.model, truth, 0);
    std::printf("K=5 fit of %-14s RMSE %.4f %.4f %.4f (max |err| %.3f); K=1 (pure gamma) %.4f %.4f %.4f\n", testing::curveName(curve), e.rmse[0],
                e.rmse[1], e.rmse[2], std::max({fit.maxAbsLog[0], fit.maxAbsLog[1], fit.maxAbsLog[2]}), e1.rmse[0], e1.rmse[1], e1.rmse[2]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(e.rmse[static_cast<std::size_t>(c)], 0.022);
      EXPECT_NEAR(e.rmse[static_cast<std::size_t>(c)], fit.rmsLog[static_cast<std::size_t>(c)], 1e-12) << "the fit reports its own error";
    }
    EXPECT_GT(std::max({e1.rmse[0], e1.rmse[1], e1.rmse[2]}), 0.03) << "a pure gamma cannot: the test can fail";
    EXPECT_EQ(fit.model.checkMonotonic(), "");
  }
  // srgb() is that fit of the exact sRGB EOTF.
  const auto srgbTruth = testing::trueInverseTable(TestCurve::Srgb);
  const auto e = curveErrors(ResponseModel::srgb(), srgbTruth, 0);
  EXPECT_LE(std::max({e.rmse[0], e.rmse[1], e.rmse[2]}), 0.0065);
}

TEST(ResponseModel, TableAndSlopeMatchTheFormula) {
  // gamma(2.2) is exactly f^-1(y) = y^2.2: the table and the slope 2.2 / y follow.
  const ResponseModel m = ResponseModel::gamma(2.2);
  const ResponseTable t = m.inverseTable();
  EXPECT_EQ(t[1][0], 0.0);
  EXPECT_DOUBLE_EQ(t[2][255], 1.0) << "g(1) = 0 by construction";
  for (int code : {1, 17, 128, 254}) {
    EXPECT_NEAR(t[0][static_cast<std::size_t>(code)], std::pow(code / 255.0, 2.2), 1e-12);
    EXPECT_NEAR(m.logInverseSlope(0, code / 255.0), 2.2 / (code / 255.0), 1e-9);
  }
  // The analytic slope of a general model against a central difference (h = 1e-6: the
  // truncation error is ~h^2 g''' ~ 1e-9 at mid codes).
  const ResponseModel s = ResponseModel::srgb();
  for (double y : {0.1, 0.5, 0.9}) {
    const double numeric = (s.logInverse(1, y + 1e-6) - s.logInverse(1, y - 1e-6)) / 2e-6;
    EXPECT_NEAR(s.logInverseSlope(1, y), numeric, 1e-6);
  }
}

TEST(ResponseModel, NonMonotonicAndBadTablesAreReported) {
  ResponseModel m = ResponseModel::gamma(2.2);
  m.a[2][1] = -6.0;  // g = log(y) (2.2 - 6 y): decreasing once 2.2 - 6y + ... turns
  EXPECT_EQ(m.checkMonotonic().rfind("response is not monotonic: channel B does not increase at code ", 0), 0u) << m.checkMonotonic();
  EXPECT_EQ(ResponseModel::gamma(2.2).checkMonotonic(), "");
  ResponseModel bad = ResponseModel::gamma(2.2);
  bad.terms = 9;
  EXPECT_EQ(bad.validate(), "response model must have 1..8 terms");
  bad.terms = 5;
  bad.a[0][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(bad.validate(), "response model has a non-finite coefficient");
  ResponseTable empty{};  // all zero: no positive code
  EXPECT_EQ(ResponseModel::fromTable(empty).message, "table has too few finite positive codes in channel R to fit 5 terms");
  EXPECT_EQ(ResponseModel::fromTable(testing::trueInverseTable(TestCurve::Srgb), 5, 200, 100).message,
            "fit codes must satisfy 1 <= lo <= hi <= 254");
  // A decreasing "response" fits, but not monotonically: refused.
  ResponseTable decreasing{};
  for (auto& ch : decreasing)
    for (int code = 1; code < 256; ++code) ch[static_cast<std::size_t>(code)] = 1.0 / code;
  EXPECT_EQ(ResponseModel::fromTable(decreasing).message.rfind("the fitted model is not monotonic", 0), 0u);
}

// ---- Exposures with the response known ----

TEST(RadiometrySolve, ExposuresWithAKnownResponseResistMisregisteredImagesAndMovingObjects) {
  const Sequence& seq = lookAround(TestCurve::Srgb, 120, /*outliers=*/true);
  RadiometryStore store;
  fill(store, seq.shots);
  RadiometryOptions o = exposuresOnly(TestCurve::Srgb);
  const RadiometryResult r = store.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_FALSE(r.responseSolved);
  const auto err = ratioErrors(r, seq.shots);
  o.robust = false;
  const RadiometryResult naive = store.solve(o);
  ASSERT_TRUE(naive.ok) << naive.message;
  const auto naiveErr = ratioErrors(naive, seq.shots);
  std::printf("exposures, known response, 12 of 120 images 3-6 deg off + a moved object: robust median %.2f%% p90 %.2f%% max %.1f%% "
              "(%d pairs, %d rejected, residual %.3f); plain least squares median %.2f%% p90 %.2f%% max %.1f%%\n",
              100 * median(err), 100 * p90(err), 100 * testing::quantile(err, 1.0), r.pairs, r.rejectedPairs, r.residualRms,
              100 * median(naiveErr), 100 * p90(naiveErr), 100 * testing::quantile(naiveErr, 1.0));
  // 1% median is the acceptance bound; 90th percentile 2%: the misregistered tenth may
  // be off, not the others. Plain least squares on means must be measurably worse.
  EXPECT_LE(median(err), 0.01);
  EXPECT_LE(p90(err), 0.02);
  EXPECT_GT(r.rejectedPairs, 0);
  EXPECT_GT(median(naiveErr), 3.0 * median(err));
  EXPECT_GT(median(naiveErr), 0.01);
}

TEST(RadiometrySolve, SpanBelowTheMinimumKeepsThePriorExactly) {
  // Every image at the same exposure: ratios say nothing about the response.
  static const testing::RadianceField field(42);
  const testing::Quantiser q(TestCurve::SCurve);
  testing::SplitMix64 rng(5);
  RadiometryStore store;
  const auto rotations = testing::lookAround(40, 11);
  std::vector<Shot> shots;
  for (const auto& R : rotations) {
    testing::SyntheticView v;
    v.worldFromCamera = R;
    shots.push_back(testing::renderShot(field, v, q, rng, 5, 1.0 / 120));
  }
  fill(store, shots);
  RadiometryOptions o;  // sRGB prior, response solved if observable
  const RadiometryResult r = store.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  std::printf("equal exposures: span %.3f stops, message '%s'\n", r.exposureSpanStops, r.message.c_str());
  EXPECT_FALSE(r.responseSolved);
  EXPECT_EQ(r.response.a, o.prior.a) << "the prior, bit for bit";
  EXPECT_EQ(r.message.rfind("exposures span ", 0), 0u);
  EXPECT_LT(r.exposureSpanStops, 0.1) << "the truth is 0";
  // A real span but a threshold above it: the same.
  RadiometryStore wide;
  fill(wide, lookAround(TestCurve::SCurve, 120).shots);
  o.minExposureSpanStops = 12.0;
  const RadiometryResult w = wide.solve(o);
  ASSERT_TRUE(w.ok);
  EXPECT_FALSE(w.responseSolved);
  EXPECT_EQ(w.response.a, o.prior.a);
  o.minExposureSpanStops = 1.0;
  EXPECT_TRUE(wide.solve(o).responseSolved) << "and solved with the default threshold: the test can fail";
}

// ---- Self-calibration ----

class SelfCalibration : public ::testing::TestWithParam<TestCurve> {};

TEST_P(SelfCalibration, RecoversResponseAndExposuresUpToWhatTheDataDetermine) {
  const TestCurve curve = GetParam();
  const Sequence& seq = lookAround(curve, 120);
  const auto truth = testing::trueInverseTable(curve);
  ASSERT_GE(seq.spanStops, 3.0) << "the scenario must span >= 3 stops";
  RadiometryStore store;
  fill(store, seq.shots);

  // (a) sRGB prior: recovered up to gamma and a constant per channel.
  RadiometryOptions o;
  const auto c0 = std::clock();
  const RadiometryResult a = store.solve(o);
  const double ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(a.responseSolved) << a.message;
  EXPECT_EQ(a.response.checkMonotonic(), "");
  const auto shape = curveErrors(a.response, truth, 2), gammaOnly = curveErrors(a.response, truth, 1);
  const auto expA = ratioErrors(a, seq.shots, shape.gamma);
  const auto priorShape = curveErrors(o.prior, truth, 2);
  std::printf("%-14s span %.1f stops, %d pairs, %d samples, residual %.4f, %.0f ms CPU%s%s\n", testing::curveName(curve), seq.spanStops, a.pairs,
              a.samples, a.residualRms, ms, a.message.empty() ? "" : "; ", a.message.c_str());
  std::printf("  (a) sRGB prior: up to gamma and offsets RMSE %.4f %.4f %.4f (gamma %.3f), exposure ratios median %.2f%% p90 %.2f%% max %.2f%%;"
              " up to gamma only %.4f %.4f %.4f; the prior itself %.4f %.4f %.4f\n",
              shape.rmse[0], shape.rmse[1], shape.rmse[2], shape.gamma, 100 * median(expA), 100 * p90(expA), 100 * testing::quantile(expA, 1.0),
              gammaOnly.rmse[0], gammaOnly.rmse[1], gammaOnly.rmse[2], priorShape.rmse[0], priorShape.rmse[1], priorShape.rmse[2]);
  // 0.03 in log f^-1: the K = 5 model floor (<= 0.022 over these codes) plus estimation.
  // 2% on exposure ratios (median; ~0.01 in log, the noise of a few thousand samples
  // per image after the model error).
  for (double e : shape.rmse) EXPECT_LE(e, 0.03);
  EXPECT_LE(median(expA), 0.02);
  if (curve == TestCurve::Srgb) {
    for (double e : gammaOnly.rmse) EXPECT_LE(e, 0.03) << "sRGB ends like its prior: no offset needed";
  } else {
    EXPECT_GT(std::max({priorShape.rmse[0], priorShape.rmse[1], priorShape.rmse[2]}), 0.03) << "the prior is not the answer: the test can fail";
  }

  // (b) prior = the true curve (what a stored bracket calibration gives): absolute.
  o.prior = ResponseModel::fromTable(truth).model;
  const RadiometryResult b = store.solve(o);
  ASSERT_TRUE(b.ok) << b.message;
  ASSERT_TRUE(b.responseSolved) << b.message;
  const auto absB = curveErrors(b.response, truth, 0);
  const auto expB = ratioErrors(b, seq.shots);
  std::printf("  (b) true prior: absolute RMSE %.4f %.4f %.4f, exposure ratios median %.2f%% p90 %.2f%% max %.2f%%\n", absB.rmse[0], absB.rmse[1],
              absB.rmse[2], 100 * median(expB), 100 * p90(expB), 100 * testing::quantile(expB, 1.0));
  // 0.05 absolute: the model floor plus the scale and offsets as well as the prior fixes them.
  for (double e : absB.rmse) EXPECT_LE(e, 0.05);
  EXPECT_LE(median(expB), 0.03);

  // (c) sRGB prior, absolute: printed; bounded only where the truth is the prior.
  const auto absA = curveErrors(a.response, truth, 0);
  const auto expAbs = ratioErrors(a, seq.shots);
  std::printf("  (c) sRGB prior, absolute: RMSE %.4f %.4f %.4f, exposure ratios median %.1f%% p90 %.1f%%\n", absA.rmse[0], absA.rmse[1], absA.rmse[2],
              100 * median(expAbs), 100 * p90(expAbs));
  if (curve == TestCurve::Srgb) {
    for (double e : absA.rmse) EXPECT_LE(e, 0.03);
    EXPECT_LE(median(expAbs), 0.02);
  }
}

std::string curveTestName(const ::testing::TestParamInfo<TestCurve>& info) {
  static const char* const names[] = {"Srgb", "SCurve", "PerChannelS", "Shoulder"};
  return names[static_cast<int>(info.param)];
}

INSTANTIATE_TEST_SUITE_P(Curves, SelfCalibration,
                         ::testing::Values(TestCurve::Srgb, TestCurve::SCurve, TestCurve::PerChannelS, TestCurve::Shoulder), curveTestName);

TEST(RadiometrySolve, ABracketCalibrationAsThePriorGivesAbsoluteCurveAndExposures) {
  // The intended use: one bracket (Debevec + MTB) of the same camera fixes what the
  // look-around cannot (gamma, the offsets). The S-curve, whose sRGB prior is far off.
  const testing::BracketFrames frames = testing::renderBracket(TestCurve::SCurve, 4, {0, 3, -4}, {0, -2, 1});
  std::vector<BracketImage> views;
  for (const auto& p : frames.pixels) views.push_back({p.data(), 320, 240, 3});
  const BracketCalibration bracket = calibrateFromBracket(views, frames.seconds);
  ASSERT_TRUE(bracket.ok) << bracket.message;
  const Sequence& seq = lookAround(TestCurve::SCurve, 120);
  const auto truth = testing::trueInverseTable(TestCurve::SCurve);
  RadiometryStore store;
  fill(store, seq.shots);
  RadiometryOptions o;
  o.prior = bracket.model;
  const RadiometryResult r = store.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.responseSolved);
  const RadiometryResult blind = store.solve();
  const auto abs = curveErrors(r.response, truth, 0), absBlind = curveErrors(blind.response, truth, 0), absBracket = curveErrors(bracket.model, truth, 0);
  const auto exp = ratioErrors(r, seq.shots), expBlind = ratioErrors(blind, seq.shots);
  std::printf("S-curve with the bracket's model as prior: absolute RMSE %.4f %.4f %.4f (the bracket alone %.4f %.4f %.4f; sRGB prior %.2f %.2f %.2f), "
              "exposure ratios median %.2f%% p90 %.2f%% (sRGB prior %.0f%%)\n",
              abs.rmse[0], abs.rmse[1], abs.rmse[2], absBracket.rmse[0], absBracket.rmse[1], absBracket.rmse[2], absBlind.rmse[0], absBlind.rmse[1],
              absBlind.rmse[2], 100 * median(exp), 100 * p90(exp), 100 * median(expBlind));
  // As good as the bracket (its 0.04..0.05 are the codes above 250 it cannot see) plus
  // 0.02 of solve; exposures within the 3% of (b) above.
  for (int c = 0; c < 3; ++c) EXPECT_LE(abs.rmse[static_cast<std::size_t>(c)], absBracket.rmse[static_cast<std::size_t>(c)] + 0.02);
  EXPECT_LE(median(exp), 0.03);
  EXPECT_GT(median(expBlind), 0.1) << "without it the scale is wrong: the test can fail";
}

TEST(RadiometrySolve, KnownExposuresGiveAbsoluteSecondsAndTheScale) {
  // Two images of known exposure (metadata) spanning > 1 stop: gamma from the data, the
  // exposures in log seconds. The S-curve: an sRGB prior has the wrong scale there.
  const Sequence& seq = lookAround(TestCurve::SCurve, 120);
  RadiometryStore store;
  int known = 0;
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < seq.shots.size(); ++i) {
    if (seq.shots[i].exposureSeconds < seq.shots[lo].exposureSeconds) lo = i;
    if (seq.shots[i].exposureSeconds > seq.shots[hi].exposureSeconds) hi = i;
  }
  for (std::size_t i = 0; i < seq.shots.size(); ++i) {
    Pose p;
    p.orientation = seq.shots[i].reportedRotation;
    const double t = i == lo || i == hi ? seq.shots[i].exposureSeconds : 0.0;
    known += t > 0;
    ASSERT_EQ(store.addImage(static_cast<std::int64_t>(i), p, seq.shots[i].intrinsics, seq.shots[i].rgb.data(), 64, 48, t), "");
  }
  ASSERT_EQ(known, 2);
  const RadiometryResult r = store.solve();
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.responseSolved);
  EXPECT_TRUE(r.scaleFromData);
  std::vector<double> err;
  for (std::size_t i = 0; i < seq.shots.size(); ++i) err.push_back(std::abs(std::exp(r.images[i].logExposure - std::log(seq.shots[i].exposureSeconds)) - 1));
  const auto shape = curveErrors(r.response, testing::trueInverseTable(TestCurve::SCurve), 2);
  std::printf("two known exposures %.1f stops apart: absolute exposures median %.2f%% p90 %.2f%% max %.2f%%; response gamma vs truth %.3f\n",
              std::log2(seq.shots[hi].exposureSeconds / seq.shots[lo].exposureSeconds), 100 * median(err), 100 * p90(err),
              100 * testing::quantile(err, 1.0), shape.gamma);
  EXPECT_TRUE(r.images[lo].known && r.images[hi].known);
  EXPECT_DOUBLE_EQ(r.images[lo].logExposure, std::log(seq.shots[lo].exposureSeconds));
  // 3%: exposure ratios of the whole sequence measured in seconds through a 5-stop lever.
  EXPECT_LE(median(err), 0.03);
  // gamma from the data: the solved curve needs no rescaling (within 5%) to match the truth.
  EXPECT_NEAR(shape.gamma, 1.0, 0.05);
  // With the sRGB prior alone the scale is off by far more (see SelfCalibration.SCurve).
  RadiometryStore blind;
  fill(blind, seq.shots);
  EXPECT_GT(std::abs(curveErrors(blind.solve().response, testing::trueInverseTable(TestCurve::SCurve), 2).gamma - 1.0), 0.1);
}

TEST(RadiometrySolve, OneHundredSixtyThumbnails) {
  const Sequence& seq = lookAround(TestCurve::PerChannelS, 160);
  RadiometryStore store;
  fill(store, seq.shots);
  // Best of three (the machine is shared: the best is the least disturbed).
  RadiometryResult r;
  double cpu = 1e9, wall = 1e9;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto c0 = std::clock();
    r = store.solve();
    cpu = std::min(cpu, 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    wall = std::min(wall, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  ASSERT_TRUE(r.ok) << r.message;
  const auto shape = curveErrors(r.response, testing::trueInverseTable(TestCurve::PerChannelS), 2);
  const auto err = ratioErrors(r, seq.shots, shape.gamma);
  std::printf("160 thumbnails 64x48: solve %.1f ms CPU (%.1f ms wall), %d pairs, %d samples; shape RMSE %.4f %.4f %.4f, exposures median %.2f%%\n", cpu,
              wall, r.pairs, r.samples, shape.rmse[0], shape.rmse[1], shape.rmse[2], 100 * median(err));
  for (double e : shape.rmse) EXPECT_LE(e, 0.03);
  EXPECT_LE(median(err), 0.02);
}

TEST(RadiometrySolve, ANonMonotonicCameraIsRepairedOrRefusedNeverReturned) {
  // A "camera" whose codes fall again above linear 0.5 (sRGB below): no monotonic
  // response explains it, and the errors-in-variables shape comes out non-monotonic.
  static const testing::RadianceField field(42);
  testing::SplitMix64 rng(8);
  RadiometryStore store;
  const auto rotations = testing::lookAround(120, 7);
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    testing::SyntheticView v;
    v.worldFromCamera = rotations[i];
    const auto radiance = testing::renderRadiance(field, v);
    const double t = testing::autoExposure(radiance);
    std::vector<std::uint8_t> full(radiance.size() * 3);
    const double knee = testing::srgbEncode(0.5);
    for (std::size_t k = 0; k < radiance.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        const double x = std::min(1.0, t * radiance[k][c]), y = testing::srgbEncode(x);
        full[k * 3 + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(255 * (x <= 0.5 ? y : knee - 0.5 * (y - knee))));
      }
    const auto thumb = testing::boxDownsample(full, v.width, v.height, 5);
    Pose p;
    p.orientation = v.worldFromCamera;
    ASSERT_EQ(store.addImage(static_cast<std::int64_t>(i), p, testing::intrinsicsOf(v, 5), thumb.data(), 64, 48), "");
  }
  const RadiometryResult r = store.solve();
  ASSERT_TRUE(r.ok) << r.message;
  std::printf("non-monotonic camera: solved %d, message '%s'\n", r.responseSolved, r.message.c_str());
  EXPECT_EQ(r.response.checkMonotonic(), "");
  EXPECT_EQ(r.message.rfind("errors-in-variables solution rejected (response is not monotonic", 0), 0u) << "said, not silent";
}

// ---- The per-frame estimate ----

TEST(RadiometryEstimate, NewFramesAgainstTheStoreAreWithinThreePercent) {
  const Sequence& seq = lookAround(TestCurve::Shoulder, 120);
  RadiometryStore store;
  fill(store, seq.shots);
  RadiometryOptions o = exposuresOnly(TestCurve::Shoulder);
  ASSERT_TRUE(store.solve(o).ok);
  static const testing::RadianceField field(42);
  const testing::Quantiser q(TestCurve::Shoulder);
  testing::SplitMix64 rng(2024);
  std::vector<double> err, nearestErr;
  double worstMs = 0;
  int samples = 0, overlapping = 0;
  for (int k = 0; k < 20; ++k) {
    testing::SyntheticView v;
    v.worldFromCamera = lookRotation(testing::randomDirection(rng), rng.uniform(-0.4, 0.4));
    const Shot s = testing::renderShot(field, v, q, rng);
    Pose p;
    p.orientation = s.reportedRotation;
    const auto t0 = std::chrono::steady_clock::now();
    const ExposureEstimate e = store.estimateExposure(p, s.intrinsics, s.rgb.data(), s.width, s.height);
    worstMs = std::max(worstMs, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_TRUE(e.ok) << e.message;
    samples += e.samples, overlapping += e.overlappingImages;
    const double truth = std::log(s.exposureSeconds / seq.shots[0].exposureSeconds);
    err.push_back(std::abs(std::exp(e.logExposure - store.current().images[0].logExposure - truth) - 1));
    // Naive: the exposure of the stored image whose axis is nearest.
    std::size_t best = 0;
    double bestDot = -2;
    for (std::size_t i = 0; i < seq.shots.size(); ++i) {
      const double d = glm::dot(viewDirection(seq.shots[i].trueRotation), viewDirection(s.trueRotation));
      if (d > bestDot) bestDot = d, best = i;
    }
    nearestErr.push_back(std::abs(seq.shots[best].exposureSeconds / s.exposureSeconds - 1));
  }
  std::printf("estimateExposure of 20 new frames: median %.2f%% max %.2f%% (%.0f samples from %.1f images each, worst %.3f ms); "
              "the nearest stored image's exposure: median %.1f%%\n",
              100 * median(err), 100 * testing::quantile(err, 1.0), samples / 20.0, overlapping / 20.0, worstMs, 100 * median(nearestErr));
  // 3% for every frame: the acceptance bound (one frame against ~8 images, the store's
  // own exposures within ~1%).
  EXPECT_LE(testing::quantile(err, 1.0), 0.03);
  EXPECT_GT(median(nearestErr), 0.03) << "exposure varies with direction: the test can fail";
}

// A worker solves, the main thread's store adopts (issue #16): the adopting store must
// estimate every frame bit for bit as the solving one, with the response solved (the
// eigenproblem) and after a removal, and without itself calling any OpenCV entry point.
TEST(RadiometryStore, AnAdoptedSolveEstimatesExactlyAsTheSolvingStore) {
  const Sequence& seq = lookAround(TestCurve::SCurve, 60);
  RadiometryStore solver, adopter;
  fill(solver, seq.shots);
  fill(adopter, seq.shots);
  ASSERT_TRUE(solver.removeImage(7));
  ASSERT_TRUE(adopter.removeImage(7));
  RadiometryOptions o;  // the response solved from sRGB, as a phone without calibration
  const std::uint64_t before = openCvEntryCount();
  const RadiometryResult r = solver.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.responseSolved) << "the solve this test copies must include the response";
  EXPECT_GT(openCvEntryCount(), before) << "the solve counts as OpenCV work (the count can move)";
  const std::uint64_t afterSolve = openCvEntryCount();
  adopter.adopt(r, SamplingOptions::of(o));
  static const testing::RadianceField field(42);
  const testing::Quantiser q(TestCurve::SCurve);
  testing::SplitMix64 rng(77);
  int compared = 0;
  for (int k = 0; k < 12; ++k) {
    testing::SyntheticView v;
    v.worldFromCamera = lookRotation(testing::randomDirection(rng), rng.uniform(-0.4, 0.4));
    const Shot s = testing::renderShot(field, v, q, rng);
    Pose p;
    p.orientation = s.reportedRotation;
    const ExposureEstimate a = solver.estimateExposure(p, s.intrinsics, s.rgb.data(), s.width, s.height);
    const ExposureEstimate b = adopter.estimateExposure(p, s.intrinsics, s.rgb.data(), s.width, s.height);
    EXPECT_EQ(a.ok, b.ok);
    EXPECT_EQ(a.message, b.message);
    EXPECT_EQ(a.logExposure, b.logExposure) << "frame " << k << ": bit for bit";
    EXPECT_EQ(a.samples, b.samples);
    compared += a.ok ? 1 : 0;
  }
  EXPECT_GE(compared, 8);
  EXPECT_EQ(openCvEntryCount(), afterSolve) << "adopting and estimating call no OpenCV entry point";
  // A store that adopted nothing estimates nothing, and a failed solve adopted fails alike.
  RadiometryResult failed;
  failed.message = "the store is empty";
  adopter.adopt(failed, SamplingOptions::of(o));
  Pose p;
  p.orientation = seq.shots[3].reportedRotation;
  EXPECT_EQ(adopter.estimateExposure(p, seq.shots[3].intrinsics, seq.shots[3].rgb.data(), 64, 48).message, "the last solve failed: the store is empty");
}

// ---- Graph structure, gauges, flat scenes ----

// Flat thumbnails: every pixel of image i has the code of the linear value x_i.
std::vector<std::uint8_t> flatImage(int w, int h, std::array<int, 3> code) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint8_t>(code[i % 3]);
  return out;
}

Intrinsics thumbCamera() {
  Intrinsics k;
  k.width = 64, k.height = 48;
  k.fx = k.fy = 32.0 / std::tan(32.0 * M_PI / 180.0);
  k.cx = 32, k.cy = 24;
  return k;
}

TEST(RadiometryStore, FlatImagesStillGiveExposureRatios) {
  // A uniform scene, radiance 0.5 in every channel: image i (t_i = 0.4 .. 1.6) is one code.
  const ResponseModel srgb = ResponseModel::srgb();
  RadiometryStore store;
  const int n = 6;
  std::vector<double> t, codeValue;
  for (int i = 0; i < n; ++i) {
    t.push_back(0.4 * std::pow(2.0, 0.4 * i));
    const int code = static_cast<int>(std::lround(255 * testing::srgbEncode(0.5 * t.back())));
    codeValue.push_back(code);
    Pose p;
    p.orientation = lookRotation(glm::normalize(glm::dvec3(std::sin(0.2 * i), 0.0, -std::cos(0.2 * i))), 0.0);
    const auto img = flatImage(64, 48, {code, code, code});
    ASSERT_EQ(store.addImage(i, p, thumbCamera(), img.data(), 64, 48), "");
  }
  RadiometryOptions o;
  o.solveResponse = false;
  const RadiometryResult r = store.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  double worst = 0;
  for (int i = 1; i < n; ++i) {
    const double err = std::abs(r.images[static_cast<std::size_t>(i)].logExposure - std::log(t[static_cast<std::size_t>(i)] / t[0]));
    // Tolerance: rounding to a code moves g by at most g'(y) * 0.5 / 255 in each image,
    // plus the sRGB model's own error at those codes (<= 0.04 over 16..240, 0.01 here).
    const double bound = (srgb.logInverseSlope(0, codeValue[0] / 255) + srgb.logInverseSlope(0, codeValue[static_cast<std::size_t>(i)] / 255)) * 0.5 / 255 + 0.01;
    EXPECT_LE(err, bound) << "image " << i;
    worst = std::max(worst, err / bound);
  }
  std::printf("flat images: worst log-ratio error %.2f of its bound (quantisation + model)\n", worst);
}

TEST(RadiometryStore, DisconnectedGroupsOfViewsGetTheirOwnGauge) {
  // Views around the zenith and around the nadir never overlap.
  const Sequence& seq = lookAround(TestCurve::Srgb, 120);
  RadiometryStore store;
  std::vector<std::size_t> up, down;
  for (std::size_t i = 0; i < seq.shots.size(); ++i) {
    const double y = viewDirection(seq.shots[i].trueRotation).y;
    if (y > 0.75) up.push_back(i);
    if (y < -0.75) down.push_back(i);
  }
  ASSERT_GE(up.size(), 5u);
  ASSERT_GE(down.size(), 5u);
  std::vector<std::size_t> order = up;
  order.insert(order.end(), down.begin(), down.end());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Shot& s = seq.shots[order[k]];
    Pose p;
    p.orientation = s.reportedRotation;
    ASSERT_EQ(store.addImage(static_cast<std::int64_t>(order[k]), p, s.intrinsics, s.rgb.data(), 64, 48, 0.0, k < up.size() ? 1 : 2), "");
  }
  RadiometryOptions o = exposuresOnly(TestCurve::Srgb);
  const RadiometryResult r = store.solve(o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.components, 2);
  const ImageExposure& firstDown = r.images[up.size()];
  EXPECT_EQ(firstDown.id, static_cast<std::int64_t>(down[0]));
  EXPECT_EQ(firstDown.component, 1);
  EXPECT_EQ(firstDown.logExposure, 0.0) << "the component's own gauge";
  EXPECT_EQ(r.images[0].logExposure, 0.0);
  double worst = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t ref = k < up.size() ? up[0] : down[0];
    const double truth = std::log(seq.shots[order[k]].exposureSeconds / seq.shots[ref].exposureSeconds);
    worst = std::max(worst, std::abs(std::exp(r.images[k].logExposure - truth) - 1));
  }
  std::printf("two components (%zu up, %zu down): worst ratio error within a component %.2f%%\n", up.size(), down.size(), 100 * worst);
  EXPECT_LE(worst, 0.02);
}

TEST(RadiometryStore, RemovingTheFirstImageMovesTheGaugeToTheNext) {
  const Sequence& seq = lookAround(TestCurve::Srgb, 60, false, 3);
  RadiometryStore store;
  fill(store, seq.shots);
  RadiometryOptions o = exposuresOnly(TestCurve::Srgb);
  const RadiometryResult before = store.solve(o);
  ASSERT_TRUE(before.ok);
  EXPECT_TRUE(store.hasImage(0));
  EXPECT_TRUE(store.removeImage(0));
  EXPECT_FALSE(store.removeImage(0));
  EXPECT_FALSE(store.hasImage(0));
  EXPECT_EQ(store.imageCount(), 59);
  const RadiometryResult after = store.solve(o);
  ASSERT_TRUE(after.ok);
  ASSERT_EQ(after.images[0].id, 1);
  EXPECT_EQ(after.images[0].logExposure, 0.0);
  // The same ratios, now relative to image 1 (the solve lost one image's overlaps: 1%).
  for (std::size_t i = 1; i < after.images.size(); ++i)
    EXPECT_NEAR(after.images[i].logExposure, before.images[i + 1].logExposure - before.images[1].logExposure, 0.01);
}

// ---- Bad input ----

TEST(RadiometryStore, EveryBadInputHasItsMessage) {
  RadiometryStore store;
  const Intrinsics k = thumbCamera();
  const auto grey = flatImage(64, 48, {100, 110, 120});
  Pose p;
  EXPECT_EQ(store.solve().message, "the store is empty");
  EXPECT_FALSE(store.current().ok);
  EXPECT_EQ(store.estimateExposure(p, k, grey.data(), 64, 48).message, "the last solve failed: the store is empty");
  ASSERT_EQ(store.addImage(1, p, k, grey.data(), 64, 48), "");
  EXPECT_EQ(store.solve().message, "fewer than 2 images: exposure ratios need overlapping pairs");
  EXPECT_EQ(store.addImage(1, p, k, grey.data(), 64, 48), "image id 1 is already in the store");
  EXPECT_EQ(store.addImage(2, p, k, nullptr, 64, 48), "thumbnail pixels are missing (null pointer)");
  EXPECT_EQ(store.addImage(2, p, k, grey.data(), 32, 48), "thumbnail is 32x48 but the intrinsics are for 64x48");
  EXPECT_EQ(store.addImage(2, p, k, grey.data(), 4, 48), "thumbnail size 4x48 is outside 8x8..512x512");
  Intrinsics badK = k;
  badK.fx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(store.addImage(2, p, badK, grey.data(), 64, 48), "intrinsics are not a finite pinhole camera with positive focal lengths");
  badK = k;
  badK.fy = -1;
  EXPECT_EQ(store.addImage(2, p, badK, grey.data(), 64, 48), "intrinsics are not a finite pinhole camera with positive focal lengths");
  Pose bad = p;
  bad.orientation.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(store.addImage(2, bad, k, grey.data(), 64, 48), "pose orientation is not a finite unit quaternion");
  bad = p;
  bad.orientation = glm::dquat(2, 0, 0, 0);
  EXPECT_EQ(store.addImage(2, bad, k, grey.data(), 64, 48), "pose orientation is not a finite unit quaternion");
  bad = p;
  bad.position.y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(store.addImage(2, bad, k, grey.data(), 64, 48), "pose position is not finite");
  EXPECT_EQ(store.addImage(2, p, k, grey.data(), 64, 48, -0.01), "known exposure must be 0 (unknown) or a positive finite number of seconds");
  EXPECT_EQ(store.imageCount(), 1) << "refused images are not stored";
  // Two images looking in opposite directions.
  Pose back;
  back.orientation = lookRotation(glm::dvec3(0, 0, 1), 0);
  ASSERT_EQ(store.addImage(2, back, k, grey.data(), 64, 48), "");
  EXPECT_EQ(store.solve().message, "no two images overlap (their optical axes are farther apart than their fields of view)");
  // Overlapping, but all clipped / all black.
  for (int code : {255, 0}) {
    RadiometryStore s;
    const auto img = flatImage(64, 48, {code, code, code});
    Pose q;
    for (int i = 0; i < 4; ++i) {
      q.orientation = lookRotation(glm::normalize(glm::dvec3(0.1 * i, 0, -1)), 0);
      ASSERT_EQ(s.addImage(i, q, k, img.data(), 64, 48), "");
    }
    EXPECT_EQ(s.solve().message,
              "no usable samples: every overlapping pixel is clipped or black (a channel outside codes 6..249) in one of the images");
    EXPECT_EQ(s.estimateExposure(q, k, img.data(), 64, 48).message.rfind("the last solve failed: no usable samples", 0), 0u);
  }
  // Options.
  RadiometryStore s;
  fill(s, lookAround(TestCurve::Srgb, 60, false, 3).shots);
  RadiometryOptions o;
  o.maxSamplesPerPair = 2;
  EXPECT_EQ(s.solve(o).message, "invalid options: maxSamplesPerPair must be 8..4096");
  o = {};
  o.lowCode = 100, o.highCode = 110;
  EXPECT_EQ(s.solve(o).message, "invalid options: lowCode and highCode must satisfy 1 <= lowCode, lowCode + 16 <= highCode <= 254");
  o = {};
  o.prior.a[0][1] = -6.0;
  EXPECT_EQ(s.solve(o).message.rfind("invalid options: prior: response is not monotonic", 0), 0u);
  o = {};
  o.crossGroupWeight = 0;
  EXPECT_EQ(s.solve(o).message, "invalid options: crossGroupWeight must be in (0, 1]");
  // The estimate: a frame that overlaps nothing solved, and bad frames.
  ASSERT_TRUE(s.solve().ok);
  Pose away;
  away.orientation = lookRotation(glm::dvec3(0, 1, 0), 0);
  EXPECT_EQ(s.estimateExposure(bad, k, grey.data(), 64, 48).message, "pose position is not finite");
  EXPECT_EQ(s.estimateExposure(p, k, grey.data(), 64, 24).message, "thumbnail is 64x24 but the intrinsics are for 64x48");
  RadiometryStore downOnly;
  {
    const auto& shots = lookAround(TestCurve::Srgb, 60, false, 3).shots;
    std::vector<Shot> down;
    for (const auto& sh : shots)
      if (viewDirection(sh.trueRotation).y < -0.6) down.push_back(sh);
    fill(downOnly, down);
  }
  ASSERT_TRUE(downOnly.solve().ok);
  EXPECT_EQ(downOnly.estimateExposure(away, k, grey.data(), 64, 48).message, "the frame overlaps no solved image");
}

TEST(RadiometryStore, GarbageNeverCrashesAndNeverReturnsANonMonotonicResponse) {
  testing::SplitMix64 rng(77);
  int refused = 0, solved = 0, failed = 0, estimates = 0;
  for (int round = 0; round < 12; ++round) {
    RadiometryStore store;
    const int n = 2 + static_cast<int>(rng.uniform(0, 30));
    for (int i = 0; i < n; ++i) {
      const int w = rng.uniform() < 0.9 ? 64 : static_cast<int>(rng.uniform(1, 600));
      const int h = rng.uniform() < 0.9 ? 48 : static_cast<int>(rng.uniform(1, 600));
      std::vector<std::uint8_t> pixels(static_cast<std::size_t>(std::max(w, 1) * std::max(h, 1) * 3));
      for (auto& v : pixels) v = static_cast<std::uint8_t>(rng.next() & 0xFF);
      Intrinsics k = thumbCamera();
      if (rng.uniform() < 0.1) k.fx = rng.uniform() < 0.5 ? std::numeric_limits<double>::quiet_NaN() : -3.0;
      Pose p;
      p.orientation = glm::normalize(glm::dquat(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
      if (rng.uniform() < 0.1) p.orientation.w = std::numeric_limits<double>::quiet_NaN();
      if (rng.uniform() < 0.05) p.orientation = glm::dquat(0, 0, 0, 0);
      const std::int64_t id = static_cast<std::int64_t>(rng.uniform(0, 40));  // duplicates happen
      const double t = rng.uniform() < 0.2 ? rng.uniform(-1, 1) : 0.0;
      const std::string e = store.addImage(id, p, k, pixels.data(), w, h, t, static_cast<int>(rng.uniform(0, 3)));
      refused += !e.empty();
    }
    RadiometryOptions o;
    o.solveResponse = rng.uniform() < 0.7;
    o.robust = rng.uniform() < 0.8;
    o.maxSamplesPerPair = 8 + static_cast<int>(rng.uniform(0, 200));
    o.minExposureSpanStops = rng.uniform(0, 2);
    const RadiometryResult r = store.solve(o);
    if (r.ok) {
      ++solved;
      EXPECT_EQ(r.response.checkMonotonic(), "");
      for (const auto& im : r.images) EXPECT_TRUE(std::isfinite(im.logExposure));
    } else {
      ++failed;
      EXPECT_FALSE(r.message.empty());
    }
    std::vector<std::uint8_t> frame(64 * 48 * 3);
    for (auto& v : frame) v = static_cast<std::uint8_t>(rng.next() & 0xFF);
    Pose p;
    p.orientation = glm::normalize(glm::dquat(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
    const ExposureEstimate e = store.estimateExposure(p, thumbCamera(), frame.data(), 64, 48);
    if (e.ok) {
      ++estimates;
      EXPECT_TRUE(std::isfinite(e.logExposure));
    } else {
      EXPECT_FALSE(e.message.empty());
    }
  }
  std::printf("garbage: %d images refused, %d solves ok, %d refused with a message, %d estimates ok\n", refused, solved, failed, estimates);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace lumicap
