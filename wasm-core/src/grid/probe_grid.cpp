#include "lumicap/probe_grid.h"

#include <algorithm>
#include <cmath>

namespace lumicap {

ProbeGrid::ProbeGrid(GridParams params) : mParams(params) {}

std::uint64_t ProbeGrid::key(const GridCell& c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.i)) << 32) | static_cast<std::uint32_t>(c.k);
}

GridCell ProbeGrid::cellOf(const glm::dvec3& p) const {
  // Nearest centre: round((x - origin) / d). std::floor(v + 0.5) breaks exact-half
  // ties upwards, consistently for negative coordinates too.
  const double d = mParams.spacingMetres;
  return {static_cast<std::int32_t>(std::floor((p.x - mOrigin.x) / d + 0.5)),
          static_cast<std::int32_t>(std::floor((p.z - mOrigin.z) / d + 0.5))};
}

glm::dvec3 ProbeGrid::cellCentre(const GridCell& c, double height) const {
  const double d = mParams.spacingMetres;
  return {mOrigin.x + c.i * d, height, mOrigin.z + c.k * d};
}

std::optional<int> ProbeGrid::probeAt(const GridCell& cell) const {
  const auto it = mByCell.find(key(cell));
  if (it == mByCell.end()) return std::nullopt;
  return it->second;
}

GridLookup ProbeGrid::locate(const glm::dvec3& position) {
  GridLookup out;
  if (!mAnchored) {
    mAnchored = true;
    mOrigin = {position.x, 0.0, position.z};
    mMin = mMax = {0, 0};
  }
  const GridCell cell = cellOf(position);
  const auto existing = probeAt(cell);
  if (existing) {
    out.probe = *existing;
  } else {
    out.probe = static_cast<int>(mSites.size());
    out.created = true;
    mSites.push_back({cell, cellCentre(cell, position.y)});
    mByCell.emplace(key(cell), out.probe);
    mMin = {std::min(mMin.i, cell.i), std::min(mMin.k, cell.k)};
    mMax = {std::max(mMax.i, cell.i), std::max(mMax.k, cell.k)};
  }
  const glm::dvec3& c = mSites[static_cast<std::size_t>(out.probe)].centre;
  out.horizontalDistance = std::hypot(position.x - c.x, position.z - c.z);
  out.inRadius = out.horizontalDistance <= mParams.captureRadiusMetres;
  return out;
}

std::vector<ProbeDistance> ProbeGrid::nearestProbes(const glm::dvec3& position, int k) const {
  std::vector<ProbeDistance> found;
  if (!mAnchored || k <= 0 || mSites.empty()) return found;
  const double d = mParams.spacingMetres;
  const GridCell c0 = cellOf(position);
  // The query lies within d/2 of its cell's centre in each axis, so every cell on
  // Chebyshev ring R is at least (R - 1/2) d away: stop once k are known that close.
  const std::int64_t maxRing = std::max<std::int64_t>(
      {std::abs(static_cast<std::int64_t>(c0.i) - mMin.i), std::abs(static_cast<std::int64_t>(c0.i) - mMax.i),
       std::abs(static_cast<std::int64_t>(c0.k) - mMin.k), std::abs(static_cast<std::int64_t>(c0.k) - mMax.k)});
  auto visit = [&](std::int64_t i, std::int64_t kk) {
    if (i < mMin.i || i > mMax.i || kk < mMin.k || kk > mMax.k) return;
    const auto p = probeAt({static_cast<std::int32_t>(i), static_cast<std::int32_t>(kk)});
    if (!p) return;
    const glm::dvec3& c = mSites[static_cast<std::size_t>(*p)].centre;
    found.push_back({*p, std::hypot(position.x - c.x, position.z - c.z)});
  };
  auto byDistance = [](const ProbeDistance& a, const ProbeDistance& b) {
    return a.horizontalDistance < b.horizontalDistance || (a.horizontalDistance == b.horizontalDistance && a.probe < b.probe);
  };
  // Rings that cannot touch the bounding box of existing cells are skipped outright.
  auto gap = [](std::int64_t v, std::int64_t lo, std::int64_t hi) { return v < lo ? lo - v : (v > hi ? v - hi : 0); };
  const std::int64_t minRing = std::max(gap(c0.i, mMin.i, mMax.i), gap(c0.k, mMin.k, mMax.k));
  for (std::int64_t ring = minRing; ring <= maxRing; ++ring) {
    if (static_cast<int>(found.size()) >= k) {
      std::sort(found.begin(), found.end(), byDistance);
      if (found[static_cast<std::size_t>(k - 1)].horizontalDistance <= (static_cast<double>(ring) - 0.5) * d) break;
    }
    if (ring == 0) {
      visit(c0.i, c0.k);
      continue;
    }
    // Rings can be wide far from the probes; walk only their part inside the box.
    for (std::int64_t i = std::max<std::int64_t>(c0.i - ring, mMin.i); i <= std::min<std::int64_t>(c0.i + ring, mMax.i); ++i) {
      visit(i, c0.k - ring);
      visit(i, c0.k + ring);
    }
    for (std::int64_t kk = std::max<std::int64_t>(c0.k - ring + 1, mMin.k); kk <= std::min<std::int64_t>(c0.k + ring - 1, mMax.k); ++kk) {
      visit(c0.i - ring, kk);
      visit(c0.i + ring, kk);
    }
  }
  std::sort(found.begin(), found.end(), byDistance);
  if (static_cast<int>(found.size()) > k) found.resize(static_cast<std::size_t>(k));
  return found;
}

void ProbeGrid::restore(bool anchored, const glm::dvec3& origin, std::vector<ProbeSite> sites) {
  mAnchored = anchored;
  mOrigin = origin;
  mSites = std::move(sites);
  mByCell.clear();
  mMin = mMax = {0, 0};
  for (std::size_t p = 0; p < mSites.size(); ++p) {
    const GridCell& c = mSites[p].cell;
    mByCell.emplace(key(c), static_cast<int>(p));
    mMin = {std::min(mMin.i, c.i), std::min(mMin.k, c.k)};
    mMax = {std::max(mMax.i, c.i), std::max(mMax.k, c.k)};
  }
}

}  // namespace lumicap
