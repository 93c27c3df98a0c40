#pragma once
// The uniform horizontal grid of cubemap probes (thesis 3.3.2, figures 3.1-3.4,
// after Mantiuk et al.). World X/Z is the ground plane, Y is up.
//
// - The grid is anchored at the first frame's position: probe (0, 0) is centred there.
// - Cell (i, k) holds the points nearest to centre origin + (i d, k d); entering an
//   empty cell initialises its probe (figure 3.2). A probe's height is the height of
//   the first frame that entered its cell; vertical movement is otherwise ignored.
// - The thesis assigns a frame to the probe of its cell only within capture radius r
//   of the centre, r <= d / 2. Every image of a probe is treated as taken at its centre
//   (figure 3.4). Trade-off (thesis): a small r means less parallax error from that
//   assumption (higher fidelity) but fewer usable frames, so maps fill more slowly.
//   The scheduler by default also keeps frames outside r as far frames of their cell's
//   probe, with their distance (SchedulerParams::farFieldFrames, capture_scheduler.h).
// - Sparse: only visited cells exist (hash map), so a 1 km walk costs a few hundred
//   probes, not a dense array.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>

namespace lumicap {

struct GridCell {
  std::int32_t i = 0;  // along world X
  std::int32_t k = 0;  // along world Z
  bool operator==(const GridCell& o) const { return i == o.i && k == o.k; }
};

struct GridParams {
  double spacingMetres = 2.0;        // d
  double captureRadiusMetres = 0.5;  // r, at most d / 2
};

struct ProbeSite {
  GridCell cell;
  glm::dvec3 centre{0.0};  // x, z from the grid; y = height of the first frame in the cell
};

struct GridLookup {
  int probe = -1;         // probe of the frame's cell (created if new); -1 only before anchoring
  bool created = false;   // this call initialised the probe
  bool inRadius = false;  // horizontal distance to the centre <= r (the thesis's rule for belonging to it)
  double horizontalDistance = 0.0;
};

struct ProbeDistance {
  int probe = -1;
  double horizontalDistance = 0.0;
};

class ProbeGrid {
 public:
  explicit ProbeGrid(GridParams params = {});

  const GridParams& params() const { return mParams; }
  bool anchored() const { return mAnchored; }
  const glm::dvec3& origin() const { return mOrigin; }

  // The cell a horizontal position falls in (after anchoring).
  GridCell cellOf(const glm::dvec3& position) const;
  // Centre of a cell in X/Z (its y is the probe's height once the probe exists).
  glm::dvec3 cellCentre(const GridCell& cell, double height) const;

  // Assigns a camera position: anchors the grid on the first call and initialises
  // the probe of a newly entered cell.
  GridLookup locate(const glm::dvec3& position);

  int probeCount() const { return static_cast<int>(mSites.size()); }
  const ProbeSite& site(int probe) const { return mSites[static_cast<std::size_t>(probe)]; }
  std::optional<int> probeAt(const GridCell& cell) const;

  // The k probes nearest to a point by horizontal distance, nearest first (ties by
  // creation order). Searches rings of cells outward, so cost grows with k, not with
  // the number of probes.
  std::vector<ProbeDistance> nearestProbes(const glm::dvec3& position, int k) const;

  // For serialisation: rebuild from stored state.
  void restore(bool anchored, const glm::dvec3& origin, std::vector<ProbeSite> sites);
  const std::vector<ProbeSite>& sites() const { return mSites; }

 private:
  static std::uint64_t key(const GridCell& c);

  GridParams mParams;
  bool mAnchored = false;
  glm::dvec3 mOrigin{0.0};
  std::vector<ProbeSite> mSites;                    // probe id = index
  std::unordered_map<std::uint64_t, int> mByCell;  // cell -> probe id
  GridCell mMin{0, 0}, mMax{0, 0};                  // bounding box of existing cells
};

}  // namespace lumicap
