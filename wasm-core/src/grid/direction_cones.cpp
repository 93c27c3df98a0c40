#include "lumicap/direction_cones.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "lumicap/cube_faces.h"

namespace lumicap {
namespace {

// Default reach angle, from `build/native/lumicap_cone_coverage` (640x480 camera,
// 64 degrees horizontal FOV, uniformly random view direction and roll):
//   reach  usable  cell p05  cell mean      usable: share of view directions inside
//   10     0.406   0.977     0.997                  some cone
//   14     0.722   0.936     0.990          cell:   share of the cone's cell (the
//   18     0.948   0.888     0.980                  directions nearest to it) that
//   21.7   1.000   0.868     0.976                  an accepted image covers
// 18 degrees makes 95% of frames usable while an accepted image still covers 98% of
// its cell on average (89% at the 5th percentile); the covering radius (21.7) would
// make every frame usable but admits images centred up to 22 degrees off their cone.
constexpr double kDefaultReachDegrees = 18.0;

std::array<glm::dvec3, kConeCount> makeDirections() {
  std::array<glm::dvec3, kConeCount> dirs{};
  const double offsets[3] = {-2.0 / 3.0, 0.0, 2.0 / 3.0};
  for (int face = 0; face < kFaceCount; ++face)
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col)
        dirs[static_cast<std::size_t>(face * 9 + row * 3 + col)] = glm::normalize(cubeFaceDirection(face, offsets[col], offsets[row]));
  return dirs;
}

// Exact covering radius: the farthest point from all centres is a vertex of their
// spherical Voronoi diagram, i.e. a point equidistant from three centres with no
// centre nearer. Each triple's two candidate points are +-normalize((a-b) x (a-c)).
double computeCoveringRadius(const std::array<glm::dvec3, kConeCount>& c) {
  double worstCos = 1.0;
  for (int i = 0; i < kConeCount; ++i)
    for (int j = i + 1; j < kConeCount; ++j)
      for (int k = j + 1; k < kConeCount; ++k) {
        const auto& a = c[static_cast<std::size_t>(i)];
        glm::dvec3 n = glm::cross(a - c[static_cast<std::size_t>(j)], a - c[static_cast<std::size_t>(k)]);
        const double len = glm::length(n);
        if (len < 1e-12) continue;
        n /= len;
        for (double sign : {1.0, -1.0}) {
          const glm::dvec3 x = sign * n;
          const double d = glm::dot(x, a);
          bool isVertex = d > 0.0;
          for (int m = 0; m < kConeCount && isVertex; ++m)
            if (glm::dot(x, c[static_cast<std::size_t>(m)]) > d + 1e-12) isVertex = false;
          if (isVertex) worstCos = std::min(worstCos, d);
        }
      }
  return std::acos(std::clamp(worstCos, -1.0, 1.0));
}

}  // namespace

const std::array<glm::dvec3, kConeCount>& coneDirections() {
  static const auto dirs = makeDirections();
  return dirs;
}

double coneCoveringRadius() {
  static const double radius = computeCoveringRadius(coneDirections());
  return radius;
}

double defaultReachAngle() { return kDefaultReachDegrees * M_PI / 180.0; }

int classifyDirection(const glm::dvec3& viewDir, double reachAngle) {
  const double len = glm::length(viewDir);
  if (!(len > 0.0) || !std::isfinite(len)) return -1;
  const glm::dvec3 d = viewDir / len;
  int best = -1;
  double bestCos = -2.0;
  const auto& dirs = coneDirections();
  for (int i = 0; i < kConeCount; ++i) {
    const double c = glm::dot(d, dirs[static_cast<std::size_t>(i)]);
    if (c > bestCos) bestCos = c, best = i;
  }
  // Compare angles, not cosines, so the boundary is exactly "angle < reach".
  return std::acos(std::clamp(bestCos, -1.0, 1.0)) < reachAngle ? best : -1;
}

double angleToCone(const glm::dvec3& viewDir, int cone) {
  const glm::dvec3 d = glm::normalize(viewDir);
  return std::acos(std::clamp(glm::dot(d, coneDirections()[static_cast<std::size_t>(cone)]), -1.0, 1.0));
}

}  // namespace lumicap
