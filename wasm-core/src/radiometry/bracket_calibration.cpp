// Camera response from an exposure bracket (bracket_calibration.h): AlignMTB (Ward 2003)
// then CalibrateDebevec (Debevec and Malik 1997), both from OpenCV's photo module, and
// the normalisation of Debevec's per-channel scale through the model fit.
#include "lumicap/bracket_calibration.h"
#include "lumicap/opencv_entries.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

namespace lumicap {
namespace {

constexpr int kMinSide = 16, kMaxSide = 4096;
// A pixel is well exposed when every channel is within these codes.
constexpr int kUsableLow = 5, kUsableHigh = 250;
constexpr double kMinUsableFraction = 0.01;  // below this in every frame: all clipped or black
constexpr double kMinGrayStdCodes = 2.0;     // below this in every frame: flat
constexpr int kMinDistinctCodes = 32;        // codes a calibration needs across the frames
constexpr double kMinSpanStops = 0.5;

constexpr double kMaxThresholdGapLog = 0.05;

// log D at which codes turn from below m to m or more: the threshold T on predicted log D
// (records sorted by it) that misclassifies fewest as "code >= m iff predicted >= T";
// noise symmetric in log D puts it at code m - 0.5. None without 20 records each side,
// with more than 20% misclassified, or where the records leave a gap (0.05 in log).
std::optional<double> codeThreshold(const std::vector<std::pair<double, int>>& records, int m) {
  int above = 0;
  for (const auto& r : records) above += r.second >= m;
  const int below = static_cast<int>(records.size()) - above;
  if (above < 20 || below < 20) return std::nullopt;
  int errors = below, best = errors;  // T below every record: the ones below m are wrong
  std::size_t bestAt = 0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    errors += records[k].second >= m ? 1 : -1;  // T moves above record k
    if (errors < best) best = errors, bestAt = k + 1;
  }
  if (bestAt == 0 || bestAt >= records.size() || best > 0.2 * static_cast<double>(records.size())) return std::nullopt;
  // The threshold falls in a gap of the data (a scene with no radiances there): unknown.
  if (records[bestAt].first - records[bestAt - 1].first > kMaxThresholdGapLog) return std::nullopt;
  return 0.5 * (records[bestAt - 1].first + records[bestAt].first);
}

// L of log D(u) = L - A u^q, u = 255 - code, least squares through (u, log D) points, q
// scanned over 0.3..1.5 (A >= 0: the curve rises to the top). None from fewer than 3.
std::optional<double> fitCurveEnd(const std::vector<std::pair<double, double>>& points) {
  if (points.size() < 3) return std::nullopt;
  double bestSse = std::numeric_limits<double>::infinity(), bestL = 0;
  for (double q = 0.3; q <= 1.5 + 1e-9; q += 0.01) {
    double s1 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
    for (const auto& [u, v] : points) {
      const double x = std::pow(u, q);
      s1 += 1, sx += x, sxx += x * x, sy += v, sxy += x * v;
    }
    const double det = s1 * sxx - sx * sx;
    if (std::abs(det) < 1e-12) continue;
    const double slope = (s1 * sxy - sx * sy) / det, l = (sy - slope * sx) / s1;
    if (slope > 0) continue;  // A = -slope must be >= 0
    double sse = 0;
    for (const auto& [u, v] : points) sse += std::pow(v - (l + slope * std::pow(u, q)), 2);
    if (sse < bestSse) bestSse = sse, bestL = l;
  }
  if (!std::isfinite(bestSse)) return std::nullopt;
  return bestL;
}

// Debevec and Malik's gsolve (1997, appendix A) per channel, with the paper's hat weight
// w(z) = min(z, 255 - z): zero at 0 and 255, where OpenCV's CalibrateDebevec uses
// min(z, 255 - z) + 1, so that its clipped samples pin g(255) to every radiance they
// stand for (a room-and-window bracket, the window clipped in two of three frames, bent
// the curve by up to 0.9 in log at code 240). Unknowns g(0..255) and log E per sample;
// rows: w(Z_ij) (g(Z_ij) - log E_i) = w(Z_ij) log t_j, g(128) = 0, and
// lambda w(z) (g(z-1) - 2 g(z) + g(z+1)) = 0 for z = 1..254; least squares by SVD.
// Returns exp(g) as 256 x 1 CV_32FC3, as CalibrateDebevec does.
cv::Mat debevecWithPaperWeights(const std::vector<cv::Mat>& strips, const std::vector<double>& seconds, double lambda) {
  const int samples = strips[0].cols, frames = static_cast<int>(strips.size());
  auto w = [](int z) { return static_cast<double>(std::min(z, 255 - z)); };
  cv::Mat out(256, 1, CV_32FC3);
  for (int c = 0; c < 3; ++c) {
    const int rows = samples * frames + 1 + 254, cols = 256 + samples;
    cv::Mat a = cv::Mat::zeros(rows, cols, CV_64F), b = cv::Mat::zeros(rows, 1, CV_64F), x;
    int r = 0;
    for (int i = 0; i < samples; ++i)
      for (int j = 0; j < frames; ++j, ++r) {
        const int z = strips[static_cast<std::size_t>(j)].at<cv::Vec3b>(0, i)[c];
        const double wz = w(z);
        a.at<double>(r, z) = wz;
        a.at<double>(r, 256 + i) = -wz;
        b.at<double>(r) = wz * std::log(seconds[static_cast<std::size_t>(j)]);
      }
    a.at<double>(r++, 128) = 1.0;
    for (int z = 1; z < 255; ++z, ++r) {
      const double s = lambda * w(z);
      a.at<double>(r, z - 1) = s, a.at<double>(r, z) = -2.0 * s, a.at<double>(r, z + 1) = s;
    }
    cv::solve(a, b, x, cv::DECOMP_SVD);
    for (int z = 0; z < 256; ++z) out.at<cv::Vec3f>(z)[c] = static_cast<float>(std::exp(x.at<double>(z)));
  }
  return out;
}

std::string checkFrames(const std::vector<BracketImage>& images, std::size_t minCount) {
  if (images.size() < minCount)
    return "a bracket needs at least " + std::to_string(minCount) + " frames (got " + std::to_string(images.size()) + ")";
  for (std::size_t i = 0; i < images.size(); ++i) {
    const BracketImage& im = images[i];
    const std::string name = "frame " + std::to_string(i);
    if (im.pixels == nullptr) return name + " has no pixels (null pointer)";
    if (im.channels != 3 && im.channels != 4) return name + " must have 3 (RGB8) or 4 (RGBA8) channels";
    if (im.width < kMinSide || im.height < kMinSide || im.width > kMaxSide || im.height > kMaxSide)
      return name + " is " + std::to_string(im.width) + "x" + std::to_string(im.height) + ", outside 16x16..4096x4096";
    if (im.width != images[0].width || im.height != images[0].height)
      return "frame sizes differ: frame 0 is " + std::to_string(images[0].width) + "x" + std::to_string(images[0].height) + ", " + name +
             " is " + std::to_string(im.width) + "x" + std::to_string(im.height);
  }
  return {};
}

cv::Mat toRgb(const BracketImage& im) {
  cv::Mat rgb(im.height, im.width, CV_8UC3);
  const std::size_t n = static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);
  std::uint8_t* out = rgb.ptr<std::uint8_t>();
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t c = 0; c < 3; ++c) out[p * 3 + c] = im.pixels[p * static_cast<std::size_t>(im.channels) + c];
  return rgb;
}

