#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "lumicap/alignment.h"
#include "lumicap/opencv_entries.h"

namespace lumicap {
namespace {

std::string checkImage(const GrayImageView& image, const char* name) {
  if (image.pixels == nullptr || image.width <= 0 || image.height <= 0) {
    return std::string(name) + " image is empty";
  }
  if (image.width < 8 || image.height < 8) {
    return std::string(name) + " image is smaller than 8x8 pixels";
  }
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(image.pixels[i])) return std::string(name) + " image has a non-finite pixel";
  }
  return {};
}

bool isAffineModel(MotionModel m) { return m != MotionModel::Homography; }

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 out{};
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t k = 0; k < 3; ++k) out[r * 3 + c] += a[r * 3 + k] * b[k * 3 + c];
  return out;
}

}  // namespace

EccResult alignEcc(const GrayImageView& templateImage, const GrayImageView& inputImage,
                   const EccOptions& options, const Mat3& initialWarp) {
  countOpenCvEntry();
  EccResult result;
  result.warp = initialWarp;
  if (auto e = checkImage(templateImage, "template"); !e.empty()) return result.error = e, result;
  if (auto e = checkImage(inputImage, "input"); !e.empty()) return result.error = e, result;
  if (templateImage.width != inputImage.width || templateImage.height != inputImage.height) {
    result.error = "template and input images differ in size";
    return result;
  }
  const int motion = static_cast<int>(options.motion);
  if (motion < 0 || motion > 3) return result.error = "unknown motion model", result;
  if (options.maxIterations <= 0 || !(options.epsilon > 0.0)) {
    result.error = "maxIterations must be positive and epsilon greater than zero";
    return result;
  }
  if (options.gaussianFilterSize < 0 || (options.gaussianFilterSize > 1 && options.gaussianFilterSize % 2 == 0)) {
    result.error = "gaussianFilterSize must be 0, 1 or odd";
    return result;
  }
  const int margin = options.borderMarginPx;
  if (margin < 0 || 2 * margin + 8 > std::min(templateImage.width, templateImage.height)) {
    result.error = "borderMarginPx must leave at least 8x8 template pixels";
    return result;
  }
  for (double v : initialWarp) {
    if (!std::isfinite(v)) return result.error = "initial warp has a non-finite entry", result;
  }

  // OpenCV reads but does not write these buffers; const_cast only satisfies cv::Mat's constructor.
  cv::Mat templFull(templateImage.height, templateImage.width, CV_32F, const_cast<float*>(templateImage.pixels));
  cv::Mat input(inputImage.height, inputImage.width, CV_32F, const_cast<float*>(inputImage.pixels));
  // We smooth both whole images here, before cropping, and tell OpenCV not to: its
  // own blur would run on the cropped template with a reflected border that the
  // input's interior does not have, which biased the warp by 0.14 px in our test.
  const int kernel = std::max(options.gaussianFilterSize, 1);
  if (kernel > 1) {
    cv::Mat smoothedTemplate, smoothedInput;
    cv::GaussianBlur(templFull, smoothedTemplate, cv::Size(kernel, kernel), 0, 0);
    cv::GaussianBlur(input, smoothedInput, cv::Size(kernel, kernel), 0, 0);
    templFull = smoothedTemplate;
    input = smoothedInput;
  }
  // ECC runs on the cropped template: crop pixel c is full-template pixel c + m, so the
  // crop's warp is W * T(m) and we return W = W_crop * T(-m).
  const cv::Mat templ = templFull(cv::Rect(margin, margin, templFull.cols - 2 * margin, templFull.rows - 2 * margin));
  const double m = margin;
  const Mat3 toFull = {1, 0, m, 0, 1, m, 0, 0, 1};
  const Mat3 toCrop = {1, 0, -m, 0, 1, -m, 0, 0, 1};
  const Mat3 initialCrop = multiply(initialWarp, toFull);
  cv::Mat warp = isAffineModel(options.motion) ? cv::Mat(2, 3, CV_32F) : cv::Mat(3, 3, CV_32F);
  for (int r = 0; r < warp.rows; ++r)
    for (int c = 0; c < 3; ++c) warp.at<float>(r, c) = static_cast<float>(initialCrop[static_cast<std::size_t>(r * 3 + c)]);

  try {
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options.maxIterations, options.epsilon);
    result.correlation = cv::findTransformECC(templ, input, warp, motion, criteria, cv::noArray(), 1);
  } catch (const cv::Exception& e) {
    result.error = std::string("ECC did not converge: ") + e.err;
    return result;
  }
  Mat3 cropWarp = kIdentity3;
  for (int r = 0; r < warp.rows; ++r)
    for (int c = 0; c < 3; ++c) cropWarp[static_cast<std::size_t>(r * 3 + c)] = warp.at<float>(r, c);
  result.warp = multiply(cropWarp, toCrop);
  result.ok = true;
  return result;
}

std::array<double, 2> applyWarp(const Mat3& w, double x, double y) {
  const double u = w[0] * x + w[1] * y + w[2];
  const double v = w[3] * x + w[4] * y + w[5];
  const double s = w[6] * x + w[7] * y + w[8];
  return {u / s, v / s};
}

double maxCornerDistance(const Mat3& a, const Mat3& b, int width, int height) {
  const double xs[2] = {0.0, static_cast<double>(width - 1)};
  const double ys[2] = {0.0, static_cast<double>(height - 1)};
  double worst = 0.0;
  for (double x : xs)
    for (double y : ys) {
      const auto pa = applyWarp(a, x, y);
      const auto pb = applyWarp(b, x, y);
      worst = std::max(worst, std::hypot(pa[0] - pb[0], pa[1] - pb[1]));
    }
  return worst;
}

}  // namespace lumicap
