// Radiometric self-calibration: the thumbnail store, correspondences between overlapping
// images, the exposure-only and joint (exposure + response) solves, and the per-frame
// estimate. The model, the gauges and the exponential ambiguity are in radiometry.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <opencv2/core.hpp>

#include "lumicap/radiometry.h"
#include "lumicap/opencv_entries.h"

namespace lumicap {
namespace {

using StoredImage = RadiometryStore::StoredImage;

constexpr double kUnitQuaternionTolerance = 1e-3;  // as the scheduler: float32 WebXR poses
constexpr int kMinThumbnailSide = 8, kMaxThumbnailSide = 512;
constexpr int kMinSamplesPerPair = 8;
// Noise of one code value, code^2: rounding (1/12) plus sensor noise and JPEG.
constexpr double kCodeVariance = 0.25;
// Floor of a sample's log-domain variance, (0.01)^2: model error and residual
// misregistration that no local statistic shows.
constexpr double kSampleVarianceFloor = 1e-4;
// Floor of a pair's log-ratio standard error: systematic errors do not average out.
constexpr double kPairSigmaFloor = 0.003;
// Pairs are rejected only when off by more than this too (natural log: 2%).
constexpr double kRejectMinLog = 0.02;
// Response observability: samples must fill at least this many 8-code bins of
// [lowCode, highCode] (20 samples each, in every channel).
constexpr int kCodeBinWidth = 8, kMinSamplesPerBin = 20, kMinFilledBins = 10;
constexpr int kGammaLoCode = 16, kGammaHiCode = 240;  // codes of the gamma choice (and the accuracy figures)
constexpr double kCauchyC = 2.3849;                   // 95% efficiency at the normal distribution

bool finite(double v) { return std::isfinite(v); }

// ---- Small dense linear algebra ----

// Cholesky factorisation A = L L^T of a symmetric positive definite n x n matrix
// (row-major, both triangles filled), after Jacobi scaling to a unit diagonal (which the
// ill-conditioned monomial basis needs). factor() is false when a pivot falls below 1e-12
// of the scaled diagonal (singular).
class Cholesky {
 public:
  bool factor(std::vector<double> A, int n) {
    mN = static_cast<std::size_t>(n);
    mS.assign(mN, 0.0);
    for (std::size_t i = 0; i < mN; ++i) {
      const double d = A[i * mN + i];
      if (!(d > 0.0) || !finite(d)) return false;
      mS[i] = 1.0 / std::sqrt(d);
    }
    for (std::size_t i = 0; i < mN; ++i)
      for (std::size_t j = 0; j < mN; ++j) A[i * mN + j] *= mS[i] * mS[j];
    for (std::size_t j = 0; j < mN; ++j) {
      double* Lj = &A[j * mN];
      double d = Lj[j];
      for (std::size_t k = 0; k < j; ++k) d -= Lj[k] * Lj[k];
      if (!(d > 1e-12)) return false;
      Lj[j] = std::sqrt(d);
      for (std::size_t i = j + 1; i < mN; ++i) {
        double* Li = &A[i * mN];
        double v = Li[j];
        for (std::size_t k = 0; k < j; ++k) v -= Li[k] * Lj[k];
        Li[j] = v / Lj[j];
      }
    }
    mL = std::move(A);
    return true;
  }
  // b <- A^-1 b.
  void solve(double* b) const {
    for (std::size_t i = 0; i < mN; ++i) b[i] *= mS[i];
    for (std::size_t i = 0; i < mN; ++i) {
      double v = b[i];
      for (std::size_t k = 0; k < i; ++k) v -= mL[i * mN + k] * b[k];
      b[i] = v / mL[i * mN + i];
    }
    for (std::size_t i = mN; i-- > 0;) {
      double v = b[i];
      for (std::size_t k = i + 1; k < mN; ++k) v -= mL[k * mN + i] * b[k];
      b[i] = v / mL[i * mN + i];
    }
    for (std::size_t i = 0; i < mN; ++i) b[i] *= mS[i];
  }

 private:
  std::size_t mN = 0;
  std::vector<double> mL, mS;
};

bool solveSpd(std::vector<double> A, std::vector<double>& b, int n) {
  Cholesky ch;
  if (!ch.factor(std::move(A), n)) return false;
  ch.solve(b.data());
  return true;
}

struct ValueWeight {
  double value, weight;
};

// Weighted median: the smallest value whose cumulative weight reaches half the total.
// Quickselect with a three-way partition (expected linear time; reorders v).
double weightedMedian(std::vector<ValueWeight>& v) {
  if (v.empty()) return 0.0;
  double total = 0.0;
  for (const auto& x : v) total += x.weight;
  const double target = 0.5 * total;
  std::size_t lo = 0, hi = v.size();
  double below = 0.0;  // weight of the elements left of lo (all smaller)
  while (hi - lo > 1) {
    const double pivot = v[lo + (hi - lo) / 2].value;
    // [lo, lt) < pivot, [lt, gt) == pivot, [gt, hi) > pivot.
    std::size_t lt = lo, i = lo, gt = hi;
    while (i < gt) {
      if (v[i].value < pivot) std::swap(v[lt++], v[i++]);
      else if (v[i].value > pivot) std::swap(v[i], v[--gt]);
      else ++i;
    }
    double wLess = 0.0, wEqual = 0.0;
    for (std::size_t k = lo; k < lt; ++k) wLess += v[k].weight;
    for (std::size_t k = lt; k < gt; ++k) wEqual += v[k].weight;
    if (below + wLess >= target && lt > lo) {
      hi = lt;
    } else if (below + wLess + wEqual >= target) {
      return pivot;
    } else {
      below += wLess + wEqual;
      lo = gt;
      if (lo >= hi) return pivot;
    }
  }
  return v[lo].value;
}

// Median of |x| (nth_element; reorders). Above 20000 values, of every k-th one: a scale
// estimate needs no more.
double medianAbs(std::vector<double>& x) {
  if (x.empty()) return 0.0;
  if (x.size() > 20000) {
    const std::size_t step = x.size() / 10000;
    std::size_t m = 0;
    for (std::size_t i = 0; i < x.size(); i += step) x[m++] = x[i];
    x.resize(m);
  }
  for (double& v : x) v = std::abs(v);
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

// ---- The model's basis: phi_k(y) = log(y) y^k and its derivative ----

void basisAt(double y, int terms, double* phi) {
  const double ly = std::log(y);
  double p = 1.0;
  for (int k = 0; k < terms; ++k, p *= y) phi[k] = ly * p;
}

// d phi_k / dy = y^(k-1) (1 + k log y).
void basisSlopeAt(double y, int terms, double* dphi) {
  const double ly = std::log(y);
  double p = 1.0 / y;
  for (int k = 0; k < terms; ++k, p *= y) dphi[k] = p * (1.0 + k * ly);
}

// phi_k and phi'_k tabulated at y = i / 4080 (16 steps per code), i = 16 .. 4080, for
// linear interpolation (image b's bilinear values are not whole codes; a log per sample
// and iteration was most of the solve's time). Error bound h^2 / 8 |f''| with h = 1/4080:
// below 3e-5 of the value even at code 6, far under the code noise.
constexpr int kFineSteps = 16, kFineFirst = kFineSteps, kFineLast = 255 * kFineSteps;

class BasisTable {
 public:
  explicit BasisTable(int terms)
      : mK(static_cast<std::size_t>(terms)), mPhi(static_cast<std::size_t>(kFineLast - kFineFirst + 1) * mK), mDphi(mPhi.size()) {
    for (int i = kFineFirst; i <= kFineLast; ++i) {
      const double y = static_cast<double>(i) / kFineLast;
      basisAt(y, terms, &mPhi[static_cast<std::size_t>(i - kFineFirst) * mK]);
      basisSlopeAt(y, terms, &mDphi[static_cast<std::size_t>(i - kFineFirst) * mK]);
    }
  }
  void at(double y, double* phi, double* dphi) const {
    const double f = std::clamp(y * kFineLast, static_cast<double>(kFineFirst), kFineLast - 1e-9);
    const int i = static_cast<int>(f);
    const double t = f - i;
    const std::size_t o = static_cast<std::size_t>(i - kFineFirst) * mK;
    for (std::size_t k = 0; k < mK; ++k) {
      phi[k] = mPhi[o + k] + t * (mPhi[o + mK + k] - mPhi[o + k]);
      if (dphi) dphi[k] = mDphi[o + k] + t * (mDphi[o + mK + k] - mDphi[o + k]);
    }
  }

 private:
  std::size_t mK;
  std::vector<double> mPhi, mDphi;
};

// ---- Images ----

std::string checkImageInput(const Pose& pose, const Intrinsics& k, const std::uint8_t* rgb, int width, int height) {
  if (rgb == nullptr) return "thumbnail pixels are missing (null pointer)";
  if (width < kMinThumbnailSide || height < kMinThumbnailSide || width > kMaxThumbnailSide || height > kMaxThumbnailSide)
    return "thumbnail size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 8x8..512x512";
  if (!finite(k.fx) || !finite(k.fy) || !finite(k.cx) || !finite(k.cy) || !(k.fx > 0.0) || !(k.fy > 0.0))
    return "intrinsics are not a finite pinhole camera with positive focal lengths";
  if (k.width != width || k.height != height)
    return "thumbnail is " + std::to_string(width) + "x" + std::to_string(height) + " but the intrinsics are for " +
           std::to_string(k.width) + "x" + std::to_string(k.height);
  const auto& p = pose.position;
  if (!finite(p.x) || !finite(p.y) || !finite(p.z)) return "pose position is not finite";
  const auto& q = pose.orientation;
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!finite(n) || std::abs(n - 1.0) > kUnitQuaternionTolerance) return "pose orientation is not a finite unit quaternion";
  return {};
}

StoredImage prepareImage(std::int64_t id, const Pose& pose, const Intrinsics& k, const std::uint8_t* rgb, int width, int height,
                         double knownSeconds, int group) {
  StoredImage s;
  s.id = id;
  s.group = group;
  s.knownExposureSeconds = knownSeconds;
  s.worldFromCamera = glm::mat3_cast(glm::normalize(pose.orientation));
  s.axis = s.worldFromCamera * glm::dvec3(0, 0, -1);
  const double rx = std::max(k.cx, width - k.cx) / k.fx, ry = std::max(k.cy, height - k.cy) / k.fy;
  s.halfDiagonalRadians = std::atan(std::hypot(rx, ry));
  s.intrinsics = k;
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  s.rgb.assign(rgb, rgb + pixels * 3);
  // Local variance: over the 3x3 neighbourhood (clipped at the border), per channel,
  // the largest of the three. Box filtering in code space biases textured regions and
  // pose error moves samples across gradients: both grow with it.
  s.localVariance.assign(pixels, 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double worst = 0.0;
      for (int c = 0; c < 3; ++c) {
        double sum = 0, sum2 = 0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
            const double v = rgb[(static_cast<std::size_t>(yy) * width + xx) * 3 + c];
            sum += v, sum2 += v * v, ++n;
          }
        worst = std::max(worst, sum2 / n - (sum / n) * (sum / n));
      }
      s.localVariance[static_cast<std::size_t>(y) * width + x] = static_cast<float>(worst);
    }
  return s;
}

// Do the two images possibly overlap? Optical axes within the sum of the half-diagonal
// fields of view (a cone around each image containing it).
bool mayOverlap(const StoredImage& a, const StoredImage& b) {
  const double c = std::clamp(glm::dot(a.axis, b.axis), -1.0, 1.0);
  return std::acos(c) < a.halfDiagonalRadians + b.halfDiagonalRadians;
}

// ---- Correspondences ----

struct Sample {
  std::array<std::uint8_t, 3> codeA;  // pixel of image a (exact)
  std::array<float, 3> yB;            // image b, bilinear, code / 255
  float varA, varB;                   // local variance, code^2
};

struct SampleCounts {
  int inBounds = 0;  // grid points of a that land inside b
  int usable = 0;    // of those, with every channel of both in [lowCode, highCode]
};

// Pixels of a on a grid (about 3 x maxSamples points over the image), each pixel's ray
// taken to world by a's rotation and into b by b's (pure rotation, distant scene):
//   d_b = R_b^T R_a ((u - cx) / fx, -(v - cy) / fy, -1),  u = x + 0.5, v = y + 0.5,
// projected with b's intrinsics and sampled bilinearly in b. Kept when every channel of
// a's pixel and of b's four neighbours is within [lo, hi] (clipped and black values say
// nothing). At most maxSamples, evenly spread over the kept ones.
SampleCounts sampleOverlap(const StoredImage& a, const StoredImage& b, int lo, int hi, int maxSamples, std::vector<Sample>& out) {
  SampleCounts counts;
  const glm::dmat3 M = glm::transpose(b.worldFromCamera) * a.worldFromCamera;
  const Intrinsics &ka = a.intrinsics, &kb = b.intrinsics;
  const int wa = ka.width, ha = ka.height, wb = kb.width, hb = kb.height;
  const int stride = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(wa) * ha / (3.0 * maxSamples))));
  const std::size_t first = out.size();
  auto inRange = [&](const std::uint8_t* p) { return p[0] >= lo && p[0] <= hi && p[1] >= lo && p[1] <= hi && p[2] >= lo && p[2] <= hi; };
  for (int y = stride / 2; y < ha; y += stride)
    for (int x = stride / 2; x < wa; x += stride) {
      const glm::dvec3 ray((x + 0.5 - ka.cx) / ka.fx, -(y + 0.5 - ka.cy) / ka.fy, -1.0);
      const glm::dvec3 d = M * ray;
      if (!(d.z < -1e-9)) continue;
      const double px = kb.cx + kb.fx * (d.x / -d.z) - 0.5, py = kb.cy - kb.fy * (d.y / -d.z) - 0.5;
      if (!(px >= 0.0 && py >= 0.0 && px < wb - 1 && py < hb - 1)) continue;
      ++counts.inBounds;
      const std::uint8_t* pa = &a.rgb[(static_cast<std::size_t>(y) * wa + x) * 3];
      if (!inRange(pa)) continue;
      const int x0 = static_cast<int>(px), y0 = static_cast<int>(py);
      const double fx = px - x0, fy = py - y0;
      const std::size_t i00 = static_cast<std::size_t>(y0) * wb + x0, i10 = i00 + 1, i01 = i00 + wb, i11 = i01 + 1;
      const std::uint8_t *p00 = &b.rgb[i00 * 3], *p10 = &b.rgb[i10 * 3], *p01 = &b.rgb[i01 * 3], *p11 = &b.rgb[i11 * 3];
      if (!inRange(p00) || !inRange(p10) || !inRange(p01) || !inRange(p11)) continue;
      Sample s;
      for (int c = 0; c < 3; ++c) {
        s.codeA[static_cast<std::size_t>(c)] = pa[c];
        const double v = (1 - fy) * ((1 - fx) * p00[c] + fx * p10[c]) + fy * ((1 - fx) * p01[c] + fx * p11[c]);
        s.yB[static_cast<std::size_t>(c)] = static_cast<float>(v / 255.0);
      }
      s.varA = a.localVariance[static_cast<std::size_t>(y) * wa + x];
      s.varB = std::max(std::max(b.localVariance[i00], b.localVariance[i10]), std::max(b.localVariance[i01], b.localVariance[i11]));
      out.push_back(s);
    }
  const std::size_t kept = out.size() - first;
  counts.usable = static_cast<int>(kept);
  if (kept > static_cast<std::size_t>(maxSamples)) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(maxSamples); ++k) out[first + k] = out[first + k * kept / maxSamples];
    out.resize(first + static_cast<std::size_t>(maxSamples));
  }
  return counts;
}

