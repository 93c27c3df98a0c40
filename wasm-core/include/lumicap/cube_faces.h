#pragma once
// Cube-map face geometry in the OpenGL convention (OpenGL 4.6, table 8.19), shared by
// the cone layout and the coverage estimate so both agree with the GPU's cube maps.
#include <glm/vec3.hpp>

namespace lumicap {

constexpr int kFaceCount = 6;  // +X, -X, +Y, -Y, +Z, -Z

// World direction (not normalised) of face coordinates s, t in [-1, 1]:
// s = sc / |ma|, t = tc / |ma| of the GL face-selection table.
glm::dvec3 cubeFaceDirection(int face, double s, double t);

// Solid angle, steradians, of the face rectangle [s0, s1] x [t0, t1].
double cubeFaceSolidAngle(double s0, double t0, double s1, double t1);

}  // namespace lumicap
