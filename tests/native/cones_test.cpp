// The 54 direction cones (thesis 3.3.2, figure 3.5).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <glm/geometric.hpp>

#include "lumicap/cube_faces.h"
#include "lumicap/direction_cones.h"
#include "lumicap/frame.h"
#include "test_pattern.h"

namespace lumicap {
namespace {

int dominantFace(const glm::dvec3& d) {
  const glm::dvec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x > 0 ? 0 : 1;
  if (a.y >= a.z) return d.y > 0 ? 2 : 3;
  return d.z > 0 ? 4 : 5;
}

TEST(Cones, FiftyFourUnitDirectionsNinePerFace) {
  const auto& dirs = coneDirections();
  std::array<int, 6> perFace{};
  for (int i = 0; i < kConeCount; ++i) {
    const auto& d = dirs[static_cast<std::size_t>(i)];
    EXPECT_NEAR(glm::length(d), 1.0, 1e-15);
    EXPECT_EQ(dominantFace(d), i / 9) << "cone " << i;
    perFace[static_cast<std::size_t>(dominantFace(d))]++;
    for (int j = 0; j < i; ++j) EXPECT_LT(glm::dot(d, dirs[static_cast<std::size_t>(j)]), 1.0 - 1e-6) << i << " equals " << j;
  }
  for (int n : perFace) EXPECT_EQ(n, 9);
  // Face centres are the cube axes.
  EXPECT_NEAR(dirs[4].x, 1.0, 1e-15);
  EXPECT_NEAR(dirs[9 * 2 + 4].y, 1.0, 1e-15);
}

TEST(Cones, SymmetricUnderAllTwentyFourCubeRotations) {
  // The rotation group of the cube: signed permutation matrices with determinant +1.
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const auto& dirs = coneDirections();
  int rotations = 0;
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      glm::dmat3 m(0.0);
      for (int r = 0; r < 3; ++r) m[p[r]][r] = (signs >> r) & 1 ? -1.0 : 1.0;  // column p[r], row r
      if (glm::determinant(m) < 0) continue;
      ++rotations;
      for (const auto& d : dirs) {
        const glm::dvec3 rd = m * d;
        double best = -2;
        for (const auto& e : dirs) best = std::max(best, glm::dot(rd, e));
        EXPECT_NEAR(best, 1.0, 1e-12);
      }
    }
  EXPECT_EQ(rotations, 24);
}

// The farthest point from every centre is equidistant from a face's centre cone C,
// an edge-middle cone E and a corner cone K (face coordinates 0 and +-2/3). Solving
// x.C = x.E = x.K with x = (1, x2, x3) gives x2 = (sqrt(13) - 3) / 2 and
// x3 = (sqrt(17) - sqrt(13)) / 2, so cos(radius) = 1 / sqrt(1 + x2^2 + x3^2):
// 21.717 degrees.
double analyticCoveringRadius() {
  const double x2 = (std::sqrt(13.0) - 3.0) / 2.0, x3 = (std::sqrt(17.0) - std::sqrt(13.0)) / 2.0;
  return std::acos(1.0 / std::sqrt(1.0 + x2 * x2 + x3 * x3));
}

TEST(Cones, CoveringRadiusMatchesTheAnalyticValueAndADenseSample) {
  EXPECT_NEAR(coneCoveringRadius(), analyticCoveringRadius(), 1e-12);
  EXPECT_NEAR(coneCoveringRadius() * 180.0 / M_PI, 21.717, 1e-3);
  // Dense Fibonacci sample of 400k directions: spacing about 0.32 degrees, so the
  // sampled maximum lies within that of the true one and never above it.
  const int n = 400000;
  const auto& dirs = coneDirections();
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - y * y), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const glm::dvec3 d(r * std::cos(phi), y, r * std::sin(phi));
    double best = -2;
    for (const auto& c : dirs) best = std::max(best, glm::dot(d, c));
    worst = std::max(worst, std::acos(std::min(best, 1.0)));
  }
  std::printf("covering radius: analytic %.6f deg, dense sample %.6f deg\n", analyticCoveringRadius() * 180 / M_PI, worst * 180 / M_PI);
  EXPECT_LE(worst, analyticCoveringRadius() + 1e-12);
  EXPECT_GT(worst, analyticCoveringRadius() - 0.32 * M_PI / 180.0);
}

TEST(Cones, ClassificationMatchesBruteForceForRandomOrientationsWithRoll) {
  testing::SplitMix64 rng(5);
  const double reach = defaultReachAngle();
  int inside = 0;
  for (int n = 0; n < 20000; ++n) {
    const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * M_PI), roll = rng.uniform(-M_PI, M_PI);
    const glm::dvec3 dir(std::sqrt(1 - z * z) * std::cos(phi), z, std::sqrt(1 - z * z) * std::sin(phi));
    const glm::dquat q = lookRotation(dir, roll);
    // Brute force: smallest angle over all cones, in degrees of the acos.
    int best = -1;
    double bestAngle = 10;
    for (int c = 0; c < kConeCount; ++c) {
      const double a = std::acos(std::clamp(glm::dot(dir, coneDirections()[static_cast<std::size_t>(c)]), -1.0, 1.0));
      if (a < bestAngle) bestAngle = a, best = c;
    }
    const int expected = bestAngle < reach ? best : -1;
    ASSERT_EQ(classifyDirection(viewDirection(q), reach), expected) << "direction " << n;
    // Roll does not matter: the same direction with another roll lands in the same cone.
    ASSERT_EQ(classifyDirection(viewDirection(lookRotation(dir, roll + 1.234)), reach), expected);
    inside += expected >= 0;
  }
  // The coverage tool measured 94.8% usable at 18 degrees.
  EXPECT_NEAR(inside / 20000.0, 0.948, 0.01);
}

TEST(Cones, BoundaryIsStrictlyBelowTheReachAngle) {
  const double reach = 10.0 * M_PI / 180.0;
  const glm::dvec3 c = coneDirections()[4];  // +X face centre
  for (double off : {-1e-9, 1e-9}) {
    // Tilt towards +Y/+Z between cones so cone 4 stays the nearest.
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0, 1, 1));
    const glm::dvec3 tilted = glm::angleAxis(reach + off, glm::normalize(glm::cross(c, axis))) * c;
    EXPECT_NEAR(angleToCone(tilted, 4), reach + off, 1e-12);
    EXPECT_EQ(classifyDirection(tilted, reach), off < 0 ? 4 : -1);
  }
  EXPECT_EQ(classifyDirection(glm::dvec3(0.0), reach), -1) << "zero direction";
}

TEST(CubeFaces, FaceSolidAnglesSumToTheSphere) {
  double total = 0;
  for (int f = 0; f < 6; ++f) total += cubeFaceSolidAngle(-1, -1, 1, 1);
  EXPECT_NEAR(total, 4 * M_PI, 1e-12);
  // Brute-force check of one off-centre rectangle: integrate dA / r^3 on the plane.
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double s = 0.2 + 0.5 * (i + 0.5) / n, t = -0.9 + 0.3 * (j + 0.5) / n;
      sum += (0.5 / n) * (0.3 / n) / std::pow(s * s + t * t + 1.0, 1.5);
    }
  EXPECT_NEAR(cubeFaceSolidAngle(0.2, -0.9, 0.7, -0.6), sum, 1e-8);
}

}  // namespace
}  // namespace lumicap