// Tables of the model: g_c and g_c' at the 256 codes, and g_c at 16 steps per code for
// linear interpolation at bilinear values (see BasisTable for the error bound).
struct ModelTables {
  std::array<std::array<double, kCodeCount>, 3> g{}, slope{};
  std::array<std::vector<double>, 3> fine;
  explicit ModelTables(const ResponseModel& m) {
    for (int c = 0; c < 3; ++c) {
      for (int code = 1; code < kCodeCount; ++code) {
        g[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)] = m.logInverse(c, code / 255.0);
        slope[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)] = m.logInverseSlope(c, code / 255.0);
      }
      auto& f = fine[static_cast<std::size_t>(c)];
      f.assign(kFineLast + 1, 0.0);
      for (int i = kFineFirst; i <= kFineLast; ++i) f[static_cast<std::size_t>(i)] = m.logInverse(c, static_cast<double>(i) / kFineLast);
    }
  }
  double gAt(int c, double y) const {
    const double f = std::clamp(y * kFineLast, static_cast<double>(kFineFirst), kFineLast - 1e-9);
    const int i = static_cast<int>(f);
    const auto& t = fine[static_cast<std::size_t>(c)];
    return t[static_cast<std::size_t>(i)] + (f - i) * (t[static_cast<std::size_t>(i) + 1] - t[static_cast<std::size_t>(i)]);
  }
};

int nearestCode(float y) { return std::clamp(static_cast<int>(y * 255.0f + 0.5f), 1, 255); }  // y >= 0

// Base weight of one sample and channel: the inverse of its log-domain variance,
// propagated from the code domain through the prior's slope,
//   var(g(y)) ~ (g'(y) / 255)^2 (kCodeVariance + local variance),
// for both pixels, plus a floor; times the pair's group factor. Uniform when not robust.
double sampleWeight(const Sample& s, int c, const ModelTables& prior, double groupFactor, bool robust) {
  if (!robust) return groupFactor;
  const double sa = prior.slope[static_cast<std::size_t>(c)][s.codeA[static_cast<std::size_t>(c)]] / 255.0;
  const double sb = prior.slope[static_cast<std::size_t>(c)][static_cast<std::size_t>(nearestCode(s.yB[static_cast<std::size_t>(c)]))] / 255.0;
  const double var = sa * sa * (kCodeVariance + s.varA) + sb * sb * (kCodeVariance + s.varB) + kSampleVarianceFloor;
  return groupFactor / var;
}

struct Pair {
  int a = 0, b = 0;  // store indices, a < b
  std::size_t begin = 0, end = 0;
  double groupFactor = 1.0;
  bool rejected = false;
};

// ---- Graph: components and gauges ----

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  }
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);  // root = lowest index: the component's first image
    return true;
  }
};

// Which exposures are unknowns. Per component (numbered by its first image in store
// order): images of known exposure are fixed at log seconds; if there are none, the
// first image is fixed at 0.
struct Gauge {
  std::vector<int> component;   // per image
  std::vector<int> unknown;     // per image: index among the unknowns, -1 when fixed
  std::vector<double> fixedLog; // per image: the fixed value (when fixed)
  int components = 0, unknowns = 0;
  bool scaleFromData = false;   // some component's known exposures span >= the minimum
  bool ignoresKnown = false;
};

// ignoreKnown: every exposure unknown (the response-shape solve, whose scale is free anyway).
Gauge makeGauge(const std::vector<StoredImage>& images, const std::vector<Pair>& pairs, double minSpanStops, bool ignoreKnown = false) {
  const int n = static_cast<int>(images.size());
  UnionFind uf(n);
  for (const auto& p : pairs)
    if (!p.rejected) uf.unite(p.a, p.b);
  Gauge g;
  g.ignoresKnown = ignoreKnown;
  g.component.assign(static_cast<std::size_t>(n), -1);
  g.unknown.assign(static_cast<std::size_t>(n), -1);
  g.fixedLog.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<int> rootComponent(static_cast<std::size_t>(n), -1);
  std::vector<int> hasKnown;
  std::vector<double> knownLo, knownHi;
  for (int i = 0; i < n; ++i) {
    const int root = uf.find(i);
    if (rootComponent[static_cast<std::size_t>(root)] < 0) {
      rootComponent[static_cast<std::size_t>(root)] = g.components++;
      hasKnown.push_back(0), knownLo.push_back(1e300), knownHi.push_back(-1e300);
    }
    const int c = rootComponent[static_cast<std::size_t>(root)];
    g.component[static_cast<std::size_t>(i)] = c;
    const double t = ignoreKnown ? 0.0 : images[static_cast<std::size_t>(i)].knownExposureSeconds;
    if (t > 0.0) {
      hasKnown[static_cast<std::size_t>(c)] = 1;
      knownLo[static_cast<std::size_t>(c)] = std::min(knownLo[static_cast<std::size_t>(c)], std::log(t));
      knownHi[static_cast<std::size_t>(c)] = std::max(knownHi[static_cast<std::size_t>(c)], std::log(t));
    }
  }
  std::vector<int> gaugeSet(static_cast<std::size_t>(g.components), 0);
  for (int i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(g.component[static_cast<std::size_t>(i)]);
    const double t = ignoreKnown ? 0.0 : images[static_cast<std::size_t>(i)].knownExposureSeconds;
    if (hasKnown[c]) {
      if (t > 0.0) g.fixedLog[static_cast<std::size_t>(i)] = std::log(t);
      else g.unknown[static_cast<std::size_t>(i)] = g.unknowns++;
    } else if (!gaugeSet[c]) {
      gaugeSet[c] = 1;  // the component's first image: log t = 0
    } else {
      g.unknown[static_cast<std::size_t>(i)] = g.unknowns++;
    }
  }
  for (int c = 0; c < g.components; ++c)
    if (hasKnown[static_cast<std::size_t>(c)] && (knownHi[static_cast<std::size_t>(c)] - knownLo[static_cast<std::size_t>(c)]) / std::log(2.0) >= minSpanStops)
      g.scaleFromData = true;
  return g;
}

