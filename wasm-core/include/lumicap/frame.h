#pragma once
// What the core needs to know about one camera frame. Positions are in metres,
// doubles so that coordinates far from the origin (1e6 m) keep millimetre precision.
// Convention (WebXR local-floor): right-handed, Y up, the camera looks down its -Z.
#include <cstdint>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace lumicap {

struct Pose {
  glm::dvec3 position{0.0};                     // worldFromCamera translation, metres
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // worldFromCamera rotation (w, x, y, z), unit
};

// Pinhole intrinsics in pixels of the image as delivered.
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

// Metadata: reported by the source; Requested: the source was asked for it (a bracket);
// Estimated: from the radiometric self-calibration (radiometry.h), seconds =
// exp(logExposure) in that solve's gauge: relative to one image (log t = 0) unless some
// exposure was known, so comparable with other Estimated exposures, not with measured ones.
enum class ExposureSource : int { Unknown = 0, Metadata = 1, Requested = 2, Estimated = 3 };

struct Exposure {
  double seconds = 0.0;  // exposure time; 0 when unknown
  double iso = 0.0;      // 0 when unknown
  ExposureSource source = ExposureSource::Unknown;
  // Has a value: measured or estimated.
  bool known() const { return source != ExposureSource::Unknown && seconds > 0.0; }
  // Measured by the source (Metadata or Requested), in seconds.
  bool measured() const {
    return (source == ExposureSource::Metadata || source == ExposureSource::Requested) && seconds > 0.0;
  }
};

struct SourceCapabilities {
  bool canSetExposure = false;  // the source can take a bracket on request
};

struct FrameInput {
  double timestampSeconds = 0.0;
  std::int64_t imageId = 0;  // caller's handle for the frame's pixels
  Pose worldFromCamera;
  Intrinsics intrinsics;
  Exposure exposure;
  SourceCapabilities capabilities;
};

// Unit view direction of a camera (its -Z axis in world space).
inline glm::dvec3 viewDirection(const glm::dquat& worldFromCamera) {
  return worldFromCamera * glm::dvec3(0.0, 0.0, -1.0);
}

// worldFromCamera rotation whose -Z axis is viewDir (unit), with the camera's +Y as
// close to world up as possible, then rolled by roll radians about the view axis.
inline glm::dquat lookRotation(const glm::dvec3& viewDir, double roll) {
  const glm::dvec3 up = std::abs(viewDir.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 z = -viewDir;
  const glm::dvec3 x = glm::normalize(glm::cross(up, z));
  const glm::dvec3 y = glm::cross(z, x);
  return glm::normalize(glm::quat_cast(glm::dmat3(x, y, z)) * glm::angleAxis(roll, glm::dvec3(0, 0, 1)));
}

}  // namespace lumicap
