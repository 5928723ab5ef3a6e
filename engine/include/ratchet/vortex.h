// Vortex cells of the per-cycle displacement field (docs/model.md §8.7):
// the displacement of each disk centre over one loading cycle, with the
// uniform (affine) deformation of the box removed, coarse-grained on a grid;
// its vorticity; the cells (clusters of disks rotating as a whole) found in
// it; and their tracking from cycle to cycle. Pure functions of their inputs,
// no engine internals: the CLI writes them, the viewer draws them.
//
// Coarse-graining: at each grid node a Gaussian-weighted linear fit of the
// residual displacement against position gives u and its gradient directly
// (for a uniform density of points the fitted gradient is the Gaussian-
// smoothed gradient, so nodes near the walls need no one-sided differences).
//
// Cells: the Okubo-Weiss criterion, the usual one for coherent vortices in 2D
// flows: W = s_n^2 + s_s^2 - omega^2 (normal and shear strain, vorticity of
// the coarse-grained field) is negative where rotation dominates strain, i.e.
// where the material turns as a block. A cell is a 4-connected cluster of
// nodes with W < -okubo_weiss_k * sd(W) and the same sign of omega, of at
// least min_nodes nodes.
//
// Rattlers (ratchet/rattlers.h) are left out of everything here when the
// caller passes them as `excluded`: a loose disk moves 10-100 times as far
// per cycle as the backbone around it, and one such disk dominates both the
// least-squares affine fit and the coarse-grained field near it. The grid
// spacing still comes from all disks, so that the grid does not change from
// cycle to cycle with the number of rattlers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ratchet {

struct VortexParams {
  double spacing = 0.0;       // grid spacing, m; 0: the mean disk spacing sqrt(L1 L2 / N)
  // Gaussian coarse-graining width (sd), m; 0: = spacing (the viewer and its
  // goldens use this). In 1000-disk packings single-disk noise then dominates
  // the vorticity; 3 spacings show the swirls of ~10 disks (docs/reproduction.md).
  double kernel = 0.0;
  bool remove_affine = true;  // subtract the least-squares affine fit of the displacements first
  double okubo_weiss_k = 0.2; // threshold: W < -k sd(W) (Isern-Fontanet et al. 2003 use 0.2)
  int min_nodes = 3;          // smaller clusters are noise
  double min_weight = 1.5;    // a node needs this many kernel-weighted disks (sum of weights) to be valid
};

struct VortexCell {
  int id = -1;                // tracking id (VortexTracker); -1 before tracking
  int sense = 0;              // +1 counter-clockwise (omega > 0), -1 clockwise
  double cx = 0.0, cy = 0.0;  // |omega|-weighted centroid, m
  int nodes = 0;
  double area = 0.0;          // m^2 (nodes x spacing^2)
  double radius = 0.0;        // sqrt(area / pi), m
  double circulation = 0.0;   // integral of omega over the cell, m^2 (displacement per cycle x length)
  double rotation = 0.0;      // mean omega / 2: the cell's rigid rotation per cycle, rad (signed)
  double peak = 0.0;          // largest |omega| in the cell
  int born = 0;               // cycle the cell was first seen (tracking)
  int age = 1;                // cycles seen so far, this one included (tracking)
  double radius_sum = 0.0;    // sum of radius over those cycles (tracking; mean = radius_sum / age)
};

struct VortexCells {
  int nx = 0, ny = 0;          // grid nodes; node (i, j) at ((i + 0.5) h, (j + 0.5) h) * (L / (n h))
  double hx = 0.0, hy = 0.0;   // node spacing along x and y, m (the box divided evenly)
  double affine[6] = {0, 0, 0, 0, 0, 0};  // removed: ux = a0 + a1 x + a2 y, uy = a3 + a4 x + a5 y
  // Per node, row-major (index j * nx + i): residual displacement, vorticity
  // dUy/dx - dUx/dy, Okubo-Weiss W, validity, cell index into `cells` or -1.
  std::vector<double> ux, uy, omega, okubo_weiss;
  std::vector<std::uint8_t> valid;
  std::vector<int> label;
  double omega_rms = 0.0;      // over valid nodes
  double w_threshold = 0.0;    // the W below which a node is in a cell (negative)
  std::vector<VortexCell> cells;  // by decreasing |circulation|
};

// The least-squares affine part of a displacement field, u ~ (a0 + a1 x +
// a2 y, a3 + a4 x + a5 y): the uniform deformation of the box and any rigid
// shift. n >= 1 points; a degenerate layout gives zero gradients.
// excluded: 1 for a point left out (empty: none). A fit over fewer than 3
// included points keeps only the mean shift (zero gradients).
void affine_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& dx,
                const std::vector<double>& dy, double a[6], const std::vector<std::uint8_t>& excluded = {});