// Current log exposures of every image: unknowns from x (at offset), fixed from the gauge.
std::vector<double> exposuresOf(const Gauge& g, const std::vector<double>& x, std::size_t offset) {
  std::vector<double> e(g.unknown.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = g.unknown[i] < 0 ? g.fixedLog[i] : x[offset + static_cast<std::size_t>(g.unknown[i])];
  return e;
}

// ---- Exposure-only solve (response fixed) ----
//
// Per pair (a, b), the robust log-ratio of the linearised values over its samples and
// channels, with its standard error:
//   r_ab = wmedian_{s, c} (g_c(y_a) - g_c(y_b)),
//   sigma_ab^2 = (1.2533 * 1.4826 MAD)^2 / n_eff + sigma_floor^2
// (1.4826 MAD estimates the spread; the median's standard error is 1.2533 sigma /
// sqrt(n); n_eff = (sum w)^2 / sum w^2). Then, as Brown and Lowe's gain compensation
// (2007, section 6) but with the gauge images fixed instead of a gain prior:
//   min_e sum_ab W_ab rho(e_a - e_b - r_ab),   W_ab = groupFactor / sigma_ab^2,
// by IRLS with Cauchy weights 1 / (1 + (u / c)^2) on the normalised residuals
// u = sqrt(W_ab) (e_a - e_b - r_ab), c = 2.385 * 1.4826 median |u|. Pairs left with
// |residual| > max(2%, 3 c / sqrt(W_ab)) are rejected (misregistered, moving content),
// except those needed to keep the graph connected, and the solve is repeated without
// them. Not robust: weighted means, W = groupFactor * samples, plain least squares.
struct PairRatio {
  double ratio = 0, weight = 0;
};

std::vector<PairRatio> pairRatios(const std::vector<Pair>& pairs, const std::vector<Sample>& samples, const ModelTables& tables,
                                  const ModelTables& weightModel, bool robust) {
  std::vector<PairRatio> out(pairs.size());
  std::vector<ValueWeight> vw;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Pair& pr = pairs[p];
    vw.clear();
    for (std::size_t s = pr.begin; s < pr.end; ++s)
      for (int c = 0; c < 3; ++c) {
        const Sample& sm = samples[s];
        const double ga = tables.g[static_cast<std::size_t>(c)][sm.codeA[static_cast<std::size_t>(c)]];
        const double gb = tables.gAt(c, sm.yB[static_cast<std::size_t>(c)]);
        vw.push_back({ga - gb, sampleWeight(sm, c, weightModel, 1.0, robust)});
      }
    double sw = 0, sw2 = 0;
    for (const auto& x : vw) sw += x.weight, sw2 += x.weight * x.weight;
    if (!robust) {
      double mean = 0;
      for (const auto& x : vw) mean += x.value;
      out[p] = {mean / static_cast<double>(vw.size()), pr.groupFactor * static_cast<double>(vw.size())};
      continue;
    }
    const double median = weightedMedian(vw);
    std::vector<ValueWeight> dev(vw.size());
    for (std::size_t k = 0; k < vw.size(); ++k) dev[k] = {std::abs(vw[k].value - median), vw[k].weight};
    const double mad = weightedMedian(dev);
    const double nEff = sw * sw / sw2;
    const double se = 1.2533 * 1.4826 * mad / std::sqrt(nEff);
    out[p] = {median, pr.groupFactor / (se * se + kPairSigmaFloor * kPairSigmaFloor)};
  }
  return out;
}

// Weighted least squares of e_a - e_b = r over the pairs not rejected, with per-pair
// multipliers; fills the log exposures of every image. False if singular.
bool solveGraph(const Gauge& g, const std::vector<Pair>& pairs, const std::vector<PairRatio>& ratios, const std::vector<double>& multiplier,
                std::vector<double>& e) {
  const int n = g.unknowns;
  const auto N = static_cast<std::size_t>(n);
  std::vector<double> x(N, 0.0);
  if (n > 0) {
    std::vector<double> A(N * N, 0.0), b(N, 0.0);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (pairs[p].rejected) continue;
      const double w = ratios[p].weight * multiplier[p];
      const int ua = g.unknown[static_cast<std::size_t>(pairs[p].a)], ub = g.unknown[static_cast<std::size_t>(pairs[p].b)];
      // e_a - e_b = r  ->  [a free] e_a - [b free] e_b = r - [a fixed] e_a + [b fixed] e_b
      const double q = ratios[p].ratio - (ua < 0 ? g.fixedLog[static_cast<std::size_t>(pairs[p].a)] : 0.0) +
                       (ub < 0 ? g.fixedLog[static_cast<std::size_t>(pairs[p].b)] : 0.0);
      if (ua >= 0) A[static_cast<std::size_t>(ua) * N + static_cast<std::size_t>(ua)] += w, b[static_cast<std::size_t>(ua)] += w * q;
      if (ub >= 0) A[static_cast<std::size_t>(ub) * N + static_cast<std::size_t>(ub)] += w, b[static_cast<std::size_t>(ub)] -= w * q;
      if (ua >= 0 && ub >= 0) {
        A[static_cast<std::size_t>(ua) * N + static_cast<std::size_t>(ub)] -= w;
        A[static_cast<std::size_t>(ub) * N + static_cast<std::size_t>(ua)] -= w;
      }
    }
    if (!solveSpd(std::move(A), b, n)) return false;
    x = std::move(b);
  }
  e = exposuresOf(g, x, 0);
  return true;
}

struct ExposureSolve {
  bool ok = false;
  std::vector<double> logExposure;  // per image
};

ExposureSolve solveExposures(Gauge& g, std::vector<Pair>& pairs, const std::vector<PairRatio>& ratios, const RadiometryOptions& o,
                             const std::vector<StoredImage>& images) {
  ExposureSolve out;
  std::vector<double> mult(pairs.size(), 1.0), e;
  const int iterations = o.robust ? std::max(1, o.robustIterations) : 1;
  std::vector<double> u;
  double c = 0;
  auto normalisedResiduals = [&] {
    u.clear();
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (!pairs[p].rejected)
        u.push_back((e[static_cast<std::size_t>(pairs[p].a)] - e[static_cast<std::size_t>(pairs[p].b)] - ratios[p].ratio) * std::sqrt(ratios[p].weight));
    std::vector<double> tmp = u;
    c = kCauchyC * 1.4826 * std::max(medianAbs(tmp), 1e-12);
  };
  for (int it = 0; it < iterations; ++it) {
    if (!solveGraph(g, pairs, ratios, mult, e)) return out;
    if (!o.robust) break;
    normalisedResiduals();
    for (std::size_t p = 0, k = 0; p < pairs.size(); ++p)
      if (!pairs[p].rejected) {
        const double r = u[k++] / c;
        mult[p] = 1.0 / (1.0 + r * r);
      }
  }
  if (o.robust) {
    normalisedResiduals();
    std::vector<std::pair<double, std::size_t>> candidates;  // (|u|, pair)
    for (std::size_t p = 0, k = 0; p < pairs.size(); ++p) {
      if (pairs[p].rejected) continue;
      const double res = std::abs(u[k]) / std::sqrt(ratios[p].weight);
      if (res > kRejectMinLog && std::abs(u[k]) > 3.0 * c) candidates.push_back({std::abs(u[k]), p});
      ++k;
    }
    if (!candidates.empty()) {
      for (const auto& cp : candidates) pairs[cp.second].rejected = true;
      // Never disconnect: restore, least bad first, rejected pairs that join two parts.
      UnionFind uf(static_cast<int>(images.size()));
      for (const auto& p : pairs)
        if (!p.rejected) uf.unite(p.a, p.b);
      std::sort(candidates.begin(), candidates.end());
      for (const auto& cp : candidates) {
        Pair& p = pairs[cp.second];
        if (uf.unite(p.a, p.b)) p.rejected = false;
      }
      g = makeGauge(images, pairs, o.minExposureSpanStops, g.ignoresKnown);  // same components, same gauges
      for (std::size_t p = 0; p < pairs.size(); ++p) mult[p] = 1.0;
      for (int it = 0; it < std::min(iterations, 2); ++it) {
        if (!solveGraph(g, pairs, ratios, mult, e)) return out;
        normalisedResiduals();
        for (std::size_t p = 0, k = 0; p < pairs.size(); ++p)
          if (!pairs[p].rejected) {
            const double r = u[k++] / c;
            mult[p] = 1.0 / (1.0 + r * r);
          }
      }
      if (!solveGraph(g, pairs, ratios, mult, e)) return out;
    }
  }
  out.ok = true;
  out.logExposure = std::move(e);
  return out;
}

