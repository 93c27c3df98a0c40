// Clipped light sources (clipped_sources.h) against maps with a known source: a sun of
// the Buie sunshape over a sky floor, rendered by brute-force supersampling (its own
// code, not the estimator's), clipped at a known level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "lumicap/clipped_sources.h"
#include "lumicap/cube_faces.h"

namespace lumicap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 64;

struct TestMap {
  std::vector<float> rgba;
  std::vector<std::uint8_t> clipped;
  std::vector<double> omega;  // per texel
  std::vector<glm::dvec3> dir;
};

// floor + sun x Buie(theta) per channel, each texel the mean over 24 x 24 sub-samples
// (4 x 4 beyond 12 degrees of the sun, where the aureole is smooth at a texel's scale)
// weighted by their solid angle; then clipped at `clip` per channel.
TestMap sunMap(const glm::dvec3& sunDir, const glm::dvec3& discRadiance, const glm::dvec3& floor, double clip, double chi) {
  TestMap m;
  const int count = 6 * kN * kN;
  m.rgba.assign(static_cast<std::size_t>(count) * 4, 0.0f);
  m.clipped.assign(static_cast<std::size_t>(count), 0);
  m.omega.resize(static_cast<std::size_t>(count));
  m.dir.resize(static_cast<std::size_t>(count));
  const glm::dvec3 c = glm::normalize(sunDir);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const auto k = static_cast<std::size_t>((f * kN + j) * kN + i);
        const glm::dvec3 centre = glm::normalize(cubeFaceDirection(f, (2.0 * i + 1) / kN - 1, (2.0 * j + 1) / kN - 1));
        const int sub = glm::dot(centre, c) > std::cos(12 * kPi / 180) ? 24 : 4;
        double sum = 0, w = 0;
        for (int b = 0; b < sub; ++b)
          for (int a = 0; a < sub; ++a) {
            const glm::dvec3 p = cubeFaceDirection(f, (2.0 * i + (a + 0.5) * 2.0 / sub) / kN - 1, (2.0 * j + (b + 0.5) * 2.0 / sub) / kN - 1);
            const double l2 = glm::dot(p, p), dw = 1.0 / (l2 * std::sqrt(l2));
            sum += dw * buieSunshape(std::acos(std::min(1.0, glm::dot(p, c) / std::sqrt(l2))) * 1e3, chi);
            w += dw;
          }
        const double s0 = 2.0 * i / kN - 1, t0 = 2.0 * j / kN - 1;
        m.omega[k] = cubeFaceSolidAngle(s0, t0, s0 + 2.0 / kN, t0 + 2.0 / kN);
        m.dir[k] = glm::normalize(cubeFaceDirection(f, (2.0 * i + 1) / kN - 1, (2.0 * j + 1) / kN - 1));
        for (int ch = 0; ch < 3; ++ch) {
          const double v = floor[ch] + discRadiance[ch] * sum / w;
          m.rgba[k * 4 + static_cast<std::size_t>(ch)] = static_cast<float>(std::min(v, clip));
          if (v > clip) m.clipped[k] |= static_cast<std::uint8_t>(1u << ch);
        }
        m.rgba[k * 4 + 3] = 1.0f;
      }
  return m;
}

glm::dvec3 energyOf(const std::vector<float>& rgba, const TestMap& m) {
  glm::dvec3 e(0.0);
  for (std::size_t k = 0; k < m.omega.size(); ++k)
    if (m.clipped[k]) for (int c = 0; c < 3; ++c) e[c] += m.omega[k] * rgba[k * 4 + static_cast<std::size_t>(c)];
  return e;
}

double angleDegrees(const glm::dvec3& a, const glm::dvec3& b) { return std::acos(std::min(1.0, glm::dot(glm::normalize(a), glm::normalize(b)))) * 180.0 / kPi; }

