#pragma once
// Frames for scheduler tests: a 640x480 camera with 64 degrees horizontal FOV.
#include <cmath>

#include "lumicap/frame.h"

namespace lumicap::testing {

inline Intrinsics phoneCamera() {
  Intrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 320.0 / std::tan(32.0 * M_PI / 180.0);
  k.cx = 320.0;
  k.cy = 240.0;
  return k;
}

inline FrameInput frameAt(double t, glm::dvec3 position, glm::dvec3 viewDir, double roll = 0.0, double exposureSeconds = 0.0,
                          ExposureSource source = ExposureSource::Unknown, bool canSetExposure = false) {
  static std::int64_t nextId = 1;
  FrameInput f;
  f.timestampSeconds = t;
  f.imageId = nextId++;
  f.worldFromCamera.position = position;
  f.worldFromCamera.orientation = lookRotation(glm::normalize(viewDir), roll);
  f.intrinsics = phoneCamera();
  f.exposure.seconds = exposureSeconds;
  f.exposure.source = source;
  f.capabilities.canSetExposure = canSetExposure;
  return f;
}

}  // namespace lumicap::testing
