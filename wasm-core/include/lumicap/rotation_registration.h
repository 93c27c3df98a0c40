#pragma once
// Registration of a camera image to the probe's map rendered into the same view (issue
// #16, the thesis's proposed answer to its main error source, orientation drift, 5.1 and
// 5.4): with light treated as distant (the projection's own assumption, thesis figure
// 3.4), the two views differ by a rotation R of the camera only, so the camera image is
// the map's render warped by H = K R K^-1. ECC (Evangelidis and Psarakis 2008) estimates
// R directly, its three parameters coarse to fine over the map's data (its holes masked
// out): the homography constrained to a rotation, which the issue offers beside
// projecting a free homography onto one (that erred by up to 0.08 degrees in our test).
#include <array>
#include <cstdint>
#include <string>

#include "lumicap/alignment.h"

namespace lumicap {

// Pinhole intrinsics in pixels, OpenCV's convention (x right, y down, origin at the
// centre of the first pixel; z forward).
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct RotationRegistrationOptions {
  int pyramidLevels = 3;        // coarse to fine: level L has 2^-L of the resolution
  int maxIterations = 80;       // ECC iterations per level
  double epsilon = 1e-6;        // ECC's stopping gain of the correlation
  int gaussianFilterSize = 5;   // both images smoothed before cropping (see alignment.h)
  int borderMarginPx = 4;       // template border left out, at full resolution
  // Rejection: a wrong correction is worse than none (the drift filter keeps going).
  double minCorrelation = 0.85;     // ECC's final enhanced correlation coefficient
  double minOverlap = 0.3;          // fraction of the camera image that lands on map data
  // RMS grey change for 1 degree of rotation about the worst-observed axis (the smallest
  // eigenvalue of the Gauss-Newton matrix of the rotation, on the camera image): below
  // it the view has too little texture to fix all three angles.
  double minGreyPerDegree = 0.0015;  // the test: a sky gradient 0.0005, its textured views 0.0034 and up
  double maxRotationDegrees = 8.0;  // drift is slow: a larger answer is a false match
};

struct RotationRegistration {
  bool ok = false;            // false: rejected or failed, see error; rotation is identity
  std::string error;
  // Camera-frame rotation (quaternion x, y, z, w; OpenCV camera axes) from the view the
  // map was rendered with to the camera's: worldFromTrueCamera = worldFromRendered * R.
  std::array<double, 4> rotation{0, 0, 0, 1};
  double angleDegrees = 0;
  double correlation = 0;
  double overlap = 0;
  double greyPerDegree = 0;
  // The rotation's error covariance (rad^2, the camera-frame rotation vector of
  // `rotation`, OpenCV axes, row-major) from the last Gauss-Newton step at full
  // resolution: s^2 H^-1, s^2 the residual variance over the pixels used times the
  // smoothing's correlation area 4 pi sigma_b^2 (blurred pixels are not independent).
  // A first-order estimate: it sees texture and photometric mismatch, not a wrong minimum.
  std::array<double, 9> covariance{};
  Mat3 homography = kIdentity3;  // map(H x) ~ camera(x), full-resolution pixels
};

// camera: the camera image's grey values; map: the map rendered with the reported pose
// (same size and intrinsics, grey values in the same monotonic encoding up to gain and
// offset); mapMask: nonzero where the map has data (width*height bytes; null: all).
// Never throws: bad input and rejections come back in the result.
RotationRegistration registerRotation(const GrayImageView& camera, const GrayImageView& map, const std::uint8_t* mapMask,
                                      const PinholeIntrinsics& intrinsics, const RotationRegistrationOptions& options = {});

}  // namespace lumicap
