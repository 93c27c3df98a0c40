// The horizontal probe grid (thesis 3.3.2, figures 3.1-3.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "lumicap/probe_grid.h"
#include "test_pattern.h"

namespace lumicap {
namespace {

TEST(ProbeGrid, FirstFrameAnchorsProbeZeroAtItsPositionAndHeight) {
  ProbeGrid g;  // d = 2, r = 0.5
  const auto first = g.locate({3.25, 1.4, -7.5});
  EXPECT_TRUE(first.created);
  EXPECT_EQ(first.probe, 0);
  EXPECT_TRUE(first.inRadius);
  EXPECT_DOUBLE_EQ(first.horizontalDistance, 0.0);
  EXPECT_EQ(g.site(0).centre, glm::dvec3(3.25, 1.4, -7.5));
  // Vertical movement is ignored for assignment and does not move the probe.
  const auto up = g.locate({3.25, 2.9, -7.5});
  EXPECT_FALSE(up.created);
  EXPECT_TRUE(up.inRadius);
  EXPECT_EQ(g.site(0).centre.y, 1.4);
}

TEST(ProbeGrid, CaptureRadiusBoundaryIsInclusive) {
  ProbeGrid g({2.0, 0.5});
  g.locate({0, 0, 0});
  EXPECT_TRUE(g.locate({0.5, 0, 0}).inRadius);
  EXPECT_TRUE(g.locate({0.3, 0, 0.4}).inRadius);  // exactly 0.5 m
  EXPECT_FALSE(g.locate({0.5 + 1e-9, 0, 0}).inRadius);
  EXPECT_EQ(g.probeCount(), 1);
}

TEST(ProbeGrid, FramesBetweenProbesAreNotAssignedButEnteringACellCreatesItsProbe) {
  ProbeGrid g({2.0, 0.5});
  g.locate({0, 1.0, 0});
  // 0.9 m: still cell 0, outside r: not assigned.
  const auto gap = g.locate({0.9, 1.0, 0});
  EXPECT_EQ(gap.probe, 0);
  EXPECT_FALSE(gap.inRadius);
  // Crossing x = 1.0 enters cell (1, 0): a probe is initialised there (figure 3.2),
  // at the height of the frame that entered, but this frame is 0.9 m from its centre.
  const auto enter = g.locate({1.1, 1.2, 0});
  EXPECT_TRUE(enter.created);
  EXPECT_EQ(enter.probe, 1);
  EXPECT_FALSE(enter.inRadius);
  EXPECT_EQ(g.site(1).centre, glm::dvec3(2.0, 1.2, 0.0));
  EXPECT_TRUE(g.locate({1.6, 1.0, 0.1}).inRadius);
  // The exact half-way point belongs to the cell in the positive direction.
  EXPECT_EQ(g.cellOf({1.0, 0, 0}).i, 1);
  EXPECT_EQ(g.cellOf({-1.0, 0, 0}).i, 0);
}

TEST(ProbeGrid, NegativeCoordinatesAndBothAxes) {
  ProbeGrid g({2.0, 1.0});
  g.locate({0, 0, 0});
  const auto a = g.locate({-2.2, 0, -3.9});
  EXPECT_TRUE(a.created);
  EXPECT_EQ(g.site(a.probe).cell, (GridCell{-1, -2}));
  EXPECT_EQ(g.site(a.probe).centre.x, -2.0);
  EXPECT_EQ(g.site(a.probe).centre.z, -4.0);
  EXPECT_TRUE(a.inRadius);  // 0.2236 m
  EXPECT_NEAR(a.horizontalDistance, std::hypot(0.2, 0.1), 1e-12);
}

TEST(ProbeGrid, OneKilometreWalkIsSparse) {
  ProbeGrid g;
  std::set<std::pair<int, int>> cells;  // independent count: cells by rounding
  for (int step = 0; step <= 100000; ++step) {
    const double s = step * 0.01;  // 1 km in 1 cm steps with a sideways wobble
    const glm::dvec3 p(s, 1.6, 3.0 * std::sin(s / 20.0));
    g.locate(p);
    cells.insert({static_cast<int>(std::floor(p.x / 2.0 + 0.5)), static_cast<int>(std::floor(p.z / 2.0 + 0.5))});
  }
  EXPECT_EQ(static_cast<std::size_t>(g.probeCount()), cells.size());
  EXPECT_LT(g.probeCount(), 2000);  // a dense 1 km x 6 m grid would be ~1500 cells wide: sparse storage holds only visited
}

TEST(ProbeGrid, NearestProbesMatchBruteForce) {
  testing::SplitMix64 rng(9);
  ProbeGrid g({1.5, 0.5});
  g.locate({0, 0, 0});
  for (int i = 0; i < 300; ++i) g.locate({rng.uniform(-40, 40), 0, rng.uniform(-40, 40)});
  for (int q = 0; q < 300; ++q) {
    const glm::dvec3 p(rng.uniform(-120, 120), 0, rng.uniform(-120, 120));
    const int k = 1 + static_cast<int>(rng.uniform(0, 6));
    std::vector<ProbeDistance> brute;
    for (int i = 0; i < g.probeCount(); ++i)
      brute.push_back({i, std::hypot(p.x - g.site(i).centre.x, p.z - g.site(i).centre.z)});
    std::sort(brute.begin(), brute.end(), [](auto& a, auto& b) {
      return a.horizontalDistance < b.horizontalDistance || (a.horizontalDistance == b.horizontalDistance && a.probe < b.probe);
    });
    const auto got = g.nearestProbes(p, k);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      EXPECT_EQ(got[static_cast<std::size_t>(i)].probe, brute[static_cast<std::size_t>(i)].probe) << "query " << q << " rank " << i;
      EXPECT_DOUBLE_EQ(got[static_cast<std::size_t>(i)].horizontalDistance, brute[static_cast<std::size_t>(i)].horizontalDistance);
    }
  }
  EXPECT_TRUE(ProbeGrid().nearestProbes({0, 0, 0}, 3).empty());
}

TEST(ProbeGrid, HugeCoordinatesKeepMillimetrePrecision) {
  ProbeGrid g({2.0, 0.5});
  const glm::dvec3 start(1e6, 0.0, -1e6);
  g.locate(start);
  const auto near = g.locate(start + glm::dvec3(0.3, 0, 0.399));
  EXPECT_TRUE(near.inRadius);
  EXPECT_NEAR(near.horizontalDistance, std::hypot(0.3, 0.399), 1e-9);  // doubles at 1e6 m: ~1e-10 m
  EXPECT_FALSE(g.locate(start + glm::dvec3(0.3, 0, 0.401)).inRadius);
  const auto far = g.locate(start + glm::dvec3(2.001, 0, 0));
  EXPECT_TRUE(far.created);
  EXPECT_NEAR(far.horizontalDistance, 0.001, 1e-9);
  // A query far from every probe costs rings up to the box only (no loop over a
  // 5e5-cell ring): it answers at once.
  EXPECT_EQ(g.nearestProbes({-1e6, 0, 1e6}, 1).size(), 1u);
}

}  // namespace
}  // namespace lumicap