struct Aligned {
  BracketAlignment alignment;
  std::vector<cv::Mat> rgb;  // shifted and cropped to the common area
};

// Ward's MTB through OpenCV: each frame's shift against the middle one on the gray
// images (AlignMTB::calculateShift), a bound on the shifts, the area common to every
// shifted frame, then a check that the aligned median threshold bitmaps agree:
//   disagreement_i = |(tb_ref XOR tb_i) AND eb_ref AND eb_i| / |eb_ref AND eb_i|
// (tb: pixel above the frame's median; eb: more than excludeRange codes from it). MTB
// always returns some shift; for unrelated views the bitmaps then disagree on about half
// of the confident pixels, for one view at different exposures on a few percent.
Aligned alignFrames(const std::vector<cv::Mat>& rgb, const BracketOptions& o) {
  Aligned out;
  BracketAlignment& a = out.alignment;
  const int n = static_cast<int>(rgb.size()), w = rgb[0].cols, h = rgb[0].rows;
  a.reference = n / 2;
  std::vector<cv::Mat> gray(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) cv::cvtColor(rgb[static_cast<std::size_t>(i)], gray[static_cast<std::size_t>(i)], cv::COLOR_RGB2GRAY);
  const cv::Ptr<cv::AlignMTB> mtb = cv::createAlignMTB(o.mtbMaxBits, o.mtbExcludeRange, false);
  a.shifts.assign(static_cast<std::size_t>(n), PixelShift{});
  const int bound = static_cast<int>(o.maxShiftFraction * std::min(w, h));
  // Disagreement of frame i's bitmaps with the reference's when i is shifted by s (over
  // the area both cover): MTB's coarse-to-fine search can be led astray by a frame whose
  // bitmaps carry little (mostly black or clipped: the dark end of a bracket), so its
  // answer is kept only if it agrees at least as well as no shift at all, which is what
  // a bracket taken in a fraction of a second mostly needs.
  const auto disagreementAt = [&](int i, cv::Point s) {
    cv::Mat shifted;
    mtb->shiftMat(gray[static_cast<std::size_t>(i)], shifted, s);
    const cv::Rect common(std::max(0, s.x), std::max(0, s.y), w - std::abs(s.x), h - std::abs(s.y));
    cv::Mat tbR, ebR, tbI, ebI, both, diff;
    mtb->computeBitmaps(gray[static_cast<std::size_t>(a.reference)](common), tbR, ebR);
    mtb->computeBitmaps(shifted(common), tbI, ebI);
    cv::bitwise_and(ebR, ebI, both);
    cv::bitwise_xor(tbR, tbI, diff);
    cv::bitwise_and(diff, both, diff);
    const int confident = cv::countNonZero(both);
    return confident > 0 ? static_cast<double>(cv::countNonZero(diff)) / confident : 1.0;
  };
  for (int i = 0; i < n; ++i) {
    if (i == a.reference) continue;
    cv::Point s = mtb->calculateShift(gray[static_cast<std::size_t>(a.reference)], gray[static_cast<std::size_t>(i)]);
    if (s != cv::Point(0, 0) && disagreementAt(i, cv::Point(0, 0)) <= disagreementAt(i, s)) s = cv::Point(0, 0);
    a.shifts[static_cast<std::size_t>(i)] = {s.x, s.y};
    if (std::abs(s.x) > bound || std::abs(s.y) > bound) {
      a.message = "the bracket does not align: MTB shifts frame " + std::to_string(i) + " by (" + std::to_string(s.x) + ", " + std::to_string(s.y) +
                  ") px, beyond " + std::to_string(bound) + " px (unrelated views or too much motion)";
      return out;
    }
  }
  // shiftMat(src, s) puts src(x) at x + s: valid where max(s, 0) <= x < size + min(s, 0).
  int x0 = 0, y0 = 0, x1 = w, y1 = h;
  for (const auto& s : a.shifts) x0 = std::max(x0, s.dx), y0 = std::max(y0, s.dy), x1 = std::min(x1, w + s.dx), y1 = std::min(y1, h + s.dy);
  a.overlapFraction = x1 > x0 && y1 > y0 ? static_cast<double>(x1 - x0) * (y1 - y0) / (static_cast<double>(w) * h) : 0.0;
  if (a.overlapFraction < o.minOverlapFraction) {
    char m[160];
    std::snprintf(m, sizeof m, "the bracket does not align: the frames overlap on %.0f%% of the frame after shifting (need %.0f%%)", 100 * a.overlapFraction,
                  100 * o.minOverlapFraction);
    a.message = m;
    return out;
  }
  const cv::Rect common(x0, y0, x1 - x0, y1 - y0);
  std::vector<cv::Mat> tb(static_cast<std::size_t>(n)), eb(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    cv::Mat shifted, shiftedGray;
    const cv::Point s(a.shifts[static_cast<std::size_t>(i)].dx, a.shifts[static_cast<std::size_t>(i)].dy);
    mtb->shiftMat(rgb[static_cast<std::size_t>(i)], shifted, s);
    mtb->shiftMat(gray[static_cast<std::size_t>(i)], shiftedGray, s);
    out.rgb.push_back(shifted(common).clone());
    mtb->computeBitmaps(shiftedGray(common), tb[static_cast<std::size_t>(i)], eb[static_cast<std::size_t>(i)]);
  }
  const auto r = static_cast<std::size_t>(a.reference);
  for (int i = 0; i < n; ++i) {
    if (i == a.reference) continue;
    cv::Mat both, diff;
    cv::bitwise_and(eb[r], eb[static_cast<std::size_t>(i)], both);
    cv::bitwise_xor(tb[r], tb[static_cast<std::size_t>(i)], diff);
    cv::bitwise_and(diff, both, diff);
    const int confident = cv::countNonZero(both);
    if (confident == 0) {
      a.message = "the frames are flat: no median threshold bitmap to align";
      return out;
    }
    const double d = static_cast<double>(cv::countNonZero(diff)) / confident;
    a.bitmapDisagreement = std::max(a.bitmapDisagreement, d);
    if (d > o.maxBitmapDisagreement) {
      char m[200];
      std::snprintf(m, sizeof m,
                    "the bracket does not align: after MTB, %.0f%% of frame %d's confident bitmap pixels disagree with the reference's (limit %.0f%%): "
                    "not one view",
                    100 * d, i, 100 * o.maxBitmapDisagreement);
      a.message = m;
      return out;
    }
  }
  a.ok = true;
  return out;
}

