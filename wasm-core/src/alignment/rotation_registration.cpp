#include "lumicap/rotation_registration.h"
#include "lumicap/opencv_entries.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace lumicap {
namespace {

constexpr double kDegrees = 180.0 / M_PI;
// Grey at or above this (of 1) is treated as clipped (255 of 255 is 1, 254.5 / 255 ^ (1/2.2) ~ 0.9991).
constexpr float kClippedGrey = 0.999f;

std::string checkImage(const GrayImageView& image, const char* name) {
  if (image.pixels == nullptr || image.width < 16 || image.height < 16) return std::string(name) + " image is empty or smaller than 16x16 pixels";
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(image.pixels[i])) return std::string(name) + " image has a non-finite pixel";
  return {};
}

// Zeroes a border `width` pixels wide (cv::rectangle would link OpenCV's drawing code).
void clearBorder(cv::Mat& mask, int width) {
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (x < width || y < width || x >= mask.cols - width || y >= mask.rows - width) mask.at<std::uint8_t>(y, x) = 0;
}

// A mask at half resolution (cv::pyrDown's grid): valid where every pixel of its 2 x 2
// block (those inside the image) is.
cv::Mat halveMask(const cv::Mat& mask, cv::Size size) {
  cv::Mat out(size, CV_8U, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      bool all = true;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = 2 * x + dx, sy = 2 * y + dy;
          if (sx < mask.cols && sy < mask.rows && mask.at<std::uint8_t>(sy, sx) == 0) all = false;
        }
      out.at<std::uint8_t>(y, x) = all ? 255 : 0;
    }
  return out;
}

// exp([w]x) by Rodrigues' formula (calib3d's cv::Rodrigues is not in the wasm build).
cv::Matx33d rotationExp(const cv::Vec3d& w) {
  const double theta = cv::norm(w);
  const cv::Matx33d W(0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0);
  if (theta < 1e-12) return cv::Matx33d::eye() + W;
  const double a = std::sin(theta) / theta, b = (1 - std::cos(theta)) / (theta * theta);
  return cv::Matx33d::eye() + a * W + b * (W * W);
}

// RMS grey change per degree about the worst-observed rotation axis: sqrt of the smallest
// eigenvalue of mean(J^T J), J = grad I . d(pixel)/d(omega). For a small camera rotation
// omega a normalised point (a, b) moves by (-ab, 1 + a^2, -b) . omega in a and
// (-(1 + b^2), ab, a) . omega in b (the rotation's image motion field).
double greyPerDegree(const cv::Mat& image, const PinholeIntrinsics& k, int margin) {
  cv::Mat gx, gy;
  cv::Sobel(image, gx, CV_64F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(image, gy, CV_64F, 0, 1, 3, 1.0 / 8.0);
  cv::Matx33d A = cv::Matx33d::zeros();
  int n = 0;
  for (int y = margin; y < image.rows - margin; ++y)
    for (int x = margin; x < image.cols - margin; ++x) {
      const double a = (x - k.cx) / k.fx, b = (y - k.cy) / k.fy;
      const double ix = gx.at<double>(y, x) * k.fx, iy = gy.at<double>(y, x) * k.fy;
      const cv::Vec3d j(-ix * a * b - iy * (1 + b * b), ix * (1 + a * a) + iy * a * b, -ix * b + iy * a);
      A += j * j.t();
      ++n;
    }
  if (n == 0) return 0.0;
  A *= 1.0 / n;
  cv::Vec3d values;
  cv::eigen(A, values);
  return std::sqrt(std::max(values[2], 0.0)) / kDegrees;
}

}  // namespace