// x, y: disk centres; dx, dy: their displacements over the cycle (n each);
// the box [0, box_w] x [0, box_h]. Throws std::invalid_argument on
// mismatched sizes or a non-positive box.
// excluded: the rattlers of the cycle, 1 each (empty: none left out).
VortexCells find_vortex_cells(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& dx, const std::vector<double>& dy, double box_w,
                              double box_h, const VortexParams& params = {},
                              const std::vector<std::uint8_t>& excluded = {});

// Persistence without detection parameters: how much of one cycle's field
// the cycle `lag` cycles later repeats. For two fields a, b on a common set
// S of disks that are no rattler in either cycle
//   C = sum_S a.b / sqrt(sum_S |a|^2 sum_S |b|^2),
// a, b the per-disk non-affine displacements, or the coarse-grained
// vorticity interpolated at the disk centres (so that two cycles compare
// at the same material points even when the box's deformation has changed
// the number of grid nodes along a side),
// 1 for the same field, 0 for unrelated ones, -1 for a reversed one. The
// mean is not removed: the non-affine field has none (the affine fit takes
// the mean shift out) and the vorticity's sign is the information.
struct CycleField {
  int cycle = 0;
  std::vector<double> ux, uy;            // per disk: displacement minus the (rattler-free) affine fit
  std::vector<double> ux_all, uy_all;    // per disk: the same with the fit over all disks (for comparison)
  std::vector<std::uint8_t> excluded;    // per disk: 1 for a rattler of the cycle
  std::vector<double> omega;             // per disk: the vorticity at its centre (NaN: no valid node near)
};
// The field of a cycle from its displacements and its VortexCells (already
// found with the same `excluded`).
CycleField make_cycle_field(int cycle, const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& dx, const std::vector<double>& dy,
                            const std::vector<std::uint8_t>& excluded, const VortexCells& cells);

struct FieldCorrelation {
  int cycle = 0, lag = 0;
  int disks = 0;                 // |S| for the non-affine field
  double nonaffine = 0.0;        // C of the rattler-free non-affine fields
  double nonaffine_all = 0.0;    // C over all disks with the all-disk fit (what a rattler-blind analysis sees)
  int vorticity_disks = 0;       // |S| for the vorticity (disks with a valid node near in both cycles)
  double vorticity = 0.0;
};
FieldCorrelation correlate_fields(const CycleField& later, const CycleField& earlier);

// The last `lags` cycles' fields, and each new cycle's correlations with
// them (lag 1..lags, only for cycles present and consecutive in the run).
class FieldPersistence {
 public:
  explicit FieldPersistence(int lags = 10) : lags_(lags) {}
  std::vector<FieldCorrelation> update(CycleField field);
  int lags() const { return lags_; }

 private:
  int lags_;
  std::vector<CycleField> history_;  // oldest first
};

struct VortexTrackParams {
  // A cell continues a cell of the previous cycle of the same sense when
  // their centroids are closer than this times the larger radius; pairs are
  // matched one to one, closest first.
  double max_jump = 1.0;
};

// A cell that has ended (not found in a cycle after it was last seen).
struct VortexLife {
  int id = 0, sense = 0;
  int born = 0, last = 0;      // first and last cycle seen
  int lifetime() const { return last - born + 1; }
  double mean_radius = 0.0;    // m, over its cycles
};

class VortexTracker {
 public:
  explicit VortexTracker(VortexTrackParams p = {}) : params_(p) {}
  // Assigns ids, born and age to `found.cells` (cells of cycle `cycle`),
  // matching them to the live cells of the previous update; cells not
  // matched end and go to ended().
  void update(int cycle, VortexCells& found);
  const std::vector<VortexCell>& live() const { return live_; }
  const std::vector<VortexLife>& ended() const { return ended_; }
  int next_id() const { return next_id_; }
  // Restarts from saved live cells (a resumed run): ids, born, age and radius_sum kept.
  void restore(const std::vector<VortexCell>& live, int next_id, int last_cycle);
  // Lives of the cells still alive, as if they ended now (for summaries).
  std::vector<VortexLife> open_lives() const;

 private:
  VortexTrackParams params_;
  std::vector<VortexCell> live_;
  std::vector<VortexLife> ended_;
  int next_id_ = 0;
  int last_cycle_ = 0;
};

}  // namespace ratchet