TEST(BuieSunshape, ContinuousAtTheDiscEdgeAndFallingInTheAureole) {
  // Buie et al. 2003 fig. 3: the aureole at the disc edge is far below the disc (a step),
  // and it falls monotonically with angle.
  EXPECT_NEAR(buieSunshape(0.0, 0.05), 1.0, 1e-12);
  EXPECT_LT(buieSunshape(4.66, 0.05), 0.1 * buieSunshape(4.64, 0.05));
  EXPECT_GT(buieSunshape(10.0, 0.05), buieSunshape(20.0, 0.05));
  // chi is the aureole's share of the energy within 43.6 mrad: integrate to check it
  // (Buie's fit of kappa and gamma to chi is approximate; within 25% from 0.05 to 0.2).
  for (const double chi : {0.05, 0.1, 0.2}) {
    double disc = 0, aureole = 0;
    for (int s = 0; s < 200000; ++s) {
      const double theta = (s + 0.5) * 43.6 / 200000, dA = 2 * kPi * theta * 43.6 / 200000;
      (theta <= 4.65 ? disc : aureole) += buieSunshape(theta, chi) * dA;
    }
    EXPECT_NEAR(aureole / (disc + aureole), chi, 0.25 * chi) << "chi " << chi;  // Buie's fit is approximate
  }
}

TEST(ClippedSources, AnUnclippedMapIsLeftUnchangedBitForBit) {
  TestMap m = sunMap({0.3, 0.5, -0.8}, {2e4, 1.8e4, 1.5e4}, {2.0, 2.5, 3.0}, 1e9, 0.05);
  const std::vector<float> before = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  EXPECT_TRUE(sources.empty());
  EXPECT_EQ(before, m.rgba);
}

TEST(ClippedSources, RecoversADiscWithItsAureoleClippedAtAKnownLevel) {
  // A disc 5e4 times the sky's floor, clipped at 100 times the floor: the aureole clips
  // out to about 0.6 degrees; the estimator sees only what lies beyond.
  const glm::dvec3 sunDir = glm::normalize(glm::dvec3(0.37, 0.42, -0.83));
  const glm::dvec3 disc(1.2e5, 1.0e5, 0.8e5), floor(2.0, 2.2, 2.6);
  const double clip = 200.0;
  TestMap truth = sunMap(sunDir, disc, floor, 1e30, 0.05);
  TestMap m = sunMap(sunDir, disc, floor, clip, 0.05);
  truth.clipped = m.clipped;  // the same region
  const std::vector<float> measured = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  const ClippedSource& s = sources[0];
  EXPECT_TRUE(s.modelled) << s.note;
  // Direction: within 0.2 degrees (a texel is 1.4 degrees at 64 px): the centre is
  // searched for the best fit of the steep aureole.
  EXPECT_LT(angleDegrees(s.direction, sunDir), 0.2);
  // Solid angle: the clipped texels, as measured.
  double omega = 0;
  for (std::size_t k = 0; k < m.omega.size(); ++k) omega += m.clipped[k] ? m.omega[k] : 0.0;
  EXPECT_NEAR(s.regionSolidAngle, omega, 1e-12);
  // Radiance: the disc's and the region's energy within 5% (the surround fitted is
  // narrow, 2.5 texels here, chosen for real aureoles; over 4 degrees this map was
  // recovered within 1%, a real sun twice too bright); the measured map held under a
  // tenth of it.
  const glm::dvec3 trueEnergy = energyOf(truth.rgba, truth), gotEnergy = energyOf(m.rgba, truth), before = energyOf(measured, truth);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(s.discRadiance[c] / disc[c], 1.0, 0.05) << "channel " << c;
    EXPECT_NEAR(gotEnergy[c] / trueEnergy[c], 1.0, 0.05) << "channel " << c;
    EXPECT_LT(before[c] / trueEnergy[c], 0.1) << "channel " << c;
    EXPECT_NEAR(s.energy[c], gotEnergy[c], 1e-6 * gotEnergy[c]);
  }
  // Only clipped texels changed, none lowered; a changed texel's coverage is 0 (not data).
  for (std::size_t k = 0; k < m.omega.size(); ++k) {
    bool changed = false;
    for (int c = 0; c < 3; ++c) {
      const std::size_t q = k * 4 + static_cast<std::size_t>(c);
      if (!(m.clipped[k] & (1u << c))) EXPECT_EQ(m.rgba[q], measured[q]);
      else EXPECT_GE(m.rgba[q], measured[q]);
      changed = changed || m.rgba[q] != measured[q];
    }
    EXPECT_EQ(m.rgba[k * 4 + 3], changed ? 0.0f : measured[k * 4 + 3]);
  }
}