// ---- Response shape: errors-in-variables (total least squares) solve ----
//
// Unknowns x = (a_{c,k} for c = R, G, B, k < K; then the unknown e_i), every exposure
// unknown but one gauge image per component (the scale is free here anyway). For each
// sample s of a pair (a, b) and channel c, with d_k = phi_k(y_a) - phi_k(y_b),
// phi_k(y) = log(y) y^k:
//   sum_k a_{c,k} d_k - e_a + e_b = 0,        weight w = w_base * w_robust,
// accumulated into the normal matrix A per pair (all samples of a pair touch the same
// e's): per channel sum w d d^T, sum w d, sum w.
// Plain least squares on this is biased: d is computed from noisy codes, so A gains the
// noise covariance of the regressors and the minimiser is pulled towards directions in
// which that is small (attenuation). Measured on our synthetic look-around (sRGB, K = 5,
// model floor 0.006 in log f^-1): 0.014 with quantisation alone, 0.025 with the noise of
// a box-filtered 64x48 thumbnail, 0.39 with five times that. For this homogeneous
// problem the consistent estimate is total least squares in the noise metric: with the
// exposures eliminated (Schur complement; min over e of x^T A x = a^T S a),
//   S = A_aa - A_ae A_ee^-1 A_ea,
// and the weighted noise covariance of the regressors (first order in the code noise),
//   C = sum w (s_a^2 phi'(y_a) phi'(y_a)^T + s_b^2 phi'(y_b) phi'(y_b)^T),
//   s^2 = (kCodeVariance + local variance) / 255^2   (code noise in y units),
// a minimises the Rayleigh quotient a^T S a / a^T C a: the eigenvector of the smallest
// eigenvalue of L^-1 S L^-T (C = L L^T), a = L^-T z. At the truth a^T S a is the noise
// alone, a^T C a in expectation, up to the noise's overall level, which need not be
// known (only its structure over pixels and codes). The quotient is scale-free, so the
// eigenvector's scale is arbitrary (this is the exponential ambiguity): it is fixed
// explicitly afterwards (the gamma of radiometry.h, from the prior or from known
// exposures); its sign makes mean_c g_c(128/255) < 0 (f^-1 < 1 below white).
// IRLS around it: Cauchy weights on u = sqrt(w_base) r, c = 2.385 * 1.4826 median |u| of
// the previous pass (the first pass unweighted), the residuals r taken with a scaled to
// the prior (gamma closed form, below) and e = -A_ee^-1 A_ea a.
// No pull towards the prior here: at the minimum the data term is at the noise level, so
// any pull dominates; measured, a pull of 1e-3 of the data weight towards sRGB's shape
// (even modulo scale and offset) took the shoulder curve from 0.03 to 0.06 in log f^-1.
struct JointSolve {
  bool ok = false;
  std::string message;
  ResponseModel response;
};

// gamma minimising sum_{c, m = 16..240} (gamma g_c(y_m) - g_prior,c(y_m))^2.
double gammaToPrior(const ResponseModel& m, const ResponseModel& prior) {
  double num = 0, den = 0;
  for (int c = 0; c < 3; ++c)
    for (int code = kGammaLoCode; code <= kGammaHiCode; ++code) {
      const double g = m.logInverse(c, code / 255.0), gp = prior.logInverse(c, code / 255.0);
      num += g * gp, den += g * g;
    }
  return den > 0.0 ? num / den : 0.0;
}

void scaleResponse(ResponseModel& m, double gamma) {
  for (auto& ch : m.a)
    for (double& v : ch) v *= gamma;
}

JointSolve solveShapeTls(const Gauge& g, const std::vector<Pair>& pairs, const std::vector<Sample>& samples, const ModelTables& weightModel,
                         const std::vector<double>& initialE, const RadiometryOptions& o) {
  JointSolve out;
  const ResponseModel& prior = o.prior;
  const int K = prior.terms, nA = 3 * K, nE = g.unknowns;
  const auto KA = static_cast<std::size_t>(nA), NE = static_cast<std::size_t>(nE), N = KA + NE;
  ResponseModel current = prior;
  std::vector<double> e = initialE;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (g.unknown[i] < 0) e[i] = 0.0;  // this gauge: every fixed image at 0

  const BasisTable basis(K);
  // phi at the 256 codes (image a's samples are exact codes).
  std::vector<double> phiCode(static_cast<std::size_t>(kCodeCount * K), 0.0);
  for (int code = 1; code < kCodeCount; ++code) basisAt(code / 255.0, K, &phiCode[static_cast<std::size_t>(code * K)]);
  std::vector<float> baseW;
  baseW.reserve(samples.size() * 3);
  for (const auto& p : pairs)
    for (std::size_t s = p.begin; s < p.end; ++s)
      for (int c = 0; c < 3; ++c)
        baseW.push_back(p.rejected ? 0.0f : static_cast<float>(sampleWeight(samples[s], c, weightModel, p.groupFactor, o.robust)));

  std::vector<float> sqrtW(baseW.size());
  for (std::size_t k = 0; k < baseW.size(); ++k) sqrtW[k] = std::sqrt(baseW[k]);
  std::vector<double> u;
  u.reserve(baseW.size());
  double cauchy = 0;
  const int iterations = o.robust ? std::max(1, o.robustIterations) : 1;
  // C from weight histograms: per channel, the summed weight of the equations whose
  // pixel in a has each code, and whose value in b falls in each 1/16-code bin (phi' is
  // tabulated there); C = s^2 sum_bins W_bin phi'(bin) phi'(bin)^T. Equivalent to the
  // per-equation sum up to the binning of b (a metric needs no more).
  std::vector<double> histA(static_cast<std::size_t>(3 * kCodeCount)), histB(static_cast<std::size_t>(3 * (kFineLast + 1)));
  const double noise = kCodeVariance / (255.0 * 255.0);
  for (int it = 0; it < iterations; ++it) {
    std::vector<double> A(N * N, 0.0), C(KA * KA, 0.0);
    std::fill(histA.begin(), histA.end(), 0.0);
    std::fill(histB.begin(), histB.end(), 0.0);
    u.clear();
    std::size_t eq = 0;
    double phiB[kMaxResponseTerms], d[kMaxResponseTerms];
    for (const auto& p : pairs) {
      double S[3][kMaxResponseTerms][kMaxResponseTerms] = {};
      double v[3][kMaxResponseTerms] = {}, W[3] = {};
      for (std::size_t s = p.begin; s < p.end; ++s) {
        const Sample& sm = samples[s];
        for (int c = 0; c < 3; ++c, ++eq) {
          double w = baseW[eq];
          if (w <= 0.0) continue;
          const int codeA = sm.codeA[static_cast<std::size_t>(c)];
          const double* phiA = &phiCode[static_cast<std::size_t>(codeA * K)];
          const double yb = sm.yB[static_cast<std::size_t>(c)];
          basis.at(yb, phiB, nullptr);
          double r = -e[static_cast<std::size_t>(p.a)] + e[static_cast<std::size_t>(p.b)];
          for (int k = 0; k < K; ++k) {
            d[k] = phiA[k] - phiB[k];
            r += current.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] * d[k];
          }
          const double z = r * sqrtW[eq];
          u.push_back(z);
          if (o.robust && cauchy > 0.0) w /= 1.0 + (z / cauchy) * (z / cauchy);
          for (int k = 0; k < K; ++k) {
            const double wd = w * d[k];
            v[c][k] += wd;
            for (int l = k; l < K; ++l) S[c][k][l] += wd * d[l];
          }
          W[c] += w;
          histA[static_cast<std::size_t>(c * kCodeCount + codeA)] += w;
          histB[static_cast<std::size_t>(c * (kFineLast + 1)) + static_cast<std::size_t>(std::clamp(static_cast<int>(yb * kFineLast + 0.5), 1, kFineLast))] += w;
        }
      }
      if (p.rejected) continue;
      const int ua = g.unknown[static_cast<std::size_t>(p.a)], ub = g.unknown[static_cast<std::size_t>(p.b)];
      const std::size_t ea = KA + static_cast<std::size_t>(ua), eb = KA + static_cast<std::size_t>(ub);
      for (int c = 0; c < 3; ++c) {
        const std::size_t base = static_cast<std::size_t>(c * K);
        for (int k = 0; k < K; ++k) {
          const std::size_t rk = base + static_cast<std::size_t>(k);
          for (int l = k; l < K; ++l) A[rk * N + base + static_cast<std::size_t>(l)] += S[c][k][l];
          if (ua >= 0) A[rk * N + ea] -= v[c][k];
          if (ub >= 0) A[rk * N + eb] += v[c][k];
        }
        if (ua >= 0) A[ea * N + ea] += W[c];
        if (ub >= 0) A[eb * N + eb] += W[c];
        if (ua >= 0 && ub >= 0) A[std::min(ea, eb) * N + std::max(ea, eb)] -= W[c];
      }
    }
    {
      std::vector<double> tmp = u;  // residuals of the previous solution: the next pass's robust scale
      cauchy = kCauchyC * 1.4826 * std::max(medianAbs(tmp), 1e-12);
    }
    double dphi[kMaxResponseTerms];
    for (int c = 0; c < 3; ++c) {
      const std::size_t base = static_cast<std::size_t>(c * K);
      auto addOuter = [&](double weight) {
        for (int k = 0; k < K; ++k)
          for (int l = k; l < K; ++l) C[(base + static_cast<std::size_t>(k)) * KA + base + static_cast<std::size_t>(l)] += weight * dphi[k] * dphi[l];
      };
      for (int code = 1; code < kCodeCount; ++code) {
        const double wsum = histA[static_cast<std::size_t>(c * kCodeCount + code)];
        if (wsum <= 0.0) continue;
        basisSlopeAt(code / 255.0, K, dphi);
        addOuter(noise * wsum);
      }
      for (int i = kFineFirst; i <= kFineLast; ++i) {
        const double wsum = histB[static_cast<std::size_t>(c * (kFineLast + 1) + i)];
        if (wsum <= 0.0) continue;
        basisSlopeAt(static_cast<double>(i) / kFineLast, K, dphi);
        addOuter(noise * wsum);
      }
    }
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = i + 1; j < N; ++j) A[j * N + i] = A[i * N + j];
    for (std::size_t i = 0; i < KA; ++i)
      for (std::size_t j = i + 1; j < KA; ++j) C[j * KA + i] = C[i * KA + j];

    // Schur complement: X = A_ee^-1 A_ea (NE x KA), S = A_aa - A_ae X.
    std::vector<double> X(NE * KA, 0.0);
    if (nE > 0) {
      std::vector<double> Aee(NE * NE);
      for (std::size_t i = 0; i < NE; ++i)
        for (std::size_t j = 0; j < NE; ++j) Aee[i * NE + j] = A[(KA + i) * N + KA + j];
      Cholesky chE;
      if (!chE.factor(std::move(Aee), nE)) return out.message = "the exposure block of the normal equations is singular", out;
      std::vector<double> col(NE);
      for (std::size_t k = 0; k < KA; ++k) {
        for (std::size_t i = 0; i < NE; ++i) col[i] = A[(KA + i) * N + k];
        chE.solve(col.data());
        for (std::size_t i = 0; i < NE; ++i) X[i * KA + k] = col[i];
      }
    }
    std::vector<double> Sm(KA * KA);
    for (std::size_t k = 0; k < KA; ++k)
      for (std::size_t l = 0; l < KA; ++l) {
        double v = A[k * N + l];
        for (std::size_t i = 0; i < NE; ++i) v -= A[k * N + KA + i] * X[i * KA + l];
        Sm[k * KA + l] = v;
      }
    // Generalised eigenproblem S a = lambda C a, in Jacobi-scaled coordinates (D = diag(C)^-1/2,
    // the monomial basis spans orders of magnitude) through P = (D C D)^-1/2:
    //   M = P D S D P,  M z = lambda z,  a = D P z.
    cv::Mat Dm = cv::Mat::zeros(nA, nA, CV_64F);
    for (int k = 0; k < nA; ++k) {
      const double ckk = C[static_cast<std::size_t>(k) * KA + static_cast<std::size_t>(k)];
      if (!(ckk > 0.0)) return out.message = "the noise covariance of the response is singular (samples cover too few codes)", out;
      Dm.at<double>(k, k) = 1.0 / std::sqrt(ckk);
    }
    const cv::Mat Cm(nA, nA, CV_64F, C.data()), Smat(nA, nA, CV_64F, Sm.data());
    cv::Mat cScaled = Dm * Cm * Dm, cValues, cVectors;
    cScaled = 0.5 * (cScaled + cScaled.t());
    cv::eigen(cScaled, cValues, cVectors);  // rows are eigenvectors, values descending
    if (!(cValues.at<double>(nA - 1) > 1e-12 * cValues.at<double>(0)))
      return out.message = "the noise covariance of the response is singular (samples cover too few codes)", out;
    cv::Mat invSqrt = cv::Mat::zeros(nA, nA, CV_64F);
    for (int k = 0; k < nA; ++k) invSqrt.at<double>(k, k) = 1.0 / std::sqrt(cValues.at<double>(k));
    const cv::Mat P = cVectors.t() * invSqrt * cVectors;
    cv::Mat M = P * Dm * Smat * Dm * P;
    M = 0.5 * (M + M.t());
    cv::Mat values, vectors;
    cv::eigen(M, values, vectors);  // descending
    const cv::Mat z = vectors.row(nA - 1).t();
    const cv::Mat aVec = Dm * P * z;
    if (!cv::checkRange(aVec)) return out.message = "the response eigenproblem has no finite solution", out;
    ResponseModel next = prior;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < K; ++k) next.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = aVec.at<double>(c * K + k);
    double g128 = 0;
    for (int c = 0; c < 3; ++c) g128 += next.logInverse(c, 128.0 / 255.0);
    if (!(std::abs(g128) > 0.0) || !finite(g128)) return out.message = "the solved response is degenerate", out;
    const double gamma = gammaToPrior(next, prior);
    if (!(gamma > 0.0) && !(gamma < 0.0)) return out.message = "the solved response is degenerate (no scale matches the prior)", out;
    scaleResponse(next, gamma);  // also fixes the sign when g128 had the wrong one: gamma < 0 then
    current = next;
    // e = -X a (this gauge has every fixed exposure at 0).
    std::vector<double> x(N, 0.0);
    for (std::size_t i = 0; i < NE; ++i) {
      double v = 0;
      for (std::size_t k = 0; k < KA; ++k) v -= X[i * KA + k] * current.a[k / static_cast<std::size_t>(K)][k % static_cast<std::size_t>(K)];
      x[KA + i] = v;
    }
    e = exposuresOf(g, x, KA);
  }
  if (auto err = current.checkMonotonic(); !err.empty()) return out.message = err, out;
  out.ok = true;
  out.response = current;
  return out;
}