std::string checkOptions(const BracketOptions& o) {
  if (o.mtbMaxBits < 1 || o.mtbMaxBits > 10) return "mtbMaxBits must be 1..10";
  if (o.mtbExcludeRange < 0 || o.mtbExcludeRange > 64) return "mtbExcludeRange must be 0..64";
  if (!(o.maxShiftFraction > 0.0) || o.maxShiftFraction > 0.5) return "maxShiftFraction must be in (0, 0.5]";
  if (!(o.minOverlapFraction > 0.0) || o.minOverlapFraction > 1.0) return "minOverlapFraction must be in (0, 1]";
  if (!(o.maxBitmapDisagreement > 0.0) || o.maxBitmapDisagreement > 1.0) return "maxBitmapDisagreement must be in (0, 1]";
  if (o.debevecSamples < 16 || o.debevecSamples > 2000) return "debevecSamples must be 16..2000";
  if (!(o.debevecLambda > 0.0) || !std::isfinite(o.debevecLambda)) return "debevecLambda must be a positive number";
  if (o.fitLowCode < 1 || o.fitHighCode > 254 || o.fitHighCode - o.fitLowCode < 32) return "fit codes must satisfy 1 <= low, low + 32 <= high <= 254";
  if (o.terms < 1 || o.terms > kMaxResponseTerms) return "terms must be 1..8";
  return {};
}

