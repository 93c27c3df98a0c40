#include "lumicap/cube_faces.h"

#include <cmath>

namespace lumicap {

glm::dvec3 cubeFaceDirection(int face, double s, double t) {
  switch (face) {
    case 0: return {1.0, -t, -s};   // +X: sc = -z, tc = -y
    case 1: return {-1.0, -t, s};   // -X: sc = +z, tc = -y
    case 2: return {s, 1.0, t};     // +Y: sc = +x, tc = +z
    case 3: return {s, -1.0, -t};   // -Y: sc = +x, tc = -z
    case 4: return {s, -t, 1.0};    // +Z: sc = +x, tc = -y
    default: return {-s, -t, -1.0}; // -Z: sc = -x, tc = -y
  }
}

namespace {
// Solid angle of the rectangle [0, x] x [0, y] on the plane at unit distance
// (signed): atan2(x y, sqrt(x^2 + y^2 + 1)).
double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }
}  // namespace

double cubeFaceSolidAngle(double s0, double t0, double s1, double t1) {
  return cornerArea(s1, t1) - cornerArea(s0, t1) - cornerArea(s1, t0) + cornerArea(s0, t0);
}

}  // namespace lumicap
