#pragma once
// Synthetic camera for the radiometry tests, independent of the core (it shares only the
// pinhole convention of frame.h / radiometry.h): a smooth procedural radiance field on
// the sphere, rendered through a pinhole camera at exposure t with a known response per
// channel, linear-domain noise, clipping at 1 and 8-bit rounding, then (as the real
// caller does on the GPU) box-downsampled in code space.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "lumicap/frame.h"
#include "lumicap/radiometry.h"
#include "test_pattern.h"

namespace lumicap::testing {

// ---- Responses y = f(x): linear x >= 0 (clipped at 1) to code value y in [0, 1] ----

enum class TestCurve : int { Srgb = 0, SCurve = 1, PerChannelS = 2, Shoulder = 3 };

inline const char* curveName(TestCurve c) {
  switch (c) {
    case TestCurve::Srgb: return "sRGB";
    case TestCurve::SCurve: return "S-curve";
    case TestCurve::PerChannelS: return "per-channel S";
    case TestCurve::Shoulder: return "shoulder";
  }
  return "?";
}

inline double srgbEncode(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

// h(u) = u^a / (u^a + (1 - u)^a): an S-shaped contrast curve on [0, 1], h(0) = 0, h(1) = 1.
inline double contrastS(double u, double a) {
  const double p = std::pow(u, a), q = std::pow(1.0 - u, a);
  return p / (p + q);
}

inline double encode(TestCurve curve, int channel, double x) {
  x = std::clamp(x, 0.0, 1.0);
  switch (curve) {
    case TestCurve::Srgb: return srgbEncode(x);
    case TestCurve::SCurve: return contrastS(std::pow(x, 1.0 / 2.2), 1.6);
    case TestCurve::PerChannelS: {
      static const double gammas[3] = {2.0, 2.2, 2.5}, contrasts[3] = {1.4, 1.6, 1.8};
      return contrastS(std::pow(x, 1.0 / gammas[channel]), contrasts[channel]);
    }
    case TestCurve::Shoulder: {
      const double k = 4.0;
      return srgbEncode(k * x / (1.0 + (k - 1.0) * x));
    }
  }
  return 0.0;
}

// The x with f(x) = y, by bisection (every test curve is increasing on [0, 1]).
inline double decode(TestCurve curve, int channel, double y) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (encode(curve, channel, mid) < y ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Ground-truth f^-1(code / 255) per channel; code 0 -> 0.
inline ResponseTable trueInverseTable(TestCurve curve) {
  ResponseTable t{};
  for (int c = 0; c < 3; ++c)
    for (int code = 1; code < 256; ++code) t[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)] = decode(curve, c, code / 255.0);
  return t;
}

// x -> round(255 f(x)) exactly: the number of the 255 decision thresholds
// f^-1((m - 0.5) / 255) at or below x, looked up from 2^16 bins over [0, 1] (the count at
// each bin's start) and finished by exact comparisons.
class Quantiser {
 public:
  static constexpr int kBins = 1 << 16;
  explicit Quantiser(TestCurve curve) {
    for (int c = 0; c < 3; ++c) {
      auto& t = mThresholds[static_cast<std::size_t>(c)];
      for (int m = 1; m < 256; ++m) t[static_cast<std::size_t>(m - 1)] = decode(curve, c, (m - 0.5) / 255.0);
      auto& start = mStart[static_cast<std::size_t>(c)];
      start.resize(kBins + 1);
      for (int i = 0; i <= kBins; ++i)
        start[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::upper_bound(t.begin(), t.end(), static_cast<double>(i) / kBins) - t.begin());
    }
  }
  std::uint8_t code(int channel, double x) const {
    if (!(x > 0.0)) return 0;
    if (x >= 1.0) return 255;
    const auto& t = mThresholds[static_cast<std::size_t>(channel)];
    int code = mStart[static_cast<std::size_t>(channel)][static_cast<std::size_t>(x * kBins)];
    while (code < 255 && t[static_cast<std::size_t>(code)] <= x) ++code;
    return static_cast<std::uint8_t>(code);
  }

 private:
  std::array<std::array<double, 255>, 3> mThresholds{};
  std::array<std::vector<std::uint8_t>, 3> mStart;
};

// ---- Radiance field ----

struct Lobe {
  glm::dvec3 direction;
  double width;  // angular standard deviation, radians
  glm::dvec3 colour;
};

inline double lobe(const Lobe& l, const glm::dvec3& d) {
  // exp((cos(theta) - 1) / w^2) ~ exp(-theta^2 / (2 w^2)) for small theta.
  return std::exp((glm::dot(l.direction, d) - 1.0) / (l.width * l.width));
}

inline glm::dvec3 randomDirection(SplitMix64& rng) {
  const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * M_PI), r = std::sqrt(1.0 - z * z);
  return {r * std::cos(phi), z, r * std::sin(phi)};
}

// Sky (15..40, bluish, brighter towards the zenith) over a floor (1.5..5, warm), a broad
// warm "window" (+60), 36 coloured blobs (0.5..50), 10 dark patches (down to x0.05) and a
// small bright source (1e3, 1.5 degrees): about 0.1 to 1e3, a 1e4 dynamic range (the
// absolute scale is irrelevant: the exposure absorbs it). The field used for rendering
// is this function baked into a 6 x 128^2 cube map and sampled bilinearly, which is
// still one smooth function of direction (what matters: the same direction always
// gives the same radiance), at a tenth of the cost per pixel.
class RadianceField {
 public:
  static constexpr int kFace = 128;