TEST(ClippedSources, FindsOneRegionAcrossACubeCorner) {
  // The sun on the corner of +X, +Y and +Z: its clipped texels lie on three faces. (As
  // bright as the sun above: one ten times dimmer, clipped at 200, clips only its disc,
  // and its aureole is down to the sky's level half a texel out, which the aureole gate
  // refuses; real suns are 1e5 times their sky.)
  const glm::dvec3 sunDir = glm::normalize(glm::dvec3(1.0, 1.0, 1.0));
  TestMap m = sunMap(sunDir, {1.2e5, 1.2e5, 1.2e5}, {2, 2, 2}, 200.0, 0.05);
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_LT(angleDegrees(sources[0].direction, sunDir), 0.05);
  EXPECT_TRUE(sources[0].modelled) << sources[0].note;
}

TEST(ClippedSources, AnExtendedRegionKeepsItsLowerBound) {
  // A clipped window 20 degrees wide: no disc model; the values stay as measured.
  TestMap m = sunMap({0, 0, -1}, {0, 0, 0}, {1, 1, 1}, 1e9, 0.05);
  for (std::size_t k = 0; k < m.omega.size(); ++k)
    if (glm::dot(m.dir[k], glm::dvec3(0, 0, -1)) > std::cos(10 * kPi / 180)) {
      m.clipped[k] = 7;
      for (int c = 0; c < 3; ++c) m.rgba[k * 4 + static_cast<std::size_t>(c)] = 50.0f;
    }
  const std::vector<float> before = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_FALSE(sources[0].modelled);
  EXPECT_EQ(before, m.rgba);
}

TEST(ClippedSources, AClippedSpotWithoutAnAureoleIsNotMadeASun) {
  // A sky rising linearly towards one direction (a glow, no disc), clipped at its top:
  // its surround is no sunshape, so the clip level stays.
  TestMap m = sunMap({0, 1, 0}, {0, 0, 0}, {1, 1, 1}, 1e9, 0.05);
  const glm::dvec3 glow = glm::normalize(glm::dvec3(0.3, 0.2, -0.9));
  for (std::size_t k = 0; k < m.omega.size(); ++k) {
    const double v = 5.0 + 40.0 * std::max(0.0, glm::dot(m.dir[k], glow));
    for (int c = 0; c < 3; ++c) m.rgba[k * 4 + static_cast<std::size_t>(c)] = static_cast<float>(std::min(v, 44.95));
    m.clipped[k] = v > 44.95 ? 7 : 0;
  }
  const std::vector<float> before = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_FALSE(sources[0].modelled) << sources[0].note;
  EXPECT_NE(sources[0].note.find("no aureole"), std::string::npos) << sources[0].note;  // rejected by the gate, not by size
  EXPECT_EQ(before, m.rgba);
}

