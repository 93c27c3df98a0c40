// Clipped light sources (clipped_sources.h): regions, the Buie sunshape fitted to the
// surround, and the estimate written into the clipped channels.
#include "lumicap/clipped_sources.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>

#include <glm/geometric.hpp>

#include "lumicap/cube_faces.h"

namespace lumicap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Buie et al. 2003: the disc's edge (4.65 mrad, the sun's 0.533-degree diameter) and the
// aureole's extent used to define the circumsolar ratio (43.6 mrad).
constexpr double kDiscRadiusMrad = 4.65;

struct Geometry {
  int n = 0;
  std::vector<glm::dvec3> direction;  // per texel, unit
  std::vector<double> solidAngle;     // per texel of one face (the same on all six)

  explicit Geometry(int faceSize) : n(faceSize), direction(static_cast<std::size_t>(6 * faceSize * faceSize)), solidAngle(static_cast<std::size_t>(faceSize * faceSize)) {
    const double step = 2.0 / n;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) direction[index(f, i, j)] = glm::normalize(cubeFaceDirection(f, (2 * i + 1) / double(n) - 1, (2 * j + 1) / double(n) - 1));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) solidAngle[static_cast<std::size_t>(j * n + i)] = cubeFaceSolidAngle(i * step - 1, j * step - 1, (i + 1) * step - 1, (j + 1) * step - 1);
  }
  std::size_t index(int f, int i, int j) const { return static_cast<std::size_t>((f * n + j) * n + i); }
  double omega(std::size_t k) const { return solidAngle[k % static_cast<std::size_t>(n * n)]; }

  // The texel a direction falls in (GL face selection: x before y before z on ties).
  std::size_t texelOf(const glm::dvec3& d) const {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    int f;
    double s, t;
    if (ax >= ay && ax >= az) {
      f = d.x > 0 ? 0 : 1;
      s = (d.x > 0 ? -d.z : d.z) / ax;
      t = -d.y / ax;
    } else if (ay >= az) {
      f = d.y > 0 ? 2 : 3;
      s = d.x / ay;
      t = (d.y > 0 ? d.z : -d.z) / ay;
    } else {
      f = d.z > 0 ? 4 : 5;
      s = (d.z > 0 ? d.x : -d.x) / az;
      t = -d.y / az;
    }
    const auto cell = [this](double u) { return std::clamp(static_cast<int>(std::floor((u + 1) / 2 * n)), 0, n - 1); };
    return index(f, cell(s), cell(t));
  }

  // Neighbour (di, dj) of texel (f, i, j), across a face edge through its direction.
  std::size_t neighbour(int f, int i, int j, int di, int dj) const {
    const int a = i + di, b = j + dj;
    if (a >= 0 && a < n && b >= 0 && b < n) return index(f, a, b);
    return texelOf(cubeFaceDirection(f, (2 * a + 1) / double(n) - 1, (2 * b + 1) / double(n) - 1));
  }
};

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The Buie sunshape tabulated in theta (0.01 mrad steps up to 300 mrad, linear between;
// beyond, evaluated): the texel integrals below take thousands of samples per fit.
class ShapeTable {
 public:
  explicit ShapeTable(double chi) : mChi(chi), mValues(kSteps + 1) {
    for (int k = 0; k <= kSteps; ++k) mValues[static_cast<std::size_t>(k)] = buieSunshape(k * kStep, chi);
  }
  double operator()(double thetaMrad) const {
    const double x = thetaMrad / kStep;
    if (x >= kSteps) return buieSunshape(thetaMrad, mChi);
    const auto k = static_cast<std::size_t>(x);
    const double a = x - static_cast<double>(k);
    return mValues[k] + a * (mValues[k + 1] - mValues[k]);
  }

 private:
  static constexpr double kStep = 0.01;
  static constexpr int kSteps = 30000;
  double mChi;
  std::vector<double> mValues;
};

// Sub-samples of texels (unit directions, solid-angle weights summing to 1), made once
// per texel and call: the fits below evaluate the same texels around many centres. The
// density is chosen by the texel's angle from the first centre it is asked for: fine near
// the disc, where the shape varies within a texel.
class SubSamples {
 public:
  explicit SubSamples(const Geometry& g) : mG(g), mFirst(g.direction.size(), -1), mCount(g.direction.size(), 0) {}

  // Mean of the Buie sunshape over texel k, relative to the disc centre.
  double meanShape(const ShapeTable& shape, std::size_t k, const glm::dvec3& centre) {
    if (mFirst[k] < 0) make(k, centre);
    double sum = 0;
    for (int q = mFirst[k], e = mFirst[k] + mCount[k]; q < e; ++q) {
      const double chord = glm::length(mDirection[static_cast<std::size_t>(q)] - centre);
      // theta = 2 asin(chord / 2); asin(x) = x + x^3 / 6 within 1e-6 relative below 0.1.
      const double half = chord / 2.0;
      const double theta = half < 0.1 ? 2.0 * (half + half * half * half / 6.0) : 2.0 * std::asin(std::min(1.0, half));
      sum += mWeight[static_cast<std::size_t>(q)] * shape(theta * 1e3);
    }
    return sum;
  }

 private:
  void make(std::size_t k, const glm::dvec3& centre) {
    const int n = mG.n;
    const int f = static_cast<int>(k / static_cast<std::size_t>(n * n));
    const int j = static_cast<int>((k / static_cast<std::size_t>(n)) % static_cast<std::size_t>(n));
    const int i = static_cast<int>(k % static_cast<std::size_t>(n));
    const double texelAngle = 2.0 / n;  // at the face centre, radians (an upper bound of a texel's width)
    const double angle = 2.0 * std::asin(std::min(1.0, glm::length(mG.direction[k] - centre) / 2.0));
    const int m = angle < 2.0 * texelAngle + kDiscRadiusMrad * 1e-3 ? 24 : angle < 6.0 * texelAngle ? 6 : 3;
    mFirst[k] = static_cast<int>(mDirection.size());
    mCount[k] = m * m;
    double total = 0;
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        const glm::dvec3 p = cubeFaceDirection(f, (2 * i + (a + 0.5) * 2.0 / m) / n - 1, (2 * j + (b + 0.5) * 2.0 / m) / n - 1);
        const double len2 = glm::dot(p, p), len = std::sqrt(len2);
        mDirection.push_back(p / len);
        mWeight.push_back(1.0 / (len2 * len));  // solid angle of the sub-sample (d omega = dA / r^3)
        total += mWeight.back();
      }
    for (int q = mFirst[k]; q < mFirst[k] + mCount[k]; ++q) mWeight[static_cast<std::size_t>(q)] /= total;
  }

  const Geometry& mG;
  std::vector<int> mFirst, mCount;
  std::vector<glm::dvec3> mDirection;
  std::vector<double> mWeight;
};