  explicit RadianceField(std::uint64_t seed) {
    SplitMix64 rng(seed);
    for (int i = 0; i < 40; ++i) {
      const double amp = std::exp(rng.uniform(std::log(0.5), std::log(150.0)));
      mBlobs.push_back({randomDirection(rng), rng.uniform(4.0, 14.0) * M_PI / 180.0,
                        amp * glm::dvec3(rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0))});
    }
    for (int i = 0; i < 16; ++i) mDark.push_back({randomDirection(rng), rng.uniform(5.0, 14.0) * M_PI / 180.0, glm::dvec3(0.99)});
    const double az = rng.uniform(0.0, 2.0 * M_PI);
    mWindow = {glm::normalize(glm::dvec3(std::cos(az), 0.35, std::sin(az))), 0.28, glm::dvec3(60.0, 57.0, 51.0)};
    const double saz = az + rng.uniform(1.5, 3.0);
    mSource = {glm::normalize(glm::dvec3(std::cos(saz), 0.9, std::sin(saz))), 1.5 * M_PI / 180.0, glm::dvec3(1000.0, 980.0, 900.0)};
    bake();
  }

  glm::dvec3 analytic(const glm::dvec3& dir) const {
    const glm::dvec3 d = glm::normalize(dir);
    const glm::dvec3 sky = (15.0 + 25.0 * std::max(d.y, 0.0)) * glm::dvec3(0.8, 0.9, 1.1);
    const glm::dvec3 floor = (0.3 + 4.7 * std::pow(1.0 - std::min(-d.y, 1.0), 2.0)) * glm::dvec3(1.0, 0.8, 0.6);
    const double s = std::clamp((d.y + 0.08) / 0.16, 0.0, 1.0), blend = s * s * (3.0 - 2.0 * s);
    glm::dvec3 L = floor + (sky - floor) * blend;
    L += mWindow.colour * lobe(mWindow, d) + mSource.colour * lobe(mSource, d);
    for (const auto& b : mBlobs) L += b.colour * lobe(b, d);
    for (const auto& k : mDark) L *= 1.0 - k.colour.x * lobe(k, d);
    return L;
  }

  // The field the renders see: bilinear in the baked cube map (GL face layout).
  glm::dvec3 operator()(const glm::dvec3& dir) const {
    int face = 0;
    double s = 0, t = 0;
    faceCoords(dir, face, s, t);
    const double fx = std::clamp((s + 1.0) * 0.5 * kFace - 0.5, 0.0, kFace - 1.0);
    const double fy = std::clamp((t + 1.0) * 0.5 * kFace - 0.5, 0.0, kFace - 1.0);
    const int x0 = std::min(static_cast<int>(fx), kFace - 2), y0 = std::min(static_cast<int>(fy), kFace - 2);
    const double ax = fx - x0, ay = fy - y0;
    auto at = [&](int x, int y) -> const glm::dvec3& { return mTexels[static_cast<std::size_t>((face * kFace + y) * kFace + x)]; };
    return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
  }

  const Lobe& source() const { return mSource; }