// ---- Monotonic repair: constrained least squares with penalties ----
//
// Used when the errors-in-variables solution is not monotonic. Same equations, plain
// (attenuation-biased, see above) weighted least squares, with the real gauge.
//
// Unknowns x = (a_{c,k} for c = R, G, B, k < K; then the unknown e_i). For each sample s
// of a pair (a, b) and channel c, with d_k = phi_k(y_a) - phi_k(y_b), phi_k(y) = log(y) y^k:
//   sum_k a_{c,k} d_k - e_a + e_b = 0                       (weight w = w_base * w_robust)
// (fixed e move to the right-hand side). Normal equations A x = rhs, accumulated per pair
// (every sample of a pair touches the same e's): per channel S = sum w d d^T, v = sum w d,
// W = sum w. Added to them:
// - the prior pull, at codes m = 8, 16, .., 248 and each channel,
//     lambda (sum_k a_{c,k} phi_k(y_m) - g_prior,c(y_m))^2,
//   lambda = priorPull * (sum of data weights) / 93;
// - when the scale is not fixed by known exposures, the constraint h^T x = beta,
//     h_{c,k} = phi_k(128/255) / 3,  beta = mean_c g_prior,c(128/255),
//   imposed by eliminating x_0 = a_{R,0} = (beta - sum_{m>0} h_m x_m) / h_0: with
//   t_m = -h_m / h_0 and p_0 = beta / h_0, the reduced system is
//     A'_{mn} = A_mn + t_m A_0n + A_m0 t_n + t_m t_n A_00,
//     rhs'_m = rhs_m - A_m0 p_0 + t_m (rhs_0 - A_00 p_0)        (m, n > 0);
// - after a non-monotonic solution, penalties mu (g_c'(y_m) - s_m)^2 at the codes where
//   g_c' <= 0 (g_c' is linear in a), s_m = 0.2 g_prior,c'(y_m), mu ten times the
//   largest diagonal entry of A's response block over |phi'(y_m)|^2: up to 4 rounds,
//   the penalised codes accumulating; still not monotonic -> rejected.
// IRLS: Cauchy weights on u = sqrt(w_base) r with c = 2.385 * 1.4826 median |u| from the
// previous iteration (the first from the exposure-only solution and the prior).
// Then (no known exposure span) the scale gamma of the family, closed form
//   gamma = sum_{c, m = 16..240} g_c(y_m) g_prior,c(y_m) / sum g_c(y_m)^2,
// applied to a (the anchoring to the prior then fits gamma again, with the offsets).
JointSolve solveJointConstrained(const Gauge& g, const std::vector<Pair>& pairs, const std::vector<Sample>& samples, const ModelTables& weightModel,
                                 const std::vector<double>& initialE, const RadiometryOptions& o) {
  JointSolve out;
  const ResponseModel& prior = o.prior;
  const int K = prior.terms;
  const int nA = 3 * K;
  const int n = nA + g.unknowns;
  const auto N = static_cast<std::size_t>(n);
  const bool constrained = !g.scaleFromData;
  ResponseModel current = prior;
  std::vector<double> e = initialE;

  // Base weights per equation (fixed over the iterations) and the robust scale.
  std::vector<float> baseW;
  baseW.reserve(samples.size() * 3);
  for (const auto& p : pairs)
    for (std::size_t s = p.begin; s < p.end; ++s)
      for (int c = 0; c < 3; ++c) baseW.push_back(p.rejected ? 0.0f : static_cast<float>(sampleWeight(samples[s], c, weightModel, p.groupFactor, o.robust)));
  double totalW = 0;
  for (float w : baseW) totalW += w;

  const BasisTable basis(K);
  double phiRef[kMaxResponseTerms];
  basisAt(128.0 / 255.0, K, phiRef);
  double beta = 0;
  for (int c = 0; c < 3; ++c) beta += prior.logInverse(c, 128.0 / 255.0) / 3.0;

  std::vector<std::pair<int, int>> penalised;  // (channel, code)
  std::vector<double> u;
  u.reserve(baseW.size());
  double cauchy = 0;  // 0: no robust weights yet

  // Residuals of the current solution -> robust scale for the next accumulation.
  auto updateScale = [&] {
    u.clear();
    std::size_t eq = 0;
    double phiA[kMaxResponseTerms], phiB[kMaxResponseTerms];
    for (const auto& p : pairs)
      for (std::size_t s = p.begin; s < p.end; ++s)
        for (int c = 0; c < 3; ++c, ++eq) {
          if (baseW[eq] <= 0.0f) continue;
          basis.at(samples[s].codeA[static_cast<std::size_t>(c)] / 255.0, phiA, nullptr);
          basis.at(samples[s].yB[static_cast<std::size_t>(c)], phiB, nullptr);
          double r = -e[static_cast<std::size_t>(p.a)] + e[static_cast<std::size_t>(p.b)];
          for (int k = 0; k < K; ++k) r += current.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] * (phiA[k] - phiB[k]);
          u.push_back(r * std::sqrt(static_cast<double>(baseW[eq])));
        }
    cauchy = kCauchyC * 1.4826 * std::max(medianAbs(u), 1e-12);
  };

  const int iterations = o.robust ? std::max(1, o.robustIterations) : 1;
  for (int round = 0; round < 5; ++round) {
    for (int it = 0; it < iterations; ++it) {
      if (o.robust) updateScale();
      std::vector<double> A(N * N, 0.0), rhs(N, 0.0);
      std::size_t eq = 0;
      double phiA[kMaxResponseTerms], phiB[kMaxResponseTerms], d[kMaxResponseTerms];
      for (const auto& p : pairs) {
        double S[3][kMaxResponseTerms][kMaxResponseTerms] = {}, v[3][kMaxResponseTerms] = {}, W[3] = {};
        for (std::size_t s = p.begin; s < p.end; ++s)
          for (int c = 0; c < 3; ++c, ++eq) {
            double w = baseW[eq];
            if (w <= 0.0) continue;
            basis.at(samples[s].codeA[static_cast<std::size_t>(c)] / 255.0, phiA, nullptr);
            basis.at(samples[s].yB[static_cast<std::size_t>(c)], phiB, nullptr);
            double r = -e[static_cast<std::size_t>(p.a)] + e[static_cast<std::size_t>(p.b)];
            for (int k = 0; k < K; ++k) {
              d[k] = phiA[k] - phiB[k];
              r += current.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] * d[k];
            }
            if (o.robust) {
              const double z = r * std::sqrt(w) / cauchy;
              w /= 1.0 + z * z;
            }
            for (int k = 0; k < K; ++k) {
              v[c][k] += w * d[k];
              for (int l = k; l < K; ++l) S[c][k][l] += w * d[k] * d[l];
            }
            W[c] += w;
          }
        if (p.rejected) continue;
        const int ua = g.unknown[static_cast<std::size_t>(p.a)], ub = g.unknown[static_cast<std::size_t>(p.b)];
        const double q = (ua < 0 ? g.fixedLog[static_cast<std::size_t>(p.a)] : 0.0) - (ub < 0 ? g.fixedLog[static_cast<std::size_t>(p.b)] : 0.0);
        const std::size_t ea = static_cast<std::size_t>(nA + ua), eb = static_cast<std::size_t>(nA + ub);
        for (int c = 0; c < 3; ++c) {
          const std::size_t base = static_cast<std::size_t>(c * K);
          for (int k = 0; k < K; ++k) {
            const std::size_t rk = base + static_cast<std::size_t>(k);
            for (int l = k; l < K; ++l) A[rk * N + base + static_cast<std::size_t>(l)] += S[c][k][l];
            rhs[rk] += q * v[c][k];
            if (ua >= 0) A[rk * N + ea] -= v[c][k];
            if (ub >= 0) A[rk * N + eb] += v[c][k];
          }
          if (ua >= 0) A[ea * N + ea] += W[c], rhs[ea] -= q * W[c];
          if (ub >= 0) A[eb * N + eb] += W[c], rhs[eb] += q * W[c];
          if (ua >= 0 && ub >= 0) A[std::min(ea, eb) * N + std::max(ea, eb)] -= W[c];
        }
      }
      // Prior pull.
      if (o.priorPull > 0.0) {
        const double lambda = o.priorPull * totalW / 93.0;
        double phi[kMaxResponseTerms];
        for (int m = 8; m <= 248; m += 8) {
          basisAt(m / 255.0, K, phi);
          for (int c = 0; c < 3; ++c) {
            const std::size_t base = static_cast<std::size_t>(c * K);
            const double target = prior.logInverse(c, m / 255.0);
            for (int k = 0; k < K; ++k) {
              for (int l = k; l < K; ++l) A[(base + static_cast<std::size_t>(k)) * N + base + static_cast<std::size_t>(l)] += lambda * phi[k] * phi[l];
              rhs[base + static_cast<std::size_t>(k)] += lambda * phi[k] * target;
            }
          }
        }
      }
      // Monotonicity penalties.
      if (!penalised.empty()) {
        double diagMax = 0;
        for (int k = 0; k < nA; ++k) diagMax = std::max(diagMax, A[static_cast<std::size_t>(k) * N + static_cast<std::size_t>(k)]);
        double dphi[kMaxResponseTerms];
        for (const auto& [c, code] : penalised) {
          const double y = code / 255.0;
          basisSlopeAt(y, K, dphi);
          double norm2 = 0;
          for (int k = 0; k < K; ++k) norm2 += dphi[k] * dphi[k];
          const double mu = 10.0 * diagMax / norm2, target = 0.2 * prior.logInverseSlope(c, y);
          const std::size_t base = static_cast<std::size_t>(c * K);
          for (int k = 0; k < K; ++k) {
            for (int l = k; l < K; ++l) A[(base + static_cast<std::size_t>(k)) * N + base + static_cast<std::size_t>(l)] += mu * dphi[k] * dphi[l];
            rhs[base + static_cast<std::size_t>(k)] += mu * dphi[k] * target;
          }
        }
      }
      for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = i + 1; j < N; ++j) A[j * N + i] = A[i * N + j];

      std::vector<double> x;
      if (constrained) {
        // Eliminate x_0 through h^T x = beta (see above).
        const std::size_t M = N - 1;
        std::vector<double> h(N, 0.0), t(M);
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < K; ++k) h[static_cast<std::size_t>(c * K + k)] = phiRef[k] / 3.0;
        const double p0 = beta / h[0];
        for (std::size_t m = 0; m < M; ++m) t[m] = -h[m + 1] / h[0];
        std::vector<double> Ar(M * M), br(M);
        const double A00 = A[0];
        for (std::size_t m = 0; m < M; ++m) {
          const double Am0 = A[(m + 1) * N];
          for (std::size_t k = 0; k < M; ++k)
            Ar[m * M + k] = A[(m + 1) * N + k + 1] + t[m] * A[k + 1] + Am0 * t[k] + t[m] * t[k] * A00;
          br[m] = rhs[m + 1] - Am0 * p0 + t[m] * (rhs[0] - A00 * p0);
        }
        if (!solveSpd(std::move(Ar), br, static_cast<int>(M))) return out.message = "the joint normal equations are singular", out;
        x.assign(N, 0.0);
        x[0] = p0;
        for (std::size_t m = 0; m < M; ++m) x[0] += t[m] * br[m], x[m + 1] = br[m];
      } else {
        x = rhs;
        if (!solveSpd(std::move(A), x, n)) return out.message = "the joint normal equations are singular", out;
      }
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < K; ++k) current.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(c * K + k)];
      e = exposuresOf(g, x, static_cast<std::size_t>(nA));
    }
    // Monotonic over every code? Else penalise where not, and solve again.
    bool monotonic = true;
    for (int c = 0; c < 3; ++c)
      for (int code = 1; code <= 254; ++code)
        if (!(current.logInverseSlope(c, code / 255.0) > 0.0)) {
          monotonic = false;
          if (std::find(penalised.begin(), penalised.end(), std::make_pair(c, code)) == penalised.end()) penalised.push_back({c, code});
        }
    if (monotonic) break;
    if (round == 4) {
      out.message = "the solved response is not monotonic even with monotonicity penalties: " + current.checkMonotonic();
      return out;
    }
  }

  if (constrained) {
    double num = 0, den = 0;
    for (int c = 0; c < 3; ++c)
      for (int m = kGammaLoCode; m <= kGammaHiCode; ++m) {
        const double gc = current.logInverse(c, m / 255.0), gp = prior.logInverse(c, m / 255.0);
        num += gc * gp, den += gc * gc;
      }
    if (!(den > 0.0) || !(num > 0.0)) return out.message = "the solved response is degenerate (no scale matches the prior)", out;
    const double gamma = num / den;
    for (auto& ch : current.a)
      for (double& v : ch) v *= gamma;
  }
  if (auto err = current.checkMonotonic(); !err.empty()) return out.message = err, out;
  out.ok = true;
  out.response = current;
  return out;
}

