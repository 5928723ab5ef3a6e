// Candidate contacts with their tangential history: a Verlet list (pairs
// closer than R_i + R_j + skin), built in O(N) from a cell grid, and the disks
// within the skin of each wall. Rebuilt when the largest displacement since the
// last build could let an unseen pair touch; the history of every pair that
// survives a rebuild is carried over. Pairs are sorted by (i, j), which makes
// the force summation order, and so every result, independent of how and
// when the list was built.
#pragma once

#include <cstdint>
#include <vector>

#include "disks.h"

namespace ratchet {

struct Pair {
  int i = 0, j = 0;             // i < j
  double xi = 0.0;              // stored elastic tangential displacement, along t
  double nx = 1.0, ny = 0.0;    // normal at the previous step (classic: history projection)
  double fn = 0.0, ft = 0.0;    // last forces (for views, stresses and measurements)
  std::uint8_t touching = 0, sliding = 0;
};

enum Wall : int { kLeft = 0, kBottom = 1, kRight = 2, kTop = 3 };

struct WallContact {
  int wall = 0;  // Wall
  int disk = 0;
  double xi = 0.0;
  double fn = 0.0, ft = 0.0;
  std::uint8_t touching = 0, sliding = 0;
};

class ContactList {
 public:
  std::vector<Pair> pairs;
  std::vector<WallContact> walls;
  // Per disk, the indices of the pairs it belongs to, ascending (CSR): lets
  // threads gather forces per disk in the same order a serial scatter adds them.
  std::vector<int> incident_start, incident;
  std::int64_t builds = 0;

  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }
  // True when a rebuild is needed for the current positions.
  bool stale(const Disks& d, const Walls& w) const;
  // Its two parts, for threads that each scan a range of disks (the max is
  // the same whatever the split): the largest squared displacement since the
  // last build over disks [begin, end) (requires a build for these disks),
  // and the verdict from the largest over all disks.
  double max_displacement2(const Disks& d, int begin, int end) const;
  bool stale_given(double max2, const Walls& w) const;
  // max_displacement2, or -1 before the first build (no reference state).
  double moved2_since_build(const Disks& d, int begin, int end) const {
    return ref_x.size() == d.size() ? max_displacement2(d, begin, end) : -1.0;
  }
  void rebuild(const Disks& d, const Walls& w);
  // The same in three parts, for a team of threads: rebuild_begin (one
  // thread: the cell grid), then rebuild_rows(t, parts) for every t (any
  // thread each, concurrently: the pairs of disks [n t / parts, n (t+1) /
  // parts)), then rebuild_end (one thread: the parts joined in order, the
  // walls' contacts). The list is the serial rebuild's, pair for pair.
  void rebuild_begin(const Disks& d, const Walls& w, int parts);
  void rebuild_rows(const Disks& d, int part);
  void rebuild_end(const Disks& d, const Walls& w);
  // Reference state of the last build (saved in checkpoints for bit-exact resume).
  std::vector<double> ref_x, ref_y;
  double ref_L[2] = {0.0, 0.0};
  std::size_t grid_cells() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }  // of the last build

 private:
  double skin_ = 0.0;
  std::vector<int> cell_start_, cell_of_, cell_disk_, cell_fill_;
  std::vector<double> cell_x_, cell_y_, cell_r_;
  int grid_nx_ = 0, grid_ny_ = 0;
  struct RowPart {  // one part's pairs, with its own scratch row
    std::vector<Pair> pairs;
    std::vector<int> row;
  };
  std::vector<RowPart> parts_;
  std::vector<Pair> scratch_pairs_;
  std::vector<WallContact> scratch_walls_;
};

}  // namespace ratchet
