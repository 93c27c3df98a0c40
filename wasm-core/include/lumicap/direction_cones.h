#pragma once
// The 54 direction cones of a probe (thesis 3.3.2, figure 3.5): the centres of the
// 3x3 sub-squares of each of the six cube faces, as unit directions. A view direction
// is inside a cone when its angle to the cone direction is below the reach angle;
// roll does not enter, only the view direction does.
#include <array>

#include <glm/vec3.hpp>

namespace lumicap {

constexpr int kConeCount = 54;
constexpr int kConesPerFace = 9;

// Faces in the GL cube-map order: +X, -X, +Y, -Y, +Z, -Z.
// Cone index = face * 9 + row * 3 + column, with row/column along the face's
// (s, t) axes of the GL convention (OpenGL 4.6 table 8.19), -2/3, 0, +2/3.
const std::array<glm::dvec3, kConeCount>& coneDirections();

// Largest angle, in radians, from any direction on the sphere to its nearest cone
// centre: the covering radius of the layout. Computed exactly from the spherical
// Voronoi vertices of the 54 centres (see direction_cones.cpp).
double coneCoveringRadius();

// Default reach angle, radians. See kDefaultReachDegrees in direction_cones.cpp for
// the coverage measurement behind it.
double defaultReachAngle();

// The cone whose centre is nearest to viewDir when that angle is below reachAngle,
// else -1. viewDir need not be normalised but must be non-zero.
int classifyDirection(const glm::dvec3& viewDir, double reachAngle);

// Angle between viewDir and cone's direction, radians.
double angleToCone(const glm::dvec3& viewDir, int cone);

}  // namespace lumicap