RotationRegistration registerRotation(const GrayImageView& camera, const GrayImageView& map, const std::uint8_t* mapMask,
                                      const PinholeIntrinsics& k, const RotationRegistrationOptions& o) {
  countOpenCvEntry();
  RotationRegistration r;
  if (auto e = checkImage(camera, "camera"); !e.empty()) return r.error = e, r;
  if (auto e = checkImage(map, "map"); !e.empty()) return r.error = e, r;
  if (camera.width != map.width || camera.height != map.height) return r.error = "camera and map images differ in size", r;
  if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) return r.error = "intrinsics must be finite with positive focal lengths", r;
  const int w = camera.width, h = camera.height;
  const int levels = std::clamp(o.pyramidLevels, 1, 4);
  if ((std::min(w, h) >> (levels - 1)) < 16) return r.error = "the image is too small for the pyramid's coarsest level", r;
  if (o.maxIterations <= 0 || !(o.epsilon > 0) || o.gaussianFilterSize < 1 || o.gaussianFilterSize % 2 == 0 || o.borderMarginPx < 0)
    return r.error = "bad ECC options", r;

  // OpenCV reads but does not write these buffers; const_cast only satisfies cv::Mat's constructor.
  cv::Mat cam(h, w, CV_32F, const_cast<float*>(camera.pixels)), mp(h, w, CV_32F, const_cast<float*>(map.pixels));
  cv::Mat mask = mapMask ? cv::Mat(h, w, CV_8U, const_cast<std::uint8_t*>(mapMask)).clone() : cv::Mat(h, w, CV_8U, cv::Scalar(1));
  mask = mask != 0;  // 0 or 255
  // Both smoothed whole before any crop (alignment.h); the map's holes hold fill values,
  // so its mask shrinks by the kernel's reach.
  cv::Mat camSmooth, mapSmooth;
  cv::GaussianBlur(cam, camSmooth, cv::Size(o.gaussianFilterSize, o.gaussianFilterSize), 0, 0);
  cv::GaussianBlur(mp, mapSmooth, cv::Size(o.gaussianFilterSize, o.gaussianFilterSize), 0, 0);
  // The blur (and each pyrDown) reflects at the image border, where the camera sees real
  // content beyond: the map's border is not data either (it cost 0.1-0.2 degrees at 2-3).
  const int reach = o.gaussianFilterSize / 2 + 1;
  clearBorder(mask, reach);
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));

  r.greyPerDegree = greyPerDegree(camSmooth, k, std::max(o.borderMarginPx, 2));
  // Smoothed noise is correlated over about 4 pi sigma_b^2 pixels (sigma_b as OpenCV
  // derives it from the kernel size): the residual variance per independent sample.
  const double sigmaBlur = 0.3 * ((o.gaussianFilterSize - 1) * 0.5 - 1) + 0.8;
  const double correlationArea = std::max(1.0, 4 * M_PI * sigmaBlur * sigmaBlur);
  if (r.greyPerDegree < o.minGreyPerDegree) {
    r.error = "too little texture to fix the rotation (" + std::to_string(r.greyPerDegree) + " grey per degree about its weakest axis)";
    return r;
  }

  std::vector<cv::Mat> cams{camSmooth}, maps{mapSmooth}, masks{mask};
  for (int l = 1; l < levels; ++l) {
    cv::Mat c, m;
    cv::pyrDown(cams.back(), c);
    cv::pyrDown(maps.back(), m);
    cams.push_back(c);
    maps.push_back(m);
    cv::Mat valid = halveMask(masks.back(), m.size());  // less pyrDown's reach:
    cv::erode(valid, valid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    clearBorder(valid, 1);
    masks.push_back(valid);
  }

  // ECC with the warp constrained to a rotation (Evangelidis and Psarakis 2008, eq. 18-20,
  // the forward-additive update OpenCV's findTransformECC uses, with 3 parameters): map
  // pixel y = pi(K R K^-1 x) for camera pixel x; R <- R exp([dw]x) each iteration. An
  // 8-parameter homography projected onto a rotation afterwards erred by up to 0.08
  // degrees on the smooth field of the test; the 3-parameter model is within 0.05.
  cv::Matx33d R = cv::Matx33d::eye();
  for (int l = levels - 1; l >= 0; --l) {
    const cv::Mat& c = cams[static_cast<std::size_t>(l)];
    const cv::Mat& m = maps[static_cast<std::size_t>(l)];
    const cv::Mat& mk = masks[static_cast<std::size_t>(l)];
    const double s = std::ldexp(1.0, -l);  // cv::pyrDown: level pixel x_l = x / 2^l
    const double fx = k.fx * s, fy = k.fy * s, cx = k.cx * s, cy = k.cy * s;
    const int margin = std::max(2, o.borderMarginPx >> l);
    cv::Mat gx, gy;
    cv::Sobel(m, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(m, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
    const int cw = c.cols - 2 * margin, ch = c.rows - 2 * margin;
    cv::Mat mapX(ch, cw, CV_32F), mapY(ch, cw, CV_32F);
    // Gauss-Newton with step halving: a step that lowers the correlation is retried at
    // half length from the best rotation (the valid set changes with the warp, and an
    // undamped ECC oscillated there at the finer levels).
    cv::Matx33d bestR = R;
    cv::Vec3d bestStep(0, 0, 0);
    cv::Matx33d bestCovariance = cv::Matx33d::zeros();
    double bestRho = -2, scale = 1;
    // The pixels that count are chosen once per level (at its starting rotation), so the
    // correlations compared by the step control are over the same set.
    cv::Mat use;
    for (int it = 0; it < o.maxIterations; ++it) {
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
          const cv::Vec3d p = R * cv::Vec3d((x + margin - cx) / fx, (y + margin - cy) / fy, 1.0);
          const bool front = p[2] > 1e-6;
          mapX.at<float>(y, x) = front ? static_cast<float>(fx * p[0] / p[2] + cx) : -1e6f;
          mapY.at<float>(y, x) = front ? static_cast<float>(fy * p[1] / p[2] + cy) : -1e6f;
        }
      cv::Mat iw, gxw, gyw, mw;
      cv::remap(m, iw, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
      cv::remap(gx, gxw, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
      cv::remap(gy, gyw, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
      cv::remap(mk, mw, mapX, mapY, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
      if (use.empty()) {
        use = cv::Mat(ch, cw, CV_8U);
        // Clipped values say only "at least this bright": not photometric evidence.
        for (int y = 0; y < ch; ++y)
          for (int x = 0; x < cw; ++x)
            use.at<std::uint8_t>(y, x) = mw.at<std::uint8_t>(y, x) != 0 && c.at<float>(y + margin, x + margin) < kClippedGrey && iw.at<float>(y, x) < kClippedGrey;
      }
      // The valid pixels' template values t, warped map values i and Jacobian rows G.
      std::vector<double> t, iv;
      std::vector<cv::Vec3d> G;
      t.reserve(static_cast<std::size_t>(cw * ch)), iv.reserve(t.capacity()), G.reserve(t.capacity());
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
          if (mw.at<std::uint8_t>(y, x) == 0 || use.at<std::uint8_t>(y, x) == 0) continue;
          const float tv = c.at<float>(y + margin, x + margin), mv = iw.at<float>(y, x);
          const cv::Vec3d d((x + margin - cx) / fx, (y + margin - cy) / fy, 1.0);
          const cv::Vec3d p = R * d;
          const double iz = 1.0 / p[2];
          // dy/dp (the projection) times dp/dw = -R [d]x.
          const double dxp[3] = {fx * iz, 0, -fx * p[0] * iz * iz}, dyp[3] = {0, fy * iz, -fy * p[1] * iz * iz};
          const double gX = gxw.at<float>(y, x), gY = gyw.at<float>(y, x);
          const cv::Vec3d gp(gX * dxp[0] + gY * dyp[0], gX * dxp[1] + gY * dyp[1], gX * dxp[2] + gY * dyp[2]);  // dI/dp
          const cv::Matx33d dCross(0, -d[2], d[1], d[2], 0, -d[0], -d[1], d[0], 0);
          const cv::Matx33d dpdw = -1.0 * (R * dCross);
          G.push_back(cv::Vec3d(gp.dot(cv::Vec3d(dpdw(0, 0), dpdw(1, 0), dpdw(2, 0))), gp.dot(cv::Vec3d(dpdw(0, 1), dpdw(1, 1), dpdw(2, 1))),
                                gp.dot(cv::Vec3d(dpdw(0, 2), dpdw(1, 2), dpdw(2, 2)))));
          t.push_back(tv);
          iv.push_back(mv);
        }
      const std::size_t n = t.size();
      if (n < 64) return r.error = "too little of the view has map data (under 64 pixels)", r;
      // Zero-mean over the valid pixels (ECC's photometric invariance: gain and offset).
      double tm = 0, im = 0;
      cv::Vec3d gm(0, 0, 0);
      for (std::size_t i = 0; i < n; ++i) tm += t[i], im += iv[i], gm += G[i];
      const double inv = 1.0 / static_cast<double>(n);
      tm *= inv, im *= inv, gm *= inv;
      cv::Matx33d H = cv::Matx33d::zeros();
      cv::Vec3d tp(0, 0, 0), ip(0, 0, 0);
      double tt = 0, ii = 0, ti = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double a = t[i] - tm, b = iv[i] - im;
        const cv::Vec3d g = G[i] - gm;
        H += g * g.t();
        tp += a * g, ip += b * g;
        tt += a * a, ii += b * b, ti += a * b;
      }
      const double rho = ti / std::sqrt(std::max(tt * ii, 1e-300));
      r.correlation = rho;
      const cv::Matx33d Hi = H.inv(cv::DECOMP_CHOLESKY);
      const double lambdaN = ii - ip.dot(Hi * ip), lambdaD = ti - tp.dot(Hi * ip);
      if (!(lambdaD > 0)) return r.error = "the camera image does not match the map (ECC would minimise the correlation)", r;
      const double lambda = lambdaN / lambdaD;
      // dw = H^-1 G^T (lambda t - i), all zero-mean.
      const cv::Vec3d dw = Hi * (lambda * tp - ip);
      if (!std::isfinite(dw[0]) || !std::isfinite(dw[1]) || !std::isfinite(dw[2])) return r.error = "ECC diverged", r;
      if (rho >= bestRho) {
        const bool converged = rho - bestRho < o.epsilon && cv::norm(dw) < 1e-6;
        if (l == 0) {
          // Residual lambda t - i of the model the step fits (zero-mean), per pixel used.
          double rr = 0;
          for (std::size_t i = 0; i < n; ++i) {
            const double e = lambda * (t[i] - tm) - (iv[i] - im);
            rr += e * e;
          }
          bestCovariance = Hi * (correlationArea * rr / static_cast<double>(std::max<std::size_t>(n - 3, 1)));
        }
        bestR = R, bestStep = dw, bestRho = rho, scale = 1;
        if (converged) break;
      } else {
        scale *= 0.5;
        if (scale < 1.0 / 64) break;
      }
      R = bestR * rotationExp(scale * bestStep);
    }
    R = bestR;
    if (l == 0)
      for (int i = 0; i < 9; ++i) r.covariance[static_cast<std::size_t>(i)] = bestCovariance.val[i];
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Matx33d H = K * R * K.inv();
  for (int i = 0; i < 9; ++i) r.homography[static_cast<std::size_t>(i)] = H.val[i];

  // Overlap: camera pixels whose warped position lands on map data.
  int inside = 0, total = 0;
  for (int y = o.borderMarginPx; y < h - o.borderMarginPx; ++y)
    for (int x = o.borderMarginPx; x < w - o.borderMarginPx; ++x) {
      const cv::Vec3d p = H * cv::Vec3d(x, y, 1);
      ++total;
      if (!(p[2] > 0)) continue;
      const int u = static_cast<int>(std::lround(p[0] / p[2])), v = static_cast<int>(std::lround(p[1] / p[2]));
      if (u >= 0 && v >= 0 && u < w && v < h && mask.at<std::uint8_t>(v, u) != 0) ++inside;
    }
  r.overlap = total > 0 ? static_cast<double>(inside) / total : 0.0;

  r.angleDegrees = std::acos(std::clamp((cv::trace(R) - 1.0) / 2.0, -1.0, 1.0)) * kDegrees;
  // H maps camera pixels to map pixels: K R_map^-1 R_cam K^-1, so R = R_map^-1 R_cam.
  // Quaternion from the rotation matrix (Shepperd's method, the largest pivot).
  const double t = cv::trace(R);
  std::array<double, 4> q{};
  if (t > 0) {
    const double s = std::sqrt(t + 1.0) * 2;
    q = {(R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s, 0.25 * s};
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2)) * 2;
    q = {0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s, (R(2, 1) - R(1, 2)) / s};
  } else if (R(1, 1) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2)) * 2;
    q = {(R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s, (R(0, 2) - R(2, 0)) / s};
  } else {
    const double s = std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1)) * 2;
    q = {(R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s, (R(1, 0) - R(0, 1)) / s};
  }
  if (q[3] < 0) for (double& v : q) v = -v;

  if (r.correlation < o.minCorrelation) return r.error = "the camera image does not match the map (ECC correlation " + std::to_string(r.correlation) + ")", r;
  if (r.overlap < o.minOverlap) return r.error = "too little of the view has map data (" + std::to_string(r.overlap) + ")", r;
  if (r.angleDegrees > o.maxRotationDegrees) return r.error = "the rotation is implausibly large for drift (" + std::to_string(r.angleDegrees) + " degrees)", r;
  r.rotation = q;
  r.ok = true;
  return r;
}

}  // namespace lumicap