// ---- Anchoring the solved shape: what the data cannot determine comes from the prior ----
//
// The data determine g_c on the codes they cover only up to the scale gamma (the
// exponential ambiguity) and, per channel, an additive constant b_c: the equations see
// differences g_c(y_a) - g_c(y_b) only. The model's g_c(1) = 0 fixes b_c by
// extrapolating the shape from the highest usable code (249) to 255, which is wrong
// for curves that compress much of the linear range into the last codes (an S-curve
// with a = 1.6 has log f^-1(249/255) = -0.21: measured, the extrapolated offset made a
// 0.07 log error while the shape modulo constants was within 0.002). So both come from
// the prior, in closed form:
//   min_{gamma, b} sum_{c, m = 16..240} (gamma g_c(y_m) + b_c - g_prior,c(y_m))^2
//   gamma = (sum g g_p - sum_c S_c P_c / n) / (sum g^2 - sum_c S_c^2 / n),
//   b_c = (P_c - gamma S_c) / n,   S_c = sum_m g_c(y_m), P_c = sum_m g_prior,c(y_m), n = 225
// (with known exposures gamma is given and only b_c is fitted); then the model (with
// g(1) = 0) is fitted to gamma g_c + b_c over codes 16..240 (ResponseModel::fromTable).
// With the sRGB prior the offsets are sRGB's; with a calibration they are the camera's.
struct AnchoredResponse {
  bool ok = false;
  std::string message;
  ResponseModel model;
};

AnchoredResponse anchorToPrior(const ResponseModel& shape, const ResponseModel& prior, double knownGamma) {
  AnchoredResponse out;
  constexpr int n = kGammaHiCode - kGammaLoCode + 1;
  double sgp = 0, sgg = 0, S[3] = {}, P[3] = {};
  for (int c = 0; c < 3; ++c)
    for (int m = kGammaLoCode; m <= kGammaHiCode; ++m) {
      const double g = shape.logInverse(c, m / 255.0), gp = prior.logInverse(c, m / 255.0);
      sgp += g * gp, sgg += g * g, S[c] += g, P[c] += gp;
    }
  double gamma = knownGamma;
  if (!(gamma > 0.0)) {
    double num = sgp, den = sgg;
    for (int c = 0; c < 3; ++c) num -= S[c] * P[c] / n, den -= S[c] * S[c] / n;
    gamma = den > 0.0 ? num / den : 0.0;
  }
  if (!(gamma > 0.0) || !finite(gamma)) return out.message = "the solved response is degenerate (no positive scale matches the prior)", out;
  ResponseTable table;
  for (auto& ch : table) ch.fill(std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < 3; ++c) {
    const double b = (P[c] - gamma * S[c]) / n;
    for (int m = kGammaLoCode; m <= kGammaHiCode; ++m)
      table[static_cast<std::size_t>(c)][static_cast<std::size_t>(m)] = std::exp(gamma * shape.logInverse(c, m / 255.0) + b);
  }
  const ResponseFit fit = ResponseModel::fromTable(table, shape.terms, kGammaLoCode, kGammaHiCode);
  if (fit.ok && fit.model.checkMonotonic().empty()) {
    out.ok = true;
    out.model = fit.model;
    return out;
  }
  // The prior's offsets are not reachable by a monotonic model with g(1) = 0 (the shape
  // would have to turn back between 240 and 255): keep the offsets the model's own
  // extrapolation gives, with the same gamma.
  out.model = shape;
  scaleResponse(out.model, gamma);
  if (auto e = out.model.checkMonotonic(); !e.empty()) return out.message = "solved response: " + e, out;
  out.ok = true;
  out.message = "the prior's per-channel offsets are not reachable by a monotonic model: offsets extrapolated to code 255";
  return out;
}