BracketAlignment alignImpl(const std::vector<BracketImage>& images, const BracketOptions& o) {
  BracketAlignment a;
  if (auto e = checkOptions(o); !e.empty()) return a.message = "invalid options: " + e, a;
  if (auto e = checkFrames(images, 2); !e.empty()) return a.message = e, a;
  std::vector<cv::Mat> rgb;
  for (const auto& im : images) rgb.push_back(toRgb(im));
  return alignFrames(rgb, o).alignment;
}

BracketCalibration calibrateImpl(const std::vector<BracketImage>& images, const std::vector<double>& t, const BracketOptions& o) {
  BracketCalibration out;
  if (auto e = checkOptions(o); !e.empty()) return out.message = "invalid options: " + e, out;
  if (auto e = checkFrames(images, 3); !e.empty()) return out.message = e, out;
  const std::size_t n = images.size();
  if (n > 16) return out.message = "a bracket has at most 16 frames (got " + std::to_string(n) + ")", out;
  if (t.size() != n) return out.message = std::to_string(t.size()) + " exposure times for " + std::to_string(n) + " frames", out;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(t[i]) || !(t[i] > 0.0)) return out.message = "exposure time of frame " + std::to_string(i) + " is not a positive finite number", out;
  const auto [tMin, tMax] = std::minmax_element(t.begin(), t.end());
  const double spanStops = std::log2(*tMax / *tMin);
  if (spanStops == 0.0) return out.message = "exposure times are all equal: a bracket needs different exposures", out;
  if (spanStops < kMinSpanStops) {
    char m[120];
    std::snprintf(m, sizeof m, "exposure times span only %.2f stops (need %.1f)", spanStops, kMinSpanStops);
    return out.message = m, out;
  }

  std::vector<cv::Mat> rgb;
  for (const auto& im : images) rgb.push_back(toRgb(im));
  // All clipped or black? Flat? (Per frame: well-exposed pixels, gray spread; over the
  // frames: the distinct codes Debevec would see.)
  std::size_t clipped = 0, black = 0;
  bool anyUsable = false, anyTexture = false;
  std::array<std::array<bool, 256>, 3> seen{};
  for (const auto& m : rgb) {
    std::size_t usable = 0;
    const std::uint8_t* p = m.ptr<std::uint8_t>();
    const std::size_t count = m.total();
    for (std::size_t k = 0; k < count; ++k, p += 3) {
      const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
      if (lo >= kUsableLow && hi <= kUsableHigh) {
        ++usable;
        for (int c = 0; c < 3; ++c) seen[static_cast<std::size_t>(c)][p[c]] = true;
      }
      clipped += hi > kUsableHigh;
      black += lo < kUsableLow && hi <= kUsableHigh;
    }
    anyUsable = anyUsable || static_cast<double>(usable) >= kMinUsableFraction * static_cast<double>(count);
    cv::Mat gray;
    cv::cvtColor(m, gray, cv::COLOR_RGB2GRAY);
    cv::Scalar mean, sd;
    cv::meanStdDev(gray, mean, sd);
    anyTexture = anyTexture || sd[0] >= kMinGrayStdCodes;
  }
  if (!anyUsable) {
    if (black == 0) return out.message = "every frame of the bracket is clipped (codes near 255): nothing to calibrate", out;
    if (clipped == 0) return out.message = "every frame of the bracket is black (codes near 0): nothing to calibrate", out;
    return out.message = "every frame of the bracket is clipped or black: nothing to calibrate", out;
  }
  if (!anyTexture) return out.message = "the bracket is flat (gray spread below 2 codes in every frame): too little texture to calibrate", out;
  int distinct = 256;
  for (const auto& ch : seen) distinct = std::min(distinct, static_cast<int>(std::count(ch.begin(), ch.end(), true)));
  if (distinct < kMinDistinctCodes)
    return out.message = "too little dynamic range: the well-exposed pixels cover only " + std::to_string(distinct) + " distinct codes (need " +
                         std::to_string(kMinDistinctCodes) + ")",
           out;

  Aligned aligned = alignFrames(rgb, o);
  out.alignment = aligned.alignment;
  if (!aligned.alignment.ok) return out.message = aligned.alignment.message, out;

  // Sample pixels, as Debevec and Malik choose them (1997, section 2.1: an even spread
  // of codes, from regions of low variance, so that noise and misalignment hurt least).
  // OpenCV only offers a grid or random points, so we pick the pixels and hand
  // CalibrateDebevec a 1 x N strip per frame holding exactly those (its grid over a
  // 1 x N image with N samples is every pixel). The values are box means of the
  // aligned frames (5x5): in those smooth regions that divides the noise by 5 at no cost.
  // Picked: candidates on a 2-pixel grid away from the border, binned into 16 bins by the
  // sum over the frames of their 5x5-mean gray code (monotonic in the radiance, so the
  // bins span the scene's radiances, as Debevec and Malik ask: binning by one frame's
  // codes left a room-and-window view with no samples between its dark and clipped
  // parts), the smoothest (5x5 gray variance of the reference frame) of each bin in turn
  // until N.
  const auto ref = static_cast<std::size_t>(aligned.alignment.reference);
  std::vector<cv::Mat> smooth(n);
  for (std::size_t i = 0; i < n; ++i) cv::blur(aligned.rgb[i], smooth[i], cv::Size(5, 5));
  cv::Mat gray, mean, mean2, grayF, codeSum = cv::Mat::zeros(aligned.rgb[ref].size(), CV_32F);
  for (std::size_t i = 0; i < n; ++i) {
    cv::Mat g, gf;
    cv::cvtColor(smooth[i], g, cv::COLOR_RGB2GRAY);
    g.convertTo(gf, CV_32F);
    codeSum += gf;
  }
  cv::cvtColor(aligned.rgb[ref], gray, cv::COLOR_RGB2GRAY);
  gray.convertTo(grayF, CV_32F);
  cv::blur(grayF, mean, cv::Size(5, 5));
  cv::blur(grayF.mul(grayF), mean2, cv::Size(5, 5));
  double sumLow = 0, sumHigh = 0;
  cv::minMaxLoc(codeSum, &sumLow, &sumHigh);
  const double sumRange = std::max(sumHigh - sumLow, 1.0);
  constexpr int kBins = 16;
  std::vector<std::vector<std::pair<float, cv::Point>>> bins(kBins);
  for (int y = 2; y < gray.rows - 2; y += 2)
    for (int x = 2; x < gray.cols - 2; x += 2) {
      const float m = mean.at<float>(y, x), var = mean2.at<float>(y, x) - m * m;
      const int bin = static_cast<int>((codeSum.at<float>(y, x) - sumLow) / sumRange * kBins);
      bins[static_cast<std::size_t>(std::clamp(bin, 0, kBins - 1))].push_back({var, cv::Point(x, y)});
    }
  for (auto& b : bins) std::sort(b.begin(), b.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
  std::vector<cv::Point> picked;
  for (std::size_t rank = 0; static_cast<int>(picked.size()) < o.debevecSamples; ++rank) {
    bool any = false;
    for (const auto& b : bins)
      if (rank < b.size() && static_cast<int>(picked.size()) < o.debevecSamples) picked.push_back(b[rank].second), any = true;
    if (!any) break;
  }
  // A box mean over pixels of which some are clipped is no code the camera gave for any
  // radiance: such a channel's sample is 255, which the solve then ignores (zero weight).
  // Means across a window's clipped edge bent the curve by up to 0.6 in log at codes
  // 200..240 of a room-and-window bracket.
  std::vector<cv::Mat> strips(n);
  for (std::size_t i = 0; i < n; ++i) {
    strips[i].create(1, static_cast<int>(picked.size()), CV_8UC3);
    for (std::size_t k = 0; k < picked.size(); ++k) {
      cv::Vec3b v = smooth[i].at<cv::Vec3b>(picked[k]);
      for (int dy = -2; dy <= 2; ++dy)  // picked points are 2 px inside the border
        for (int dx = -2; dx <= 2; ++dx) {
          const cv::Vec3b& p = aligned.rgb[i].at<cv::Vec3b>(picked[k].y + dy, picked[k].x + dx);
          for (int c = 0; c < 3; ++c)
            if (p[c] == 255) v[c] = 255;
        }
      strips[i].at<cv::Vec3b>(0, static_cast<int>(k)) = v;
    }
  }
  cv::Mat times(1, static_cast<int>(n), CV_32F), response;
  for (std::size_t i = 0; i < n; ++i) times.at<float>(static_cast<int>(i)) = static_cast<float>(t[i]);
  if (o.debevecWeights == DebevecWeights::OpenCv)
    cv::createCalibrateDebevec(static_cast<int>(picked.size()), static_cast<float>(o.debevecLambda), false)->process(strips, response, times);
  else
    response = debevecWithPaperWeights(strips, t, o.debevecLambda);
  if (response.rows != 256 || response.type() != CV_32FC3) return out.message = "CalibrateDebevec returned no 256-entry RGB curve", out;

  // Normalisation (header). Per channel, first the least-squares fit over the reliable
  // codes of
  //   log D_c(code) = b_c + sum_k a_{c,k} log(y) y^k,   y = code / 255,
  // whose b_c extrapolates the curve to code 255. Measured on synthetic brackets, that
  // extrapolation is off by 0.02 to 0.3 in log (the top codes rest on few, low-weight
  // samples, and curves with a steep end cannot be extrapolated at all), so when the
  // bracket shows clipping the offset comes from it instead: every channel clips at
  // linear 1, so the clipping level in D's units is where pixels turn to 255. For each
  // pixel (2-pixel grid), log E from its well-exposed frames (hat-weighted mean of
  // log D(Z_j) - log t_j), and in every frame where it is bright (>= 200) or clipped the
  // predicted log D = log E + log t_j with "clipped or not"; the threshold T that best
  // separates them (fewest misclassified) is log D at clipping, and D_c / exp(T) is the
  // table. The model is then fitted to it (g(1) = 0, ResponseModel::fromTable). Used
  // when >= 20 pixels-frames fall each side and at most 20% are misclassified; else the
  // extrapolated b_c (result.normalisedByClipping says which).
  out.normalisedByClipping = true;
  std::array<double, 3> offsets{}, extrapolated{};  // in use; the fit's b_c
  ResponseModel fitted;
  fitted.terms = o.terms;
  for (int c = 0; c < 3; ++c) {
    const int rows = o.fitHighCode - o.fitLowCode + 1;
    cv::Mat design(rows, o.terms + 1, CV_64F), rhs(rows, 1, CV_64F), sol;
    for (int r = 0; r < rows; ++r) {
      const int code = o.fitLowCode + r;
      const double d = response.at<cv::Vec3f>(code)[c];
      if (!std::isfinite(d) || !(d > 0.0)) return out.message = "CalibrateDebevec returned a non-positive value at code " + std::to_string(code), out;
      const double y = code / 255.0, ly = std::log(y);
      double p = 1.0;
      for (int k = 0; k < o.terms; ++k, p *= y) design.at<double>(r, k) = ly * p;
      design.at<double>(r, o.terms) = 1.0;
      rhs.at<double>(r) = std::log(d);
    }
    cv::solve(design, rhs, sol, cv::DECOMP_SVD);
    offsets[static_cast<std::size_t>(c)] = extrapolated[static_cast<std::size_t>(c)] = sol.at<double>(o.terms);
    for (int k = 0; k < o.terms; ++k) fitted.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = sol.at<double>(k);

    std::vector<std::pair<double, int>> records;  // (predicted log D, code), codes >= 200
    const cv::Mat& first = aligned.rgb[0];
    for (int y = 0; y < first.rows; y += 2)
      for (int x = 0; x < first.cols; x += 2) {
        double sum = 0, sw = 0;
        std::array<double, 16> term{}, weight{};
        for (std::size_t j = 0; j < n && j < term.size(); ++j) {
          const int z = aligned.rgb[j].at<cv::Vec3b>(y, x)[c];
          if (z < kUsableLow || z > kUsableHigh) continue;
          weight[j] = std::min(z, 255 - z) + 1.0;  // hat weight, as OpenCV's
          term[j] = std::log(response.at<cv::Vec3f>(z)[c]) - std::log(t[j]);
          sum += weight[j] * term[j], sw += weight[j];
        }
        for (std::size_t j = 0; j < n && j < term.size(); ++j) {
          const int z = aligned.rgb[j].at<cv::Vec3b>(y, x)[c];
          // log E from the other frames (leave-one-out: frame j's own code must not predict itself).
          const double swj = sw - weight[j];
          if (z < 200 || swj <= 0.0) continue;
          records.push_back({(sum - weight[j] * term[j]) / swj + std::log(t[j]), z});
        }
      }
    std::sort(records.begin(), records.end());
    bool byClipping = false;
    if (const auto clip = codeThreshold(records, 255)) {
      // T_255 is where codes round to 255: code 254.5, not 255 itself. A camera clips at
      // linear 1 (= code 255), and a curve with a shoulder reaches 254.5 well below that
      // (the synthetic S-curve 0.044 lower in log, by channel up to 0.077). The last half
      // code comes from the top of the curve, measured the same way: T_m for codes
      // m = 240, 245, 250, 253 is log D at m - 0.5, and log D(z) = L - A (255 - z)^q
      // (the form of a curve ending with a power law, q = 1 for a finite slope) fitted
      // through them gives L = log D(255). Without enough points: the model fit's slope.
      std::vector<std::pair<double, double>> top;  // (255 - code, log D)
      for (int m : {240, 245, 250, 253, 255})
        if (const auto tm = codeThreshold(records, m)) top.push_back({255.0 - (m - 0.5), *tm});
      const auto end = fitCurveEnd(top);
      offsets[static_cast<std::size_t>(c)] = end && *end >= *clip && *end - *clip < 0.3 ? *end : *clip - fitted.logInverse(c, 254.5 / 255.0);
      byClipping = true;
    }
    out.normalisedByClipping = out.normalisedByClipping && byClipping;
    auto& table = out.inverse[static_cast<std::size_t>(c)];
    table[0] = 0.0;
    for (int code = 1; code < 256; ++code) table[static_cast<std::size_t>(code)] = response.at<cv::Vec3f>(code)[c] / std::exp(offsets[static_cast<std::size_t>(c)]);
  }
  if (out.normalisedByClipping) {
    // Debevec's curve is least sure at the ends (few samples, small weights): a K-term fit
    // can wiggle past monotonic there, so fewer terms are tried before giving up (each
    // fewer term is a smoother curve; K = 3 still fits our test curves within 0.06).
    ResponseFit fit = ResponseModel::fromTable(out.inverse, o.terms, o.fitLowCode, o.fitHighCode);
    for (int k = o.terms - 1; !fit.ok && k >= 3; --k) {
      const ResponseFit fewer = ResponseModel::fromTable(out.inverse, k, o.fitLowCode, o.fitHighCode);
      if (fewer.ok) fit = fewer;
    }
    if (!fit.ok) return out.message = "fitting the model to the Debevec curve failed: " + fit.message, out;
    out.model = fit.model;
  } else {
    // One channel without enough clipping: every channel by extrapolation, so that all
    // three share one convention.
    for (int c = 0; c < 3; ++c) {
      auto& table = out.inverse[static_cast<std::size_t>(c)];
      for (int code = 1; code < 256; ++code)
        table[static_cast<std::size_t>(code)] = response.at<cv::Vec3f>(code)[c] / std::exp(extrapolated[static_cast<std::size_t>(c)]);
    }
    out.model = fitted;
  }
  for (int c = 0; c < 3; ++c) {
    double sum2 = 0;
    for (int code = o.fitLowCode; code <= o.fitHighCode; ++code) {
      const double dlt = std::log(out.inverse[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)]) - out.model.logInverse(c, code / 255.0);
      sum2 += dlt * dlt;
    }
    out.fitRmsLog[static_cast<std::size_t>(c)] = std::sqrt(sum2 / (o.fitHighCode - o.fitLowCode + 1));
  }
  if (auto e = out.model.validate(); !e.empty()) return out.message = "the fitted model is invalid: " + e, out;
  if (auto e = out.model.checkMonotonic(o.fitLowCode, o.fitHighCode); !e.empty())
    return out.message = "the Debevec curve is not a monotonic response over codes " + std::to_string(o.fitLowCode) + ".." + std::to_string(o.fitHighCode) +
                         " (" + e + ")",
           out;
  out.ok = true;
  return out;
}

}  // namespace

BracketAlignment alignBracketMtb(const std::vector<BracketImage>& images, const BracketOptions& options) {
  countOpenCvEntry();
  try {
    return alignImpl(images, options);
  } catch (const std::exception& e) {  // OpenCV (cv::Exception) or allocation: nothing leaves the API
    BracketAlignment a;
    a.message = std::string("internal error: ") + e.what();
    return a;
  }
}

BracketCalibration calibrateFromBracket(const std::vector<BracketImage>& images, const std::vector<double>& exposureSeconds,
                                        const BracketOptions& options) {
  countOpenCvEntry();
  try {
    return calibrateImpl(images, exposureSeconds, options);
  } catch (const std::exception& e) {
    BracketCalibration out;
    out.message = std::string("internal error: ") + e.what();
    return out;
  }
}

}  // namespace lumicap
