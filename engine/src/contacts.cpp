#include "contacts.h"

#include <algorithm>
#include <cmath>

namespace ratchet {

bool ContactList::stale(const Disks& d, const Walls& w) const {
  if (ref_x.size() != d.size()) return true;
  double max2 = 0.0;
  const std::size_t n = d.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = d.x[i] - ref_x[i], dy = d.y[i] - ref_y[i];
    max2 = std::max(max2, dx * dx + dy * dy);
  }
  const double umax = std::sqrt(max2);
  const double wmax = std::max(std::fabs(w.L[0] - ref_L[0]), std::fabs(w.L[1] - ref_L[1]));
  // Two disks approach by at most 2 umax; a disk and a wall by umax + wmax.
  return 2.0 * umax >= skin_ || umax + wmax >= skin_;
}

void ContactList::rebuild(const Disks& d, const Walls& w) {
  const int n = static_cast<int>(d.size());
  double rmax = 0.0;
  double xmin = 0.0, ymin = 0.0, xmax = w.L[0], ymax = w.L[1];
  for (int i = 0; i < n; ++i) {
    rmax = std::max(rmax, d.r[i]);
    xmin = std::min(xmin, d.x[i]);
    ymin = std::min(ymin, d.y[i]);
    xmax = std::max(xmax, d.x[i]);
    ymax = std::max(ymax, d.y[i]);
  }
  const double cell = 2.0 * rmax + skin_;
  // Cap the grid so that a disk that escaped far cannot make it huge.
  const int nx = static_cast<int>(std::clamp((xmax - xmin) / cell + 1.0, 1.0, 4096.0));
  const int ny = static_cast<int>(std::clamp((ymax - ymin) / cell + 1.0, 1.0, 4096.0));
  // Cells of width `cell`: every partner of a disk lies in the 3x3 block
  // around it (clamping at the grid's edge only merges far cells).
  // Clamped as doubles before the cast: a NaN or huge coordinate (a run
  // about to fail its state check) must not make the conversion undefined.
  auto index = [&](double v, double lo, int n_cells) {
    const double q = (v - lo) / cell;
    return q >= 0.0 ? static_cast<int>(std::min(q, static_cast<double>(n_cells - 1))) : 0;
  };
  auto cell_of = [&](int i, int& ix, int& iy) {
    ix = index(d.x[i], xmin, nx);
    iy = index(d.y[i], ymin, ny);
  };
  cell_head_.assign(static_cast<std::size_t>(nx) * ny, -1);
  cell_next_.assign(n, -1);
  // Insert in descending order so each cell lists its disks ascending.
  for (int i = n - 1; i >= 0; --i) {
    int ix, iy;
    cell_of(i, ix, iy);
    const int c = iy * nx + ix;
    cell_next_[i] = cell_head_[c];
    cell_head_[c] = i;
  }

  scratch_pairs_.clear();
  std::size_t row_begin = 0;
  for (int i = 0; i < n; ++i) {
    int ix, iy;
    cell_of(i, ix, iy);
    row_begin = scratch_pairs_.size();
    for (int oy = -1; oy <= 1; ++oy) {
      const int jy = iy + oy;
      if (jy < 0 || jy >= ny) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        const int jx = ix + ox;
        if (jx < 0 || jx >= nx) continue;
        for (int j = cell_head_[jy * nx + jx]; j >= 0; j = cell_next_[j]) {
          if (j <= i) continue;
          const double dx = d.x[i] - d.x[j], dy = d.y[i] - d.y[j];
          const double reach = d.r[i] + d.r[j] + skin_;
          if (dx * dx + dy * dy < reach * reach) {
            Pair p;
            p.i = i;
            p.j = j;
            scratch_pairs_.push_back(p);
          }
        }
      }
    }
    std::sort(scratch_pairs_.begin() + static_cast<std::ptrdiff_t>(row_begin), scratch_pairs_.end(),
              [](const Pair& a, const Pair& b) { return a.j < b.j; });
  }
  // Carry history: both lists are sorted by (i, j).
  std::size_t k = 0;
  for (Pair& p : scratch_pairs_) {
    while (k < pairs.size() && (pairs[k].i < p.i || (pairs[k].i == p.i && pairs[k].j < p.j))) ++k;
    if (k < pairs.size() && pairs[k].i == p.i && pairs[k].j == p.j) p = pairs[k];
  }
  pairs.swap(scratch_pairs_);

  scratch_walls_.clear();
  for (int wall = 0; wall < 4; ++wall) {
    for (int i = 0; i < n; ++i) {
      double gap = 0.0;
      switch (wall) {
        case kLeft: gap = d.x[i] - d.r[i]; break;
        case kBottom: gap = d.y[i] - d.r[i]; break;
        case kRight: gap = w.L[0] - d.x[i] - d.r[i]; break;
        default: gap = w.L[1] - d.y[i] - d.r[i]; break;
      }
      if (gap < skin_) {
        WallContact c;
        c.wall = wall;
        c.disk = i;
        scratch_walls_.push_back(c);
      }
    }
  }
  k = 0;
  for (WallContact& c : scratch_walls_) {
    while (k < walls.size() && (walls[k].wall < c.wall || (walls[k].wall == c.wall && walls[k].disk < c.disk))) ++k;
    if (k < walls.size() && walls[k].wall == c.wall && walls[k].disk == c.disk) c = walls[k];
  }
  walls.swap(scratch_walls_);

  incident_start.assign(n + 1, 0);
  for (const Pair& p : pairs) {
    ++incident_start[p.i + 1];
    ++incident_start[p.j + 1];
  }
  for (int i = 0; i < n; ++i) incident_start[i + 1] += incident_start[i];
  incident.assign(incident_start[n], 0);
  std::vector<int> fill(incident_start.begin(), incident_start.end() - 1);
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    incident[fill[pairs[p].i]++] = p;
    incident[fill[pairs[p].j]++] = p;
  }

  ref_x = d.x;
  ref_y = d.y;
  ref_L[0] = w.L[0];
  ref_L[1] = w.L[1];
  ++builds;
}

}  // namespace ratchet