// Bins of [lo, hi] that at least kMinSamplesPerBin samples fall in, in the worst channel.
int filledCodeBins(const std::vector<Pair>& pairs, const std::vector<Sample>& samples, int lo, int hi) {
  const int bins = (hi - lo) / kCodeBinWidth + 1;
  std::vector<std::array<int, 3>> count(static_cast<std::size_t>(bins), {0, 0, 0});
  for (const auto& p : pairs) {
    if (p.rejected) continue;
    for (std::size_t s = p.begin; s < p.end; ++s)
      for (int c = 0; c < 3; ++c) {
        count[static_cast<std::size_t>((samples[s].codeA[static_cast<std::size_t>(c)] - lo) / kCodeBinWidth)][static_cast<std::size_t>(c)]++;
        const int cb = std::clamp(nearestCode(samples[s].yB[static_cast<std::size_t>(c)]), lo, hi);
        count[static_cast<std::size_t>((cb - lo) / kCodeBinWidth)][static_cast<std::size_t>(c)]++;
      }
  }
  int worst = bins;
  for (int c = 0; c < 3; ++c) {
    int filled = 0;
    for (const auto& b : count) filled += b[static_cast<std::size_t>(c)] >= kMinSamplesPerBin;
    worst = std::min(worst, filled);
  }
  return worst;
}

std::string validateOptions(const RadiometryOptions& o) {
  if (auto e = o.prior.validate(); !e.empty()) return "prior: " + e;
  if (auto e = o.prior.checkMonotonic(o.lowCode, o.highCode); !e.empty()) return "prior: " + e;
  if (!(o.minExposureSpanStops >= 0.0) || !finite(o.minExposureSpanStops)) return "minExposureSpanStops must be a finite number >= 0";
  if (o.maxSamplesPerPair < kMinSamplesPerPair || o.maxSamplesPerPair > 4096) return "maxSamplesPerPair must be 8..4096";
  if (o.maxPairsPerImage < 1 || o.maxPairsPerImage > 64) return "maxPairsPerImage must be 1..64";
  if (o.lowCode < 1 || o.highCode > 254 || o.highCode - o.lowCode < 2 * kCodeBinWidth)
    return "lowCode and highCode must satisfy 1 <= lowCode, lowCode + 16 <= highCode <= 254";
  if (!(o.crossGroupWeight > 0.0) || o.crossGroupWeight > 1.0) return "crossGroupWeight must be in (0, 1]";
  if (o.robustIterations < 0 || o.robustIterations > 20) return "robustIterations must be 0..20";
  if (!(o.priorPull >= 0.0) || !finite(o.priorPull)) return "priorPull must be a finite number >= 0";
  return {};
}

}  // namespace

struct RadiometryStore::CurrentTables : ModelTables {
  explicit CurrentTables(ModelTables t) : ModelTables(std::move(t)) {}
};

// ---- The store ----

std::string RadiometryStore::addImage(std::int64_t id, const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb,
                                      int width, int height, double knownExposureSeconds, int group) {
  if (mIndex.count(id) != 0) return "image id " + std::to_string(id) + " is already in the store";
  if (auto e = checkImageInput(worldFromCamera, intrinsics, rgb, width, height); !e.empty()) return e;
  if (!finite(knownExposureSeconds) || knownExposureSeconds < 0.0)
    return "known exposure must be 0 (unknown) or a positive finite number of seconds";
  mIndex[id] = mImages.size();
  mImages.push_back(prepareImage(id, worldFromCamera, intrinsics, rgb, width, height, knownExposureSeconds, group));
  return {};
}

bool RadiometryStore::removeImage(std::int64_t id) {
  const auto it = mIndex.find(id);
  if (it == mIndex.end()) return false;
  mImages.erase(mImages.begin() + static_cast<std::ptrdiff_t>(it->second));  // keeps the order: the gauge stays the first added
  mIndex.clear();
  for (std::size_t i = 0; i < mImages.size(); ++i) mIndex[mImages[i].id] = i;
  return true;
}

bool RadiometryStore::hasImage(std::int64_t id) const { return mIndex.count(id) != 0; }

// The public calls catch what OpenCV or the allocator might throw: nothing leaves the API.
RadiometryResult RadiometryStore::solve(const RadiometryOptions& o) {
  countOpenCvEntry();
  try {
    return solveImpl(o);
  } catch (const std::exception& e) {
    RadiometryResult r;
    r.response = o.prior;
    r.message = std::string("internal error: ") + e.what();
    mCurrent = r;
    mCurrentSampling = SamplingOptions::of(o);
    return r;
  }
}

SamplingOptions SamplingOptions::of(const RadiometryOptions& o) {
  SamplingOptions s;
  s.maxSamplesPerPair = o.maxSamplesPerPair;
  s.maxPairsPerImage = o.maxPairsPerImage;
  s.lowCode = o.lowCode, s.highCode = o.highCode;
  s.crossGroupWeight = o.crossGroupWeight;
  s.robust = o.robust;
  return s;
}

// The same state a solve leaves: the result, its sampling, and (when ok) its response's tables.
void RadiometryStore::adopt(const RadiometryResult& result, const SamplingOptions& sampling) {
  mCurrent = result;
  mCurrentSampling = sampling;
  if (result.ok) mCurrentTables = std::make_shared<const CurrentTables>(ModelTables(result.response));
}

ExposureEstimate RadiometryStore::estimateExposure(const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb, int width,
                                                   int height, int group) const {
  try {
    return estimateImpl(worldFromCamera, intrinsics, rgb, width, height, group);
  } catch (const std::exception& e) {
    ExposureEstimate out;
    out.message = std::string("internal error: ") + e.what();
    return out;
  }
}

