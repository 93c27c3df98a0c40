#pragma once
// Analytic test images for alignment tests: a smooth random texture f(x, y) sampled
// exactly (no interpolation), so a warped copy f(H^-1 p) is exact too and the only
// error left in a recovered warp is the aligner's own.
#include <cmath>
#include <cstdint>
#include <vector>

#include "lumicap/alignment.h"

namespace lumicap::testing {

// Portable generator (std distributions differ between standard libraries).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : mState(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (mState += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t mState;
};

struct Wave {
  double kx, ky, phase, amplitude;
};

// Eight plane waves in random directions. Wavelengths stay long (>= 24 px) because
// OpenCV warps the input with bilinear interpolation, whose error grows as
// (pixel / wavelength)^2 and would bias the recovered warp.
constexpr double kMinWavelength = 24.0, kMaxWavelength = 64.0;
inline std::vector<Wave> makeTexture(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Wave> waves;
  for (int i = 0; i < 8; ++i) {
    const double angle = rng.uniform(0.0, 2.0 * M_PI);
    const double k = 2.0 * M_PI / rng.uniform(kMinWavelength, kMaxWavelength);
    waves.push_back({k * std::cos(angle), k * std::sin(angle), rng.uniform(0.0, 2.0 * M_PI), rng.uniform(0.02, 0.06)});
  }
  return waves;
}

inline double textureAt(const std::vector<Wave>& waves, double x, double y) {
  double v = 0.5;
  for (const auto& w : waves) v += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
  return v;
}

inline Mat3 invert3(const Mat3& m) {
  const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
  const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  const double det = a * A + b * B + c * C;
  return {A / det, -(b * i - c * h) / det, (b * f - c * e) / det,
          B / det, (a * i - c * g) / det,  -(a * f - c * d) / det,
          C / det, -(a * h - b * g) / det, (a * e - b * d) / det};
}

// Renders f(warpInv * p) for every pixel p: the image that the warp maps the texture into.
inline std::vector<float> renderWarped(const std::vector<Wave>& waves, const Mat3& warp, int width, int height) {
  const Mat3 inv = invert3(warp);
  std::vector<float> pixels(static_cast<std::size_t>(width * height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto src = applyWarp(inv, x, y);
      pixels[static_cast<std::size_t>(y * width + x)] = static_cast<float>(textureAt(waves, src[0], src[1]));
    }
  return pixels;
}

}  // namespace lumicap::testing