 private:
  // OpenGL 4.6 table 8.19: major axis, then sc, tc over |ma|.
  static void faceCoords(const glm::dvec3& d, int& face, double& s, double& t) {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    if (ax >= ay && ax >= az) {
      face = d.x > 0 ? 0 : 1;
      s = (d.x > 0 ? -d.z : d.z) / ax, t = -d.y / ax;
    } else if (ay >= az) {
      face = d.y > 0 ? 2 : 3;
      s = d.x / ay, t = (d.y > 0 ? d.z : -d.z) / ay;
    } else {
      face = d.z > 0 ? 4 : 5;
      s = (d.z > 0 ? d.x : -d.x) / az, t = -d.y / az;
    }
  }
  static glm::dvec3 faceDirection(int face, double s, double t) {
    switch (face) {
      case 0: return {1, -t, -s};
      case 1: return {-1, -t, s};
      case 2: return {s, 1, t};
      case 3: return {s, -1, -t};
      case 4: return {s, -t, 1};
      default: return {-s, -t, -1};
    }
  }
  void bake() {
    mTexels.resize(static_cast<std::size_t>(6 * kFace * kFace));
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < kFace; ++y)
        for (int x = 0; x < kFace; ++x)
          mTexels[static_cast<std::size_t>((f * kFace + y) * kFace + x)] =
              analytic(faceDirection(f, (x + 0.5) * 2.0 / kFace - 1.0, (y + 0.5) * 2.0 / kFace - 1.0));
  }

  std::vector<Lobe> mBlobs, mDark;
  Lobe mWindow{}, mSource{};
  std::vector<glm::dvec3> mTexels;
};

// ---- Camera ----

struct SyntheticView {
  glm::dquat worldFromCamera{1, 0, 0, 0};
  int width = 320, height = 240;
  double fx = 160.0 / std::tan(32.0 * M_PI / 180.0);  // 64 degrees horizontal, square pixels
  double cx = 160.0, cy = 120.0;
  // Optional extra content in this view only (a moving object), added to the field.
  bool hasExtraLobe = false;
  Lobe extraLobe{};
};

inline Intrinsics intrinsicsOf(const SyntheticView& v, int downsample = 1) {
  Intrinsics k;
  k.width = v.width / downsample;
  k.height = v.height / downsample;
  k.fx = k.fy = v.fx / downsample;
  k.cx = v.cx / downsample;
  k.cy = v.cy / downsample;
  return k;
}

// Linear radiance at every pixel centre (x + 0.5, y + 0.5), RGB interleaved.
inline std::vector<glm::dvec3> renderRadiance(const RadianceField& field, const SyntheticView& v) {
  std::vector<glm::dvec3> out(static_cast<std::size_t>(v.width * v.height));
  const glm::dmat3 R = glm::mat3_cast(v.worldFromCamera);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const glm::dvec3 ray((x + 0.5 - v.cx) / v.fx, -(y + 0.5 - v.cy) / v.fx, -1.0);
      const glm::dvec3 d = R * ray;
      glm::dvec3 L = field(d);
      if (v.hasExtraLobe) L += v.extraLobe.colour * lobe(v.extraLobe, glm::normalize(d));
      out[static_cast<std::size_t>(y * v.width + x)] = L;
    }
  return out;
}

// Auto-exposure: the t that makes the view's mean linear value 0.18, clamped to 1/8000..1/15 s.
inline double autoExposure(const std::vector<glm::dvec3>& radiance) {
  double sum = 0;
  for (const auto& L : radiance) sum += (L.x + L.y + L.z) / 3.0;
  return std::clamp(0.18 / (sum / static_cast<double>(radiance.size())), 1.0 / 8000, 1.0 / 15);
}

struct Noise {
  double shot = 2e-4;  // variance per unit linear signal (about 5000 electrons at clipping)
  double read = 2e-3;  // standard deviation, linear
};

// Exposes, adds noise (near Gaussian: a sum of four uniforms), clips at 1, quantises
// through the response: RGB8, rows top to bottom.
inline std::vector<std::uint8_t> exposeImage(const std::vector<glm::dvec3>& radiance, double t, const Quantiser& q,
                                             SplitMix64& rng, const Noise& noise = {}) {
  std::vector<std::uint8_t> out(radiance.size() * 3);
  for (std::size_t i = 0; i < radiance.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = t * radiance[i][c];
      const double sigma = std::sqrt(noise.shot * std::min(x, 1.0) + noise.read * noise.read);
      // Four 16-bit uniforms from one 64-bit draw: their sum is Irwin-Hall, near Gaussian.
      const std::uint64_t bits = rng.next();
      const double u4 = static_cast<double>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) + ((bits >> 32) & 0xFFFF) + (bits >> 48)) + 2.0;
      const double g = (u4 / 65536.0 - 2.0) * std::sqrt(3.0);
      out[i * 3 + static_cast<std::size_t>(c)] = q.code(c, x + sigma * g);
    }
  return out;
}