TEST(ClippedSources, APatchyClippedRegionIsNotMadeASun) {
  // The eval's false suns (npm run eval: lebombo, kiara's dawn): a bright area whose
  // texels were clipped only where no short exposure reached, interleaved with texels
  // measured unclipped. Here a Buie sun clipped low (a region several texels wide, which
  // the estimator models when solid: checked first), then every other texel of it seen
  // unclipped (a checkerboard): one region (gaps of one texel are bridged) of solidity
  // about one half, refused by that gate and left as measured.
  const glm::dvec3 sunDir = glm::normalize(glm::dvec3(0.37, 0.42, -0.83));
  const glm::dvec3 disc(1.2e6, 1.0e6, 0.8e6), floor(2.0, 2.2, 2.6);
  const double clip = 100.0;  // clipped out to about 2.2 degrees (Buie, chi 0.05)
  TestMap solid = sunMap(sunDir, disc, floor, clip, 0.05);
  TestMap truth = sunMap(sunDir, disc, floor, 1e30, 0.05);
  const auto solidSources = estimateClippedSources({kN, solid.rgba.data(), solid.clipped.data()});
  ASSERT_EQ(solidSources.size(), 1u);
  ASSERT_TRUE(solidSources[0].modelled) << solidSources[0].note;
  EXPECT_GT(solidSources[0].solidity, 0.8);
  TestMap m = sunMap(sunDir, disc, floor, clip, 0.05);
  int clippedTexels = 0;
  for (std::size_t k = 0; k < m.omega.size(); ++k) {
    if (!m.clipped[k]) continue;
    const std::size_t t = k % (kN * kN);
    if ((t % kN + t / kN) % 2 == 1) {
      m.clipped[k] = 0;
      for (int c = 0; c < 3; ++c) m.rgba[k * 4 + static_cast<std::size_t>(c)] = truth.rgba[k * 4 + static_cast<std::size_t>(c)];
    } else {
      ++clippedTexels;
    }
  }
  ASSERT_GE(clippedTexels, 4);  // a region, not a texel: solidity can tell
  const std::vector<float> before = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_FALSE(sources[0].modelled);
  EXPECT_LT(sources[0].solidity, 0.6);
  EXPECT_NE(sources[0].note.find("patchy"), std::string::npos) << sources[0].note;
  EXPECT_EQ(before, m.rgba);
}

TEST(ClippedSources, AClippedSpotWhoseEdgeIsMostlySkyIsNotMadeASun) {
  // A faint disc over a bright sky, clipped at 1.4 times the sky: at the region's edge
  // the aureole is under half of what is measured there (the rest is sky). A clipped sun
  // shows the opposite: at the clip boundary its aureole dwarfs the sky (rooitou_park in
  // npm run eval: 0.84-0.94 of the first ring; the false sources 0.25-0.5).
  const glm::dvec3 sunDir = glm::normalize(glm::dvec3(-0.5, 0.3, 0.81));
  TestMap m = sunMap(sunDir, {3e3, 3e3, 3e3}, {10, 10, 10}, 14.0, 0.05);
  const std::vector<float> before = m.rgba;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_FALSE(sources[0].modelled) << sources[0].note;
  EXPECT_LT(sources[0].aureoleShare, 0.6);
  EXPECT_NE(sources[0].note.find("no aureole"), std::string::npos) << sources[0].note;
  EXPECT_EQ(before, m.rgba);
}

TEST(ClippedSources, KeepsTexelsBelowTheHalfFloatCapWithTheEnergy) {
  // A disc bright enough that its texel would overflow half floats: the energy is spread.
  const glm::dvec3 sunDir = glm::normalize(glm::dvec3(-0.2, 0.6, 0.77));
  const glm::dvec3 disc(1e6, 1e6, 1e6), floor(2, 2, 2);
  TestMap truth = sunMap(sunDir, disc, floor, 1e30, 0.05);
  TestMap m = sunMap(sunDir, disc, floor, 200.0, 0.05);
  truth.clipped = m.clipped;
  ClippedSourceOptions o;
  const auto sources = estimateClippedSources({kN, m.rgba.data(), m.clipped.data()}, o);
  ASSERT_EQ(sources.size(), 1u);
  for (std::size_t q = 0; q < m.rgba.size(); ++q) EXPECT_LE(m.rgba[q], o.maxTexelRadiance);
  // Energy within 10 degrees of the sun (the spread reaches beyond the clipped texels).
  for (std::size_t k = 0; k < m.omega.size(); ++k) truth.clipped[k] = glm::dot(m.dir[k], sunDir) > std::cos(10 * kPi / 180) ? 7 : 0;
  const glm::dvec3 trueEnergy = energyOf(truth.rgba, truth), gotEnergy = energyOf(m.rgba, truth);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(gotEnergy[c] / trueEnergy[c], 1.0, 0.03) << "channel " << c;  // the brighter disc fits to 2%
}

}  // namespace
}  // namespace lumicap
