// Measures the reach-angle trade-off of the 54 direction cones (thesis 3.3.2) for a
// phone camera: 640x480, 64 degrees horizontal FOV, uniformly random view direction
// and roll. For each reach angle it prints
//   usable:   the fraction of view directions that fall inside some cone (frames the
//             scheduler can use at all);
//   cell p05 / mean: how much of the cone's cell (the directions nearest to that cone,
//             i.e. what the cone is responsible for filling) an accepted image covers.
// A larger reach accepts more frames but lets off-centre images into a cone, which
// leaves parts of its cell uncovered. Run: build/native/lumicap_cone_coverage
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "lumicap/direction_cones.h"
#include "lumicap/frame.h"

using namespace lumicap;

namespace {

glm::dvec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  glm::dvec3 v;
  do v = {n(rng), n(rng), n(rng)};
  while (glm::length(v) < 1e-9);
  return glm::normalize(v);
}

}  // namespace

int main() {
  const int width = 640, height = 480;
  const double fx = (width / 2.0) / std::tan(32.0 * M_PI / 180.0);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 2.0 * M_PI);

  // Dense sphere samples assigned to their nearest cone: the cells.
  const int kCellSamples = 200000;
  std::vector<std::vector<glm::dvec3>> cells(kConeCount);
  for (int i = 0; i < kCellSamples; ++i) {
    const auto w = randomUnit(rng);
    cells[static_cast<std::size_t>(classifyDirection(w, M_PI))].push_back(w);
  }

  std::printf("covering radius of the layout: %.3f deg\n", coneCoveringRadius() * 180.0 / M_PI);
  std::printf("%8s %8s %10s %10s\n", "reach", "usable", "cell p05", "cell mean");
  const int kViews = 40000;
  std::vector<glm::dvec3> views(kViews);
  std::vector<double> rolls(kViews);
  for (int i = 0; i < kViews; ++i) views[static_cast<std::size_t>(i)] = randomUnit(rng), rolls[static_cast<std::size_t>(i)] = uni(rng);

  const double maxDeg = coneCoveringRadius() * 180.0 / M_PI;
  std::vector<double> reaches = {5, 8, 10, 12, 14, 16, 18, 20, 22, maxDeg + 1e-6};
  for (double reachDeg : reaches) {
    const double reach = reachDeg * M_PI / 180.0;
    int usable = 0;
    std::vector<double> fractions;
    for (int i = 0; i < kViews; ++i) {
      const auto& v = views[static_cast<std::size_t>(i)];
      const int cone = classifyDirection(v, reach);
      if (cone < 0) continue;
      ++usable;
      if (fractions.size() >= 4000) continue;  // enough for the cell statistics
      const glm::dquat cameraFromWorld = glm::inverse(lookRotation(v, rolls[static_cast<std::size_t>(i)]));
      const auto& cell = cells[static_cast<std::size_t>(cone)];
      int inside = 0;
      for (const auto& w : cell) {
        const glm::dvec3 c = cameraFromWorld * w;
        if (c.z >= 0) continue;
        const double u = width / 2.0 + fx * c.x / -c.z, vpx = height / 2.0 - fx * c.y / -c.z;
        if (u >= 0 && u < width && vpx >= 0 && vpx < height) ++inside;
      }
      fractions.push_back(static_cast<double>(inside) / static_cast<double>(cell.size()));
    }
    std::sort(fractions.begin(), fractions.end());
    double mean = 0;
    for (double f : fractions) mean += f;
    mean /= static_cast<double>(std::max<std::size_t>(fractions.size(), 1));
    const double p05 = fractions.empty() ? 0.0 : fractions[fractions.size() / 20];
    std::printf("%8.2f %8.3f %10.3f %10.3f\n", reachDeg, static_cast<double>(usable) / kViews, p05, mean);
  }
  return 0;
}
