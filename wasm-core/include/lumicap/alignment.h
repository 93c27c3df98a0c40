#pragma once
// Image alignment by enhanced correlation coefficient maximisation (ECC,
// Evangelidis and Psarakis 2008), the method the thesis evaluates (3.3.3, 4.5.1),
// through OpenCV's findTransformECC.
#include <array>
#include <string>

namespace lumicap {

// Same numbering as cv::MOTION_TRANSLATION .. cv::MOTION_HOMOGRAPHY.
enum class MotionModel : int { Translation = 0, Euclidean = 1, Affine = 2, Homography = 3 };

// A single-channel float image, row-major, no padding; values linear in [0, 1].
struct GrayImageView {
  const float* pixels = nullptr;
  int width = 0;
  int height = 0;
};

struct EccOptions {
  MotionModel motion = MotionModel::Homography;
  int maxIterations = 200;
  double epsilon = 1e-7;       // stop when the correlation gain falls below this
  int gaussianFilterSize = 5;  // OpenCV's pre-smoothing kernel (odd; 0 or 1 disables)
  // Template pixels this close to the border are left out (the template is cropped,
  // the input is not). OpenCV 4.6 warps the input bilinearly with a zero border but
  // marks validity with nearest-neighbour and leaves masked-out pixels un-centred, so
  // samples that leave the input bias the warp: we measured 0.3 px on an exact
  // 128x128 affine pair without the crop. Must exceed the expected motion in pixels.
  int borderMarginPx = 6;
};

// 3x3 row-major matrix in pixel coordinates (x right, y down, origin at the first
// pixel's centre: OpenCV's convention).
using Mat3 = std::array<double, 9>;

constexpr Mat3 kIdentity3 = {1, 0, 0, 0, 1, 0, 0, 0, 1};

struct EccResult {
  bool ok = false;           // false: see error; warp is the initial warp
  double correlation = 0.0;  // final enhanced correlation coefficient in [-1, 1]
  Mat3 warp = kIdentity3;    // input(warp * x) ~ template(x); affine models have row 3 = (0 0 1)
  std::string error;         // empty when ok
};

// Finds the warp that maps template pixel coordinates into the input image.
// Bad input (empty, mismatched sizes, non-finite pixels, bad options) and
// non-convergence are reported in the result, never thrown.
EccResult alignEcc(const GrayImageView& templateImage, const GrayImageView& inputImage,
                   const EccOptions& options = {}, const Mat3& initialWarp = kIdentity3);

// Applies a 3x3 homography to a point (with the perspective divide).
std::array<double, 2> applyWarp(const Mat3& warp, double x, double y);

// Largest distance, in pixels, between where two warps send the four image corners.
double maxCornerDistance(const Mat3& a, const Mat3& b, int width, int height);

}  // namespace lumicap