RadiometryResult RadiometryStore::solveImpl(const RadiometryOptions& o) {
  RadiometryResult r;
  r.response = o.prior;
  auto fail = [&](std::string message) {
    r.ok = false;
    r.message = std::move(message);
    mCurrent = r;
    mCurrentSampling = SamplingOptions::of(o);
    return r;
  };
  if (auto e = validateOptions(o); !e.empty()) return fail("invalid options: " + e);
  if (mImages.empty()) return fail("the store is empty");
  if (mImages.size() < 2) return fail("fewer than 2 images: exposure ratios need overlapping pairs");
  const int n = static_cast<int>(mImages.size());
  const ModelTables priorTables(o.prior);

  // Pairs: each image with its nearest overlap candidates by optical axis.
  std::vector<std::vector<std::pair<double, int>>> partners(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (mayOverlap(mImages[static_cast<std::size_t>(i)], mImages[static_cast<std::size_t>(j)])) {
        const double angle = std::acos(std::clamp(glm::dot(mImages[static_cast<std::size_t>(i)].axis, mImages[static_cast<std::size_t>(j)].axis), -1.0, 1.0));
        partners[static_cast<std::size_t>(i)].push_back({angle, j});
        partners[static_cast<std::size_t>(j)].push_back({angle, i});
      }
  std::vector<std::pair<int, int>> candidates;
  for (int i = 0; i < n; ++i) {
    auto& list = partners[static_cast<std::size_t>(i)];
    std::sort(list.begin(), list.end());
    for (std::size_t k = 0; k < list.size() && k < static_cast<std::size_t>(o.maxPairsPerImage); ++k)
      candidates.push_back({std::min(i, list[k].second), std::max(i, list[k].second)});
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  std::vector<Pair> pairs;
  std::vector<Sample> samples;
  long inBounds = 0, usable = 0;
  for (const auto& [i, j] : candidates) {
    const StoredImage &a = mImages[static_cast<std::size_t>(i)], &b = mImages[static_cast<std::size_t>(j)];
    Pair p;
    p.a = i, p.b = j;
    p.begin = samples.size();
    const SampleCounts counts = sampleOverlap(a, b, o.lowCode, o.highCode, o.maxSamplesPerPair, samples);
    inBounds += counts.inBounds;
    usable += counts.usable;
    p.end = samples.size();
    if (p.end - p.begin < static_cast<std::size_t>(kMinSamplesPerPair)) {
      samples.resize(p.begin);
      continue;
    }
    p.groupFactor = a.group == b.group ? 1.0 : o.crossGroupWeight;
    pairs.push_back(p);
  }
  if (inBounds == 0) return fail("no two images overlap (their optical axes are farther apart than their fields of view)");
  if (pairs.empty())
    return fail(usable == 0 ? "no usable samples: every overlapping pixel is clipped or black (a channel outside codes " +
                                  std::to_string(o.lowCode) + ".." + std::to_string(o.highCode) + ") in one of the images"
                            : "no usable samples: no overlapping pair has 8 pixels within codes " + std::to_string(o.lowCode) + ".." +
                                  std::to_string(o.highCode));

  // Exposures with the prior response.
  Gauge gauge = makeGauge(mImages, pairs, o.minExposureSpanStops);
  const auto priorRatios = pairRatios(pairs, samples, priorTables, priorTables, o.robust);
  ExposureSolve exposures = solveExposures(gauge, pairs, priorRatios, o, mImages);
  if (!exposures.ok) return fail("the exposure normal equations are singular");
  auto spanOf = [&](const std::vector<double>& e) {
    std::vector<double> lo(static_cast<std::size_t>(gauge.components), 1e300), hi(static_cast<std::size_t>(gauge.components), -1e300);
    for (int i = 0; i < n; ++i) {
      const auto c = static_cast<std::size_t>(gauge.component[static_cast<std::size_t>(i)]);
      lo[c] = std::min(lo[c], e[static_cast<std::size_t>(i)]), hi[c] = std::max(hi[c], e[static_cast<std::size_t>(i)]);
    }
    double span = 0;
    for (std::size_t c = 0; c < lo.size(); ++c) span = std::max(span, (hi[c] - lo[c]) / std::log(2.0));
    return span;
  };
  const double priorSpan = spanOf(exposures.logExposure);

  // The response, when observable.
  std::vector<double> logE = exposures.logExposure;
  if (o.solveResponse) {
    const int bins = filledCodeBins(pairs, samples, o.lowCode, o.highCode);
    char note[160];
    if (priorSpan < o.minExposureSpanStops) {
      std::snprintf(note, sizeof note, "exposures span %.2f stops < minExposureSpanStops %.2f: response not observable, kept the prior", priorSpan,
                    o.minExposureSpanStops);
      r.message = note;
    } else if (bins < kMinFilledBins) {
      std::snprintf(note, sizeof note, "samples fill only %d of the %d bins of %d codes (need %d): response not observable, kept the prior", bins,
                    (o.highCode - o.lowCode) / kCodeBinWidth + 1, kCodeBinWidth, kMinFilledBins);
      r.message = note;
    } else {
      Gauge shapeGauge = makeGauge(mImages, pairs, o.minExposureSpanStops, /*ignoreKnown=*/true);
      JointSolve joint = solveShapeTls(shapeGauge, pairs, samples, priorTables, logE, o);
      if (!joint.ok) {
        const JointSolve repaired = solveJointConstrained(gauge, pairs, samples, priorTables, logE, o);
        if (repaired.ok) {
          r.message = "errors-in-variables solution rejected (" + joint.message + "): monotonic least-squares refit";
          joint = repaired;
        } else {
          r.message = joint.message + "; the monotonic refit failed too (" + repaired.message + "): kept the prior";
        }
      }
      double gamma = 0.0;
      if (joint.ok && gauge.scaleFromData) {
        // gamma from the known exposures: relative exposures with this shape (every
        // exposure unknown), then per component with known ones the least-squares slope
        //   gamma = sum (e_i - mean e)(l_i - mean l) / sum (e_i - mean e)^2,  l_i = log t_i,
        // pooled over the components.
        const ModelTables shape(joint.response);
        ExposureSolve rel = solveExposures(shapeGauge, pairs, pairRatios(pairs, samples, shape, priorTables, o.robust), o, mImages);
        double num = 0, den = 0;
        for (int c = 0; c < gauge.components && rel.ok; ++c) {
          double me = 0, ml = 0;
          int k = 0;
          for (int i = 0; i < n; ++i)
            if (gauge.component[static_cast<std::size_t>(i)] == c && mImages[static_cast<std::size_t>(i)].knownExposureSeconds > 0.0)
              me += rel.logExposure[static_cast<std::size_t>(i)], ml += std::log(mImages[static_cast<std::size_t>(i)].knownExposureSeconds), ++k;
          if (k < 2) continue;
          me /= k, ml /= k;
          for (int i = 0; i < n; ++i)
            if (gauge.component[static_cast<std::size_t>(i)] == c && mImages[static_cast<std::size_t>(i)].knownExposureSeconds > 0.0) {
              const double de = rel.logExposure[static_cast<std::size_t>(i)] - me;
              num += de * (std::log(mImages[static_cast<std::size_t>(i)].knownExposureSeconds) - ml), den += de * de;
            }
        }
        if (rel.ok && den > 0.0 && num > 0.0) {
          gamma = num / den;
        } else {
          joint.ok = false;
          r.message = "the known exposures do not determine the response's scale: kept the prior";
        }
      }
      if (joint.ok) {
        const AnchoredResponse anchored = anchorToPrior(joint.response, o.prior, gamma);
        if (!anchored.ok) {
          joint.ok = false;
          r.message = anchored.message + ": kept the prior";
        } else {
          joint.response = anchored.model;
          if (!anchored.message.empty()) r.message = anchored.message;
        }
      }
      if (joint.ok) {
        r.response = joint.response;
        r.responseSolved = true;
        r.scaleFromData = gauge.scaleFromData;
        const ModelTables solved(joint.response);
        const auto ratios = pairRatios(pairs, samples, solved, priorTables, o.robust);
        ExposureSolve again = solveExposures(gauge, pairs, ratios, o, mImages);
        if (!again.ok) return fail("the exposure normal equations are singular");
        logE = again.logExposure;

      }
    }
  }

  // Residuals, counts, per-image results.
  ModelTables finalTables(r.response);
  double sum2 = 0;
  long count = 0;
  std::vector<int> pairCount(static_cast<std::size_t>(n), 0);
  for (const auto& p : pairs) {
    if (p.rejected) {
      ++r.rejectedPairs;
      continue;
    }
    ++r.pairs;
    r.samples += static_cast<int>(p.end - p.begin);
    pairCount[static_cast<std::size_t>(p.a)]++, pairCount[static_cast<std::size_t>(p.b)]++;
    for (std::size_t s = p.begin; s < p.end; ++s)
      for (int c = 0; c < 3; ++c) {
        const double res = finalTables.g[static_cast<std::size_t>(c)][samples[s].codeA[static_cast<std::size_t>(c)]] -
                           finalTables.gAt(c, samples[s].yB[static_cast<std::size_t>(c)]) - logE[static_cast<std::size_t>(p.a)] +
                           logE[static_cast<std::size_t>(p.b)];
        sum2 += res * res, ++count;
      }
  }
  r.residualRms = count > 0 ? std::sqrt(sum2 / static_cast<double>(count)) : 0.0;
  r.components = gauge.components;
  r.exposureSpanStops = spanOf(logE);
  for (int i = 0; i < n; ++i) {
    ImageExposure ie;
    ie.id = mImages[static_cast<std::size_t>(i)].id;
    ie.logExposure = logE[static_cast<std::size_t>(i)];
    ie.component = gauge.component[static_cast<std::size_t>(i)];
    ie.pairs = pairCount[static_cast<std::size_t>(i)];
    ie.known = mImages[static_cast<std::size_t>(i)].knownExposureSeconds > 0.0;
    r.images.push_back(ie);
  }
  r.ok = true;
  mCurrent = r;
  mCurrentSampling = SamplingOptions::of(o);
  mCurrentTables = std::make_shared<const CurrentTables>(std::move(finalTables));
  return r;
}

// e_frame = e_stored + g_c(y_frame) - g_c(y_stored) for every sample and channel of
// the frame's overlap with each solved image (its nearest maxPairsPerImage by optical
// axis), weighted as in the solve; the weighted median over the component with the
// most weight (each component has its own gauge).
ExposureEstimate RadiometryStore::estimateImpl(const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb, int width,
                                              int height, int group) const {
  ExposureEstimate out;
  if (auto e = checkImageInput(worldFromCamera, intrinsics, rgb, width, height); !e.empty()) return out.message = e, out;
  if (!mCurrent.ok) return out.message = mCurrent.message.empty() ? "no solve yet: call solve() first" : "the last solve failed: " + mCurrent.message, out;
  const SamplingOptions& o = mCurrentSampling;
  const StoredImage frame = prepareImage(-1, worldFromCamera, intrinsics, rgb, width, height, 0.0, group);
  struct Near {
    double angle;
    const ImageExposure* exposure;
    const StoredImage* image;
  };
  std::vector<Near> near;
  for (const auto& ie : mCurrent.images) {
    const auto it = mIndex.find(ie.id);
    if (it == mIndex.end() || ie.pairs == 0) continue;  // removed since, or never connected
    const StoredImage& s = mImages[it->second];
    if (!mayOverlap(frame, s)) continue;
    near.push_back({std::acos(std::clamp(glm::dot(frame.axis, s.axis), -1.0, 1.0)), &ie, &s});
  }
  if (near.empty()) return out.message = "the frame overlaps no solved image", out;
  std::sort(near.begin(), near.end(), [](const Near& x, const Near& y) { return x.angle < y.angle; });
  if (near.size() > static_cast<std::size_t>(o.maxPairsPerImage)) near.resize(static_cast<std::size_t>(o.maxPairsPerImage));

  const ModelTables& model = *mCurrentTables;
  std::vector<Sample> samples;
  std::vector<std::vector<ValueWeight>> byComponent(static_cast<std::size_t>(std::max(mCurrent.components, 1)));
  std::vector<double> componentWeight(byComponent.size(), 0.0);
  std::vector<int> componentImages(byComponent.size(), 0), componentSamples(byComponent.size(), 0);
  for (const auto& [angle, ie, image] : near) {
    const StoredImage& s = *image;
    samples.clear();
    sampleOverlap(frame, s, o.lowCode, o.highCode, o.maxSamplesPerPair, samples);
    if (samples.size() < static_cast<std::size_t>(kMinSamplesPerPair)) continue;
    const double groupFactor = s.group == group ? 1.0 : o.crossGroupWeight;
    const auto comp = static_cast<std::size_t>(std::clamp(ie->component, 0, static_cast<int>(byComponent.size()) - 1));
    for (const auto& sm : samples)
      for (int c = 0; c < 3; ++c) {
        const double value = ie->logExposure + model.g[static_cast<std::size_t>(c)][sm.codeA[static_cast<std::size_t>(c)]] -
                             model.gAt(c, sm.yB[static_cast<std::size_t>(c)]);
        const double w = sampleWeight(sm, c, model, groupFactor, o.robust);
        byComponent[comp].push_back({value, w});
        componentWeight[comp] += w;
      }
    componentImages[comp]++;
    componentSamples[comp] += static_cast<int>(samples.size());
  }
  const auto best = static_cast<std::size_t>(std::max_element(componentWeight.begin(), componentWeight.end()) - componentWeight.begin());
  if (byComponent[best].empty()) return out.message = "no usable samples: the frame's overlap with the solved images is clipped or black", out;
  if (o.robust) {
    out.logExposure = weightedMedian(byComponent[best]);
  } else {
    double sum = 0, sw = 0;
    for (const auto& x : byComponent[best]) sum += x.value * x.weight, sw += x.weight;
    out.logExposure = sum / sw;
  }
  out.overlappingImages = componentImages[best];
  out.samples = componentSamples[best];
  out.ok = true;
  return out;
}

}  // namespace lumicap
