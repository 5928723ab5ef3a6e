#include "contacts.h"

#include <algorithm>
#include <cmath>

namespace ratchet {

double ContactList::max_displacement2(const Disks& d, int begin, int end) const {
  double max2 = 0.0;
  for (int i = begin; i < end; ++i) {
    const double dx = d.x[i] - ref_x[i], dy = d.y[i] - ref_y[i];
    max2 = std::max(max2, dx * dx + dy * dy);
  }
  return max2;
}

bool ContactList::stale_given(double max2, const Walls& w) const {
  const double umax = std::sqrt(max2);
  const double wmax = std::max(std::fabs(w.L[0] - ref_L[0]), std::fabs(w.L[1] - ref_L[1]));
  // Two disks approach by at most 2 umax; a disk and a wall by umax + wmax.
  return 2.0 * umax >= skin_ || umax + wmax >= skin_;
}

bool ContactList::stale(const Disks& d, const Walls& w) const {
  if (ref_x.size() != d.size()) return true;
  return stale_given(max_displacement2(d, 0, static_cast<int>(d.size())), w);
}

void ContactList::rebuild(const Disks& d, const Walls& w) {
  rebuild_begin(d, w, 1);
  rebuild_rows(d, 0);
  rebuild_end(d, w);
}

void ContactList::rebuild_begin(const Disks& d, const Walls& w, int parts) {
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
  // Cap the grid so that a disk that escaped far cannot make it huge: at
  // most 4096 cells a side and 16 N + 4096 in all (a packing needs about N
  // / 4). Disks beyond the cap share the last row or column, which keeps the
  // search correct and only slows it for the escaped disk. (The fuzzer found
  // a blown-up state filling a 4096^2 grid at every rebuild.)
  double fx = std::clamp((xmax - xmin) / cell + 1.0, 1.0, 4096.0);
  double fy = std::clamp((ymax - ymin) / cell + 1.0, 1.0, 4096.0);
  const double max_cells = 16.0 * n + 4096.0;
  if (fx * fy > max_cells) {
    if (fx >= fy) fx = std::max(1.0, std::min(fx, max_cells / fy));
    else fy = std::max(1.0, std::min(fy, max_cells / fx));
    if (fx * fy > max_cells) fx = fy = std::floor(std::sqrt(max_cells));
  }
  const int nx = static_cast<int>(fx), ny = static_cast<int>(fy);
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
  // Counting sort of the disks by cell (ascending index within a cell), with
  // copies of x, y, r in that order: the candidate scan then reads
  // contiguous memory instead of chasing a linked list through the disks.
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny;
  cell_start_.assign(ncell + 1, 0);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    int ix, iy;
    cell_of(i, ix, iy);
    cell_of_[i] = iy * nx + ix;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_disk_.resize(n);
  cell_x_.resize(n);
  cell_y_.resize(n);
  cell_r_.resize(n);
  {
    std::vector<int>& fill = cell_fill_;
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) {
      const int s = fill[cell_of_[i]]++;
      cell_disk_[s] = i;
      cell_x_[s] = d.x[i];
      cell_y_[s] = d.y[i];
      cell_r_[s] = d.r[i];
    }
  }

  grid_nx_ = nx;
  grid_ny_ = ny;
  parts_.resize(parts);
}

// New rows in ascending (i, j) order, each merged with the old list as it
// is made (both sorted by (i, j)) so surviving pairs keep their history.
void ContactList::rebuild_rows(const Disks& d, int part) {
  const int n = static_cast<int>(d.size()), parts = static_cast<int>(parts_.size());
  const int nx = grid_nx_, ny = grid_ny_;
  const int begin = static_cast<int>(static_cast<long long>(n) * part / parts);
  const int end = static_cast<int>(static_cast<long long>(n) * (part + 1) / parts);
  std::vector<Pair>& out = parts_[part].pairs;
  out.clear();
  // The old list's first pair of this part's disks.
  std::size_t k = std::lower_bound(pairs.begin(), pairs.end(), begin, [](const Pair& p, int i) { return p.i < i; }) -
                  pairs.begin();
  const int* cs = cell_start_.data();
  const int* cd = cell_disk_.data();
  const double* cx = cell_x_.data();
  const double* cy = cell_y_.data();
  const double* cr = cell_r_.data();
  std::vector<int>& row = parts_[part].row;
  for (int i = begin; i < end; ++i) {
    const int c = cell_of_[i];
    const int iy = c / nx, ix = c - iy * nx;
    const double xi = d.x[i], yi = d.y[i], ri = d.r[i];
    row.clear();
    for (int jy = std::max(iy - 1, 0); jy <= std::min(iy + 1, ny - 1); ++jy) {
      // The stencil's cells in one grid row are adjacent in the sorted order.
      const int c0 = jy * nx + std::max(ix - 1, 0), c1 = jy * nx + std::min(ix + 1, nx - 1);
      for (int s = cs[c0]; s < cs[c1 + 1]; ++s) {
        const double dx = xi - cx[s], dy = yi - cy[s];
        const double reach = ri + cr[s] + skin_;
        if (dx * dx + dy * dy < reach * reach && cd[s] > i) row.push_back(cd[s]);
      }
    }
    std::sort(row.begin(), row.end());  // a handful of partners
    for (int j : row) {
      while (k < pairs.size() && (pairs[k].i < i || (pairs[k].i == i && pairs[k].j < j))) ++k;
      if (k < pairs.size() && pairs[k].i == i && pairs[k].j == j) {
        out.push_back(pairs[k]);
      } else {
        Pair p;
        p.i = i;
        p.j = j;
        out.push_back(p);
      }
    }
  }
}

void ContactList::rebuild_end(const Disks& d, const Walls& w) {
  const int n = static_cast<int>(d.size());
  if (parts_.size() == 1) {
    pairs.swap(parts_[0].pairs);
  } else {
    std::size_t total = 0;
    for (const RowPart& p : parts_) total += p.pairs.size();
    scratch_pairs_.resize(total);
    std::size_t at = 0;
    for (const RowPart& p : parts_) {
      std::copy(p.pairs.begin(), p.pairs.end(), scratch_pairs_.begin() + at);
      at += p.pairs.size();
    }
    pairs.swap(scratch_pairs_);
  }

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
  std::size_t k = 0;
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