// Box filter by s in code space (the GPU downsampling of the real caller), rounded.
inline std::vector<std::uint8_t> boxDownsample(const std::vector<std::uint8_t>& rgb, int width, int height, int s) {
  const int w = width / s, h = height / s;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < s; ++dy)
          for (int dx = 0; dx < s; ++dx) sum += rgb[static_cast<std::size_t>(((y * s + dy) * width + x * s + dx) * 3 + c)];
        out[static_cast<std::size_t>((y * w + x) * 3 + c)] = static_cast<std::uint8_t>((2 * sum + s * s) / (2 * s * s));
      }
  return out;
}

// A look-around: n view directions on a Fibonacci sphere (in its spiral order), each
// with a random roll of up to 25 degrees.
inline std::vector<glm::dquat> lookAround(int n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<glm::dquat> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y);
    const glm::dvec3 d(r * std::cos(golden * i), y, r * std::sin(golden * i));
    out.push_back(lookRotation(d, rng.uniform(-25.0, 25.0) * M_PI / 180.0));
  }
  return out;
}

// One thumbnail of the sequence with its ground truth.
struct Shot {
  glm::dquat trueRotation;
  glm::dquat reportedRotation;  // what the pose tracker says (may be off for outliers)
  Intrinsics intrinsics;        // of the thumbnail
  double exposureSeconds = 0;   // truth
  std::vector<std::uint8_t> rgb;
  int width = 0, height = 0;
};

// Renders each rotation at 320x240 with auto-exposure through the curve, then box-
// downsamples by `downsample` (5: 64x48 thumbnails, as the caller does).
inline Shot renderShot(const RadianceField& field, const SyntheticView& view, const Quantiser& q, SplitMix64& rng, int downsample = 5,
                       double exposureSeconds = 0.0) {
  Shot s;
  s.trueRotation = s.reportedRotation = view.worldFromCamera;
  const auto radiance = renderRadiance(field, view);
  s.exposureSeconds = exposureSeconds > 0 ? exposureSeconds : autoExposure(radiance);
  const auto full = exposeImage(radiance, s.exposureSeconds, q, rng);
  s.intrinsics = intrinsicsOf(view, downsample);
  s.width = s.intrinsics.width;
  s.height = s.intrinsics.height;
  s.rgb = downsample > 1 ? boxDownsample(full, view.width, view.height, downsample) : full;
  return s;
}

// A still, flat, textured scene for brackets (MTB needs texture in every direction; the
// sphere field above is too smooth for it at 320x240): radiance exp(contrast (T(x, y) -
// 0.5)) times a colour, T the analytic plane-wave texture of test_pattern.h, seen with
// its content moved by (dx, dy) pixels (image(x) = scene(x - d), exact: no resampling).
// contrast 14 spans about four decades.
inline std::vector<glm::dvec3> renderTexturedPlane(const std::vector<Wave>& waves, int width, int height, int dx, int dy, double contrast = 14.0,
                                                   glm::dvec3 colour = {1.0, 0.9, 0.8}) {
  std::vector<glm::dvec3> out(static_cast<std::size_t>(width * height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out[static_cast<std::size_t>(y * width + x)] = std::exp(contrast * (textureAt(waves, x - dx + 0.5, y - dy + 0.5) - 0.5)) * colour;
  return out;
}

// A hand-held bracket of that scene: EV -2, 0, +2 around its auto-exposure, 320x240 RGB8
// with the camera's noise, the frames' content moved by dx[i], dy[i] pixels.
struct BracketFrames {
  std::vector<std::vector<std::uint8_t>> pixels;
  std::vector<double> seconds;
};

inline BracketFrames renderBracket(TestCurve curve, std::uint64_t seed, const std::array<int, 3>& dx, const std::array<int, 3>& dy,
                                   bool sceneChangesPerFrame = false) {
  const Quantiser q(curve);
  SplitMix64 rng(seed + 2);
  BracketFrames b;
  const auto waves = makeTexture(seed);
  const double t0 = autoExposure(renderTexturedPlane(waves, 320, 240, 0, 0));
  for (int i = 0; i < 3; ++i) {
    const auto scene = sceneChangesPerFrame ? makeTexture(seed + 100 + static_cast<std::uint64_t>(i)) : waves;
    const double t = t0 * std::pow(4.0, i - 1);
    b.seconds.push_back(t);
    b.pixels.push_back(exposeImage(renderTexturedPlane(scene, 320, 240, dx[static_cast<std::size_t>(i)], dy[static_cast<std::size_t>(i)]), t, q, rng));
  }
  return b;
}

// Rotation by `degrees` about a random axis.
inline glm::dquat randomRotationError(SplitMix64& rng, double degrees) {
  return glm::angleAxis(degrees * M_PI / 180.0, randomDirection(rng));
}

// Summary statistics of |values|.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace lumicap::testing