double luminance(const glm::dvec3& v) { return 0.2126 * v.x + 0.7152 * v.y + 0.0722 * v.z; }

// The region's reach from a centre, radians: half a texel beyond its farthest texel centre.
double regionEdge(const Geometry& g, const std::vector<std::size_t>& region, const glm::dvec3& centre) {
  double edge = 0;
  for (const std::size_t k : region) edge = std::max(edge, std::acos(std::clamp(glm::dot(g.direction[k], centre), -1.0, 1.0)));
  return edge + 1.0 / g.n;
}

// L(theta) = floor + S phi(theta) per channel over the surround's rings (medians of
// covered, unclipped texels), least squares in relative error (weights 1 / L^2), with
// floor >= 0 and S >= 0. False when fewer than minRings rings have 3 texels or more.
// The surround's rings, radians: at least a third of a texel wide (a texel spans about
// 1.57 / n radians), out to at least two and a half texels.
double ringWidth(const Geometry& g, const ClippedSourceOptions& o) { return std::max(o.ringDegrees * kDegree, 0.5 / g.n); }
double annulusWidth(const Geometry& g, const ClippedSourceOptions& o) { return std::max(o.annulusDegrees * kDegree, 4.0 / g.n); }

// candidates: the texels that may lie in the surround (a superset).
bool fitProfile(const Geometry& g, const ShapeTable& shape, SubSamples& sub, const CubeMapView& map, const std::vector<int>& label, const std::vector<std::size_t>& region, const std::vector<std::size_t>& candidates, ClippedSource& src, const ClippedSourceOptions& o, glm::dvec3& scale, glm::dvec3& floor) {
  const double edge = regionEdge(g, region, src.direction);
  const double ring = ringWidth(g, o), annulus = annulusWidth(g, o);
  const int rings = std::max(1, static_cast<int>(std::ceil(annulus / ring)));
  std::vector<std::array<std::vector<double>, 3>> samples(static_cast<std::size_t>(rings));
  std::vector<std::vector<double>> shapes(static_cast<std::size_t>(rings));
  const double cosOuter = std::cos(edge + rings * ring);
  for (const std::size_t k : candidates) {
    const float* v = map.rgba + k * 4;
    const double cosA = glm::dot(g.direction[k], src.direction);
    if (cosA < cosOuter || label[k] >= 0 || map.clipped[k] != 0 || v[3] < o.minCoverage) continue;
    const double a = std::acos(std::clamp(cosA, -1.0, 1.0));
    if (a < edge) continue;
    const auto r = static_cast<std::size_t>(std::min(rings - 1, static_cast<int>((a - edge) / ring)));
    for (int c = 0; c < 3; ++c) samples[r][static_cast<std::size_t>(c)].push_back(v[c]);
    // The shape as the texel holds it (its mean over the texel, not at its centre: the
    // aureole is steep at the scale of a texel).
    shapes[r].push_back(sub.meanShape(shape, k, src.direction));
  }
  std::vector<double> ringPhi;
  std::array<std::vector<double>, 3> ringValue;
  for (std::size_t r = 0; r < shapes.size(); ++r) {
    if (shapes[r].size() < 3) continue;
    ringPhi.push_back(median(shapes[r]));
    for (std::size_t c = 0; c < 3; ++c) ringValue[c].push_back(median(samples[r][c]));
  }
  src.rings = static_cast<int>(ringPhi.size());
  if (src.rings < o.minRings) return false;
  double residual2 = 0;
  for (int c = 0; c < 3; ++c) {
    const auto& y = ringValue[static_cast<std::size_t>(c)];
    double s11 = 0, s1p = 0, spp = 0, s1y = 0, spy = 0;
    for (std::size_t r = 0; r < y.size(); ++r) {
      const double w = 1.0 / std::max(y[r] * y[r], 1e-30), p = ringPhi[r];
      s11 += w, s1p += w * p, spp += w * p * p, s1y += w * y[r], spy += w * p * y[r];
    }
    const double det = s11 * spp - s1p * s1p;
    double S = det > 0 ? (s11 * spy - s1p * s1y) / det : 0.0;
    double F = det > 0 ? (spp * s1y - s1p * spy) / det : s1y / s11;
    if (F < 0) F = 0, S = spp > 0 ? spy / spp : 0.0;  // no negative floor
    if (S < 0) S = 0, F = s1y / s11;                  // no aureole: the floor alone
    scale[c] = S, floor[c] = F;
    for (std::size_t r = 0; r < y.size(); ++r) residual2 += std::pow((F + S * ringPhi[r] - y[r]) / std::max(y[r], 1e-30), 2);
  }
  src.fitRelativeRms = std::sqrt(residual2 / (3.0 * src.rings));
  // The aureole's share of the fitted profile at the region's edge, where a clipped sun's
  // aureole crosses the clip level (the first ring's own share depends on how far out a
  // texel reaches: at 64 px a true sun's first ring was 0.43 aureole, at 128 px 0.84-0.94).
  const double aureole = luminance(scale) * shape(edge * 1e3);
  src.aureoleShare = aureole > 0 ? aureole / (luminance(floor) + aureole) : 0.0;
  return true;
}

}  // namespace

double buieSunshape(double theta, double chi) {
  if (theta <= kDiscRadiusMrad) return std::cos(0.326 * theta) / std::cos(0.308 * theta);
  const double kappa = 0.9 * std::log(13.5 * chi) * std::pow(chi, -0.3);
  const double gamma = 2.2 * std::log(0.52 * chi) * std::pow(chi, 0.43) - 0.1;
  return std::exp(kappa) * std::pow(theta, gamma);
}

std::vector<ClippedSource> estimateClippedSources(CubeMapView map, const ClippedSourceOptions& o) {
  std::vector<ClippedSource> out;
  if (map.faceSize <= 0 || map.rgba == nullptr || map.clipped == nullptr) return out;
  const Geometry g(map.faceSize);
  const ShapeTable shape(o.circumsolarRatio);
  const std::size_t count = g.direction.size();
  const auto value = [&](std::size_t k, int c) -> float& { return map.rgba[k * 4 + static_cast<std::size_t>(c)]; };
  const auto isClipped = [&](std::size_t k) { return (map.clipped[k] & 7u) != 0 && value(k, 3) > 0.0f; };

  // 1. Regions: components of clipped texels, across face edges, bridging gaps of one
  // texel (5 x 5 neighbourhood: a source's clipped area broken by noise stays one).
  std::vector<int> label(count, -1);
  std::vector<std::vector<std::size_t>> regions;
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (label[seed] >= 0 || !isClipped(seed)) continue;
    const int id = static_cast<int>(regions.size());
    regions.emplace_back();
    std::deque<std::size_t> queue{seed};
    label[seed] = id;
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      regions.back().push_back(k);
      const int n = g.n;
      const int f = static_cast<int>(k / static_cast<std::size_t>(n * n));
      const int j = static_cast<int>((k / static_cast<std::size_t>(n)) % static_cast<std::size_t>(n));
      const int i = static_cast<int>(k % static_cast<std::size_t>(n));
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) {
          if (di == 0 && dj == 0) continue;
          const std::size_t q = g.neighbour(f, i, j, di, dj);
          if (label[q] < 0 && isClipped(q)) label[q] = id, queue.push_back(q);
        }
    }
  }

  for (const auto& region : regions) {
    ClippedSource src;
    glm::dvec3 centroid(0.0);
    glm::dvec3 clipSum(0.0), clipOmega(0.0);
    for (const std::size_t k : region) {
      const double w = g.omega(k);
      src.regionSolidAngle += w;
      centroid += w * g.direction[k];
      for (int c = 0; c < 3; ++c) {
        src.measuredEnergy[c] += w * value(k, c);
        if (map.clipped[k] & (1u << c)) clipSum[c] += w * value(k, c), clipOmega[c] += w;
      }
    }
    src.direction = glm::normalize(centroid);
    for (int c = 0; c < 3; ++c) src.clipLevel[c] = clipOmega[c] > 0 ? clipSum[c] / clipOmega[c] : 0.0;
    src.equivalentRadiusDegrees = std::acos(std::clamp(1.0 - src.regionSolidAngle / (2 * kPi), -1.0, 1.0)) / kDegree;
    src.energy = src.measuredEnergy;
    if (src.equivalentRadiusDegrees > o.compactRadiusDegrees) {
      src.note = "extended region: clip level kept (a lower bound)";
      out.push_back(src);
      continue;
    }
    // Solidity: the region's share of the seen texels within its reach from the centroid.
    {
      double reachCos = 1.0;
      for (const std::size_t k : region) reachCos = std::min(reachCos, glm::dot(g.direction[k], src.direction));
      std::size_t within = 0;
      for (std::size_t k = 0; k < count; ++k)
        if (value(k, 3) > 0.0f && glm::dot(g.direction[k], src.direction) >= reachCos - 1e-12) ++within;
      src.solidity = within > 0 ? static_cast<double>(region.size()) / static_cast<double>(within) : 1.0;
    }
    if (src.solidity < o.minSolidity) {
      char why[160];
      std::snprintf(why, sizeof why, "patchy region (%.2f of the texels within its reach clipped): not one compact source, clip level kept (a lower bound)", src.solidity);
      src.note = why;
      out.push_back(src);
      continue;
    }
    // 2. The surround's profile fitted around a centre: twice, the second time around
    // the centroid of the excess over the floor near the region (the aureole is brighter
    // on the side of the true centre, which the clipped texels alone cannot show).
    glm::dvec3 scale(0.0), floor(0.0);
    SubSamples sub(g);
    // Texels that may lie in the surround of any centre tried below.
    std::vector<std::size_t> candidates;
    const double reach = std::cos(regionEdge(g, region, src.direction) + annulusWidth(g, o) + 2.0 * kDegree + 4.0 / g.n);
    for (std::size_t k = 0; k < count; ++k)
      if (glm::dot(g.direction[k], src.direction) >= reach) candidates.push_back(k);
    bool fitted = false;
    for (int pass = 0; pass < 2; ++pass) {
      fitted = fitProfile(g, shape, sub, map, label, region, candidates, src, o, scale, floor);
      if (!fitted || pass == 1) break;
      const double near = std::cos(regionEdge(g, region, src.direction) + 2 * ringWidth(g, o));
      glm::dvec3 centroid2(0.0);
      const double floorLuminance = luminance(floor);
      for (const std::size_t k : candidates) {
        if (glm::dot(g.direction[k], src.direction) < near || value(k, 3) < o.minCoverage) continue;
        const double excess = luminance({value(k, 0), value(k, 1), value(k, 2)}) - floorLuminance;
        if (excess > 0) centroid2 += g.omega(k) * excess * g.direction[k];
      }
      if (glm::dot(centroid2, centroid2) > 0) src.direction = glm::normalize(centroid2);
    }
    // The aureole is steep (theta^-2.3 at chi = 0.05): a centre 0.1 degree off reads the
    // texels 1 degree out 23% wrong. Pattern search of the centre for the best fit
    // (relative RMS over the rings), steps along two axes from a quarter texel down to
    // 0.01 degrees.
    if (fitted) {
      double best = src.fitRelativeRms;
      glm::dvec3 bestDir = src.direction;
      for (double step = 0.5 / g.n; step > 0.01 * kDegree;) {
        const glm::dvec3 u = glm::normalize(glm::cross(bestDir, std::abs(bestDir.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0)));
        const glm::dvec3 v = glm::cross(bestDir, u);
        bool moved = false;
        for (int t = 0; t < 4 && !moved; ++t) {
          const double a = t * kPi / 2;
          ClippedSource trial = src;
          trial.direction = glm::normalize(bestDir + step * (std::cos(a) * u + std::sin(a) * v));
          glm::dvec3 ts, tf;
          if (fitProfile(g, shape, sub, map, label, region, candidates, trial, o, ts, tf) && trial.fitRelativeRms < best) best = trial.fitRelativeRms, bestDir = trial.direction, moved = true;
        }
        if (!moved) step *= 0.5;
      }
      src.direction = bestDir;
      fitted = fitProfile(g, shape, sub, map, label, region, candidates, src, o, scale, floor);
    }
    if (!fitted) {
      src.note = "too little unclipped surround: clip level kept (a lower bound)";
      out.push_back(src);
      continue;
    }
    // A source must show itself in its surround: a falloff the sunshape explains, and a
    // first ring that is mostly aureole, not sky. Otherwise (a clipped cloud, a glint, a
    // bright glow with no disc) the lower bound stays.
    if (src.fitRelativeRms > o.maxFitRelativeRms || src.aureoleShare < o.minAureoleShare) {
      char why[160];
      std::snprintf(why, sizeof why, "no aureole in the surround (fit %.3f, aureole %.2f of the profile at its edge): clip level kept (a lower bound)", src.fitRelativeRms, src.aureoleShare);
      src.note = why;
      out.push_back(src);
      continue;
    }
    src.discRadiance = floor + scale;  // phi(0) = 1
    src.modelled = true;

    // 3. The model into the clipped channels of the region, never below what was measured.
    std::vector<glm::dvec3> model(region.size());
    for (std::size_t q = 0; q < region.size(); ++q) {
      const std::size_t k = region[q];
      const double mean = sub.meanShape(shape, k, src.direction);
      for (int c = 0; c < 3; ++c) {
        const double measured = value(k, c);
        model[q][c] = (map.clipped[k] & (1u << c)) ? std::max(measured, floor[c] + scale[c] * mean) : measured;
      }
    }
    // The model's values by texel: region texels get it, the rest keep their own.
    std::vector<double> estimate(count * 3, 0.0);
    for (std::size_t k = 0; k < count; ++k)
      for (int c = 0; c < 3; ++c) estimate[k * 3 + static_cast<std::size_t>(c)] = value(k, c);
    for (std::size_t q = 0; q < region.size(); ++q)
      for (int c = 0; c < 3; ++c) estimate[region[q] * 3 + static_cast<std::size_t>(c)] = model[q][c];
    // Half-float headroom: where a channel would exceed the cap, its energy around the
    // centre is spread uniformly over the smallest set of nearest texels (any, not only
    // the region's) whose mean stays below the cap and above the next texel's value.
    std::vector<std::pair<double, std::size_t>> byAngle;
    for (int c = 0; c < 3; ++c) {
      double peak = 0;
      for (const auto& m : model) peak = std::max(peak, m[c]);
      if (peak <= o.maxTexelRadiance) continue;
      if (byAngle.empty()) {
        for (std::size_t k = 0; k < count; ++k) byAngle.emplace_back(-glm::dot(g.direction[k], src.direction), k);
        std::sort(byAngle.begin(), byAngle.end());
      }
      double e = 0, w = 0;
      std::size_t used = 0;
      for (; used + 1 < byAngle.size(); ++used) {
        const std::size_t k = byAngle[used].second;
        e += g.omega(k) * estimate[k * 3 + static_cast<std::size_t>(c)];
        w += g.omega(k);
        if (e / w <= o.maxTexelRadiance && e / w >= estimate[byAngle[used + 1].second * 3 + static_cast<std::size_t>(c)]) break;
      }
      const double mean = std::min(e / w, o.maxTexelRadiance);
      for (std::size_t u = 0; u <= used; ++u) estimate[byAngle[u].second * 3 + static_cast<std::size_t>(c)] = mean;
      src.note = "spread over " + std::to_string(used + 1) + " texels to stay below the half-float cap";
    }
    // The region's energy as measured plus what the estimate added (spread texels included).
    src.energy = src.measuredEnergy;
    for (std::size_t k = 0; k < count; ++k) {
      bool changed = false;
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<float>(estimate[k * 3 + static_cast<std::size_t>(c)]);
        if (v == value(k, c)) continue;
        src.energy[c] += g.omega(k) * (double(v) - double(value(k, c)));
        value(k, c) = v, changed = true;
      }
      // An estimate is not data: later fills (the probe's next build, other probes'
      // maps) must not spread its energy into holes by pull-push, so its coverage is 0.
      if (changed) value(k, 3) = 0.0f;
      src.texelsChanged += changed ? 1 : 0;
    }
    out.push_back(src);
  }
  std::sort(out.begin(), out.end(), [](const ClippedSource& a, const ClippedSource& b) { return a.regionSolidAngle > b.regionSolidAngle; });
  return out;
}

}  // namespace lumicap
