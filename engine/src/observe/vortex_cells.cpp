#include "ratchet/vortex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ratchet {

// In centred coordinates: the constant decouples and the 2x2 normal
// equations stay well conditioned.
void affine_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& dx,
                const std::vector<double>& dy, double a[6], const std::vector<std::uint8_t>& excluded) {
  const std::size_t n = x.size();
  if (!excluded.empty() && excluded.size() != n)
    throw std::invalid_argument("affine_fit: excluded must have one entry per point (or none)");
  auto in = [&](std::size_t i) { return excluded.empty() || !excluded[i]; };
  double xm = 0, ym = 0, used = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (in(i)) xm += x[i], ym += y[i], used += 1;
  for (int k = 0; k < 6; ++k) a[k] = 0.0;
  if (used == 0) return;
  xm /= used;
  ym /= used;
  double sxx = 0, sxy = 0, syy = 0, su[2] = {0, 0}, sxu[2] = {0, 0}, syu[2] = {0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!in(i)) continue;
    const double X = x[i] - xm, Y = y[i] - ym;
    const double u[2] = {dx[i], dy[i]};
    sxx += X * X, sxy += X * Y, syy += Y * Y;
    for (int k = 0; k < 2; ++k) su[k] += u[k], sxu[k] += X * u[k], syu[k] += Y * u[k];
  }
  const double det = sxx * syy - sxy * sxy;
  for (int k = 0; k < 2; ++k) {
    double gx = 0, gy = 0;
    if (det > 0 && used >= 3) {
      gx = (syy * sxu[k] - sxy * syu[k]) / det;
      gy = (sxx * syu[k] - sxy * sxu[k]) / det;
    }
    a[3 * k + 1] = gx;
    a[3 * k + 2] = gy;
    a[3 * k + 0] = su[k] / used - gx * xm - gy * ym;
  }
}

namespace {

// Solves the symmetric 3x3 system M c = r (Cramer; M is a weighted moment
// matrix, positive definite when the node sees points around it).
bool solve3(const double M[3][3], const double r[3], double c[3]) {
  const double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                     M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                     M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  const double scale = M[0][0] * M[1][1] * M[2][2];
  if (!(std::abs(det) > 1e-9 * std::abs(scale)) || scale == 0) return false;
  for (int k = 0; k < 3; ++k) {
    double A[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A[i][j] = j == k ? r[i] : M[i][j];
    c[k] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
            A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) /
           det;
  }
  return true;
}

}  // namespace

VortexCells find_vortex_cells(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& dx, const std::vector<double>& dy, double box_w,
                              double box_h, const VortexParams& p, const std::vector<std::uint8_t>& excluded) {
  const std::size_t n = x.size();
  if (!excluded.empty() && excluded.size() != n)
    throw std::invalid_argument("find_vortex_cells: excluded must have one entry per disk (got " +
                                std::to_string(excluded.size()) + " for " + std::to_string(n) + ")");
  auto in = [&](std::size_t i) { return excluded.empty() || !excluded[i]; };
  if (y.size() != n || dx.size() != n || dy.size() != n)
    throw std::invalid_argument("find_vortex_cells: x, y, dx, dy must have the same length (got " +
                                std::to_string(n) + ", " + std::to_string(y.size()) + ", " +
                                std::to_string(dx.size()) + ", " + std::to_string(dy.size()) + ")");
  if (!(box_w > 0) || !(box_h > 0))
    throw std::invalid_argument("find_vortex_cells: the box must have positive size");
  if (p.spacing < 0 || p.kernel < 0 || p.okubo_weiss_k < 0 || p.min_nodes < 1)
    throw std::invalid_argument("find_vortex_cells: spacing, kernel, okubo_weiss_k must be >= 0, min_nodes >= 1");
  VortexCells out;
  if (n < 3) return out;

  const double spacing = p.spacing > 0 ? p.spacing : std::sqrt(box_w * box_h / static_cast<double>(n));
  const double sigma = p.kernel > 0 ? p.kernel : spacing;
  out.nx = std::max(1, static_cast<int>(std::lround(box_w / spacing)));
  out.ny = std::max(1, static_cast<int>(std::lround(box_h / spacing)));
  out.hx = box_w / out.nx;
  out.hy = box_h / out.ny;
  const int nx = out.nx, ny = out.ny;
  const std::size_t nodes = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);

  if (p.remove_affine) affine_fit(x, y, dx, dy, out.affine, excluded);
  auto residual = [&](std::size_t i, double& ux, double& uy) {
    ux = dx[i] - (out.affine[0] + out.affine[1] * x[i] + out.affine[2] * y[i]);
    uy = dy[i] - (out.affine[3] + out.affine[4] * x[i] + out.affine[5] * y[i]);
  };

  // Weighted moments per node, accumulated disk by disk over the nodes within
  // 3 sigma (beyond, weights are below 1.1e-2 and cut off).
  struct Moments {
    double M[3][3] = {};
    double ru[3] = {}, rv[3] = {};
  };
  std::vector<Moments> mom(nodes);
  const double cut = 3.0 * sigma, inv2s2 = 1.0 / (2.0 * sigma * sigma);
  for (std::size_t k = 0; k < n; ++k) {
    if (!in(k)) continue;
    double ux, uy;
    residual(k, ux, uy);
    const int i0 = std::max(0, static_cast<int>(std::floor((x[k] - cut) / out.hx - 0.5)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((x[k] + cut) / out.hx - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y[k] - cut) / out.hy - 0.5)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((y[k] + cut) / out.hy - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      const double Y = y[k] - (j + 0.5) * out.hy;
      for (int i = i0; i <= i1; ++i) {
        const double X = x[k] - (i + 0.5) * out.hx;
        const double r2 = X * X + Y * Y;
        if (r2 > cut * cut) continue;
        const double w = std::exp(-r2 * inv2s2);
        Moments& m = mom[static_cast<std::size_t>(j) * nx + i];
        const double b[3] = {1.0, X, Y};
        for (int a = 0; a < 3; ++a) {
          for (int c = 0; c < 3; ++c) m.M[a][c] += w * b[a] * b[c];
          m.ru[a] += w * b[a] * ux;
          m.rv[a] += w * b[a] * uy;
        }
      }
    }
  }

  out.ux.assign(nodes, 0.0);
  out.uy.assign(nodes, 0.0);
  out.omega.assign(nodes, 0.0);
  out.okubo_weiss.assign(nodes, 0.0);
  out.valid.assign(nodes, 0);
  out.label.assign(nodes, -1);
  double w_sum = 0, w_sum2 = 0, o_sum2 = 0;
  int n_valid = 0;
  for (std::size_t q = 0; q < nodes; ++q) {
    const Moments& m = mom[q];
    if (m.M[0][0] < p.min_weight) continue;
    double cu[3], cv[3];
    if (!solve3(m.M, m.ru, cu) || !solve3(m.M, m.rv, cv)) continue;
    // cu = (u, du/dx, du/dy) at the node.
    const double omega = cv[1] - cu[2];
    const double sn = cu[1] - cv[2], ss = cv[1] + cu[2];
    const double W = sn * sn + ss * ss - omega * omega;
    out.ux[q] = cu[0];
    out.uy[q] = cv[0];
    out.omega[q] = omega;
    out.okubo_weiss[q] = W;
    out.valid[q] = 1;
    ++n_valid;
    w_sum += W, w_sum2 += W * W, o_sum2 += omega * omega;
  }
  if (n_valid == 0) return out;
  out.omega_rms = std::sqrt(o_sum2 / n_valid);
  const double w_mean = w_sum / n_valid;
  const double w_sd = std::sqrt(std::max(0.0, w_sum2 / n_valid - w_mean * w_mean));
  out.w_threshold = -p.okubo_weiss_k * w_sd;

  // A rounding floor: a field that is affine to machine precision has no
  // cells, however its rounding noise is distributed.
  double u2 = 0, used = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (in(k)) u2 += dx[k] * dx[k] + dy[k] * dy[k], used += 1;
  const double omega_floor = 1e-9 * std::sqrt(u2 / std::max(used, 1.0)) / spacing;
  auto in_cell = [&](std::size_t q) {
    return out.valid[q] && out.okubo_weiss[q] < out.w_threshold && out.okubo_weiss[q] < 0 &&
           std::abs(out.omega[q]) > omega_floor;
  };
  // 4-connected clusters of same-sign vorticity (flood fill, explicit stack).
  std::vector<int> stack;
  std::vector<int> members;
  std::vector<VortexCell> cells;
  std::vector<std::vector<int>> cell_nodes;
  for (std::size_t q0 = 0; q0 < nodes; ++q0) {
    if (out.label[q0] != -1 || !in_cell(q0)) continue;
    const int sense = out.omega[q0] > 0 ? 1 : -1;
    members.clear();
    stack.assign(1, static_cast<int>(q0));
    out.label[q0] = -2;  // visited
    while (!stack.empty()) {
      const int q = stack.back();
      stack.pop_back();
      members.push_back(q);
      const int i = q % nx, j = q / nx;
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& b : nb) {
        if (b[0] < 0 || b[0] >= nx || b[1] < 0 || b[1] >= ny) continue;
        const int r = b[1] * nx + b[0];
        if (out.label[r] != -1 || !in_cell(r) || (out.omega[r] > 0 ? 1 : -1) != sense) continue;
        out.label[r] = -2;
        stack.push_back(r);
      }
    }
    if (static_cast<int>(members.size()) < p.min_nodes) {
      for (int q : members) out.label[q] = -3;  // too small: not a cell (reset below)
      continue;
    }
    VortexCell c;
    c.sense = sense;
    c.nodes = static_cast<int>(members.size());
    const double dA = out.hx * out.hy;
    c.area = c.nodes * dA;
    c.radius = std::sqrt(c.area / M_PI);
    double wsum = 0, osum = 0;
    for (int q : members) {
      const double o = out.omega[q], w = std::abs(o);
      c.cx += w * (q % nx + 0.5) * out.hx;
      c.cy += w * (q / nx + 0.5) * out.hy;
      wsum += w;
      osum += o;
      c.peak = std::max(c.peak, w);
    }
    c.cx /= wsum;
    c.cy /= wsum;
    c.circulation = osum * dA;
    c.rotation = 0.5 * osum / c.nodes;
    cells.push_back(c);
    cell_nodes.push_back(members);
  }
  for (int& l : out.label) l = -1;
  std::vector<std::size_t> order(cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(cells[a].circulation) > std::abs(cells[b].circulation);
  });
  for (std::size_t k = 0; k < order.size(); ++k) {
    out.cells.push_back(cells[order[k]]);
    for (int q : cell_nodes[order[k]]) out.label[q] = static_cast<int>(k);
  }
  return out;
}

CycleField make_cycle_field(int cycle, const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& dx, const std::vector<double>& dy,
                            const std::vector<std::uint8_t>& excluded, const VortexCells& cells) {
  CycleField f;
  f.cycle = cycle;
  const std::size_t n = x.size();
  f.excluded = excluded.empty() ? std::vector<std::uint8_t>(n, 0) : excluded;
  double all[6];
  affine_fit(x, y, dx, dy, all);
  const double* a = cells.affine;
  f.ux.resize(n), f.uy.resize(n), f.ux_all.resize(n), f.uy_all.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.ux[i] = dx[i] - (a[0] + a[1] * x[i] + a[2] * y[i]);
    f.uy[i] = dy[i] - (a[3] + a[4] * x[i] + a[5] * y[i]);
    f.ux_all[i] = dx[i] - (all[0] + all[1] * x[i] + all[2] * y[i]);
    f.uy_all[i] = dy[i] - (all[3] + all[4] * x[i] + all[5] * y[i]);
  }
  // Bilinear in the valid nodes around the centre (weights renormalised
  // over the valid ones); node (i, j) sits at ((i + 0.5) hx, (j + 0.5) hy).
  f.omega.assign(n, std::numeric_limits<double>::quiet_NaN());
  if (cells.nx > 0 && cells.ny > 0 && cells.omega.size() == static_cast<std::size_t>(cells.nx) * cells.ny) {
    for (std::size_t d = 0; d < n; ++d) {
      const double gx = x[d] / cells.hx - 0.5, gy = y[d] / cells.hy - 0.5;
      const int i0 = static_cast<int>(std::floor(gx)), j0 = static_cast<int>(std::floor(gy));
      const double fx = gx - i0, fy = gy - j0;
      double sum = 0, wsum = 0;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const int i = std::clamp(i0 + di, 0, cells.nx - 1), j = std::clamp(j0 + dj, 0, cells.ny - 1);
          const std::size_t q = static_cast<std::size_t>(j) * cells.nx + i;
          if (!cells.valid[q]) continue;
          const double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy);
          sum += w * cells.omega[q], wsum += w;
        }
      if (wsum > 0) f.omega[d] = sum / wsum;
    }
  }
  return f;
}

FieldCorrelation correlate_fields(const CycleField& b, const CycleField& a) {
  FieldCorrelation c;
  c.cycle = b.cycle;
  c.lag = b.cycle - a.cycle;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto ratio = [&](double ab, double aa, double bb) { return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : nan; };
  if (a.ux.size() == b.ux.size()) {
    double ab = 0, aa = 0, bb = 0, ab_all = 0, aa_all = 0, bb_all = 0;
    for (std::size_t i = 0; i < a.ux.size(); ++i) {
      ab_all += a.ux_all[i] * b.ux_all[i] + a.uy_all[i] * b.uy_all[i];
      aa_all += a.ux_all[i] * a.ux_all[i] + a.uy_all[i] * a.uy_all[i];
      bb_all += b.ux_all[i] * b.ux_all[i] + b.uy_all[i] * b.uy_all[i];
      if (a.excluded[i] || b.excluded[i]) continue;
      ++c.disks;
      ab += a.ux[i] * b.ux[i] + a.uy[i] * b.uy[i];
      aa += a.ux[i] * a.ux[i] + a.uy[i] * a.uy[i];
      bb += b.ux[i] * b.ux[i] + b.uy[i] * b.uy[i];
    }
    c.nonaffine = ratio(ab, aa, bb);
    c.nonaffine_all = ratio(ab_all, aa_all, bb_all);
  } else {
    c.nonaffine = c.nonaffine_all = nan;
  }
  c.vorticity = nan;
  if (a.omega.size() == b.omega.size() && a.excluded.size() == a.omega.size() &&
      b.excluded.size() == b.omega.size()) {
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t d = 0; d < a.omega.size(); ++d) {
      if (a.excluded[d] || b.excluded[d] || !std::isfinite(a.omega[d]) || !std::isfinite(b.omega[d])) continue;
      ++c.vorticity_disks;
      ab += a.omega[d] * b.omega[d], aa += a.omega[d] * a.omega[d], bb += b.omega[d] * b.omega[d];
    }
    c.vorticity = ratio(ab, aa, bb);
  }
  return c;
}

std::vector<FieldCorrelation> FieldPersistence::update(CycleField field) {
  std::vector<FieldCorrelation> out;
  if (lags_ <= 0) return out;
  // A gap in the cycles (fields switched off for a while) starts afresh.
  if (!history_.empty() && history_.back().cycle != field.cycle - 1) history_.clear();
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) out.push_back(correlate_fields(field, *it));
  history_.push_back(std::move(field));
  if (static_cast<int>(history_.size()) > lags_) history_.erase(history_.begin());
  return out;
}

void VortexTracker::update(int cycle, VortexCells& found) {
  // Candidate pairs (previous live cell, new cell) of the same sense within
  // reach, matched greedily closest first: one to one.
  struct Cand {
    double d;
    std::size_t a, b;
  };
  std::vector<Cand> cand;
  const bool consecutive = cycle == last_cycle_ + 1;
  if (consecutive) {
    for (std::size_t a = 0; a < live_.size(); ++a)
      for (std::size_t b = 0; b < found.cells.size(); ++b) {
        const VortexCell &o = live_[a], &c = found.cells[b];
        if (o.sense != c.sense) continue;
        const double d = std::hypot(o.cx - c.cx, o.cy - c.cy);
        if (d <= params_.max_jump * std::max(o.radius, c.radius)) cand.push_back({d, a, b});
      }
  }
  std::stable_sort(cand.begin(), cand.end(), [](const Cand& l, const Cand& r) { return l.d < r.d; });
  std::vector<int> match_of_new(found.cells.size(), -1);
  std::vector<char> old_used(live_.size(), 0);
  for (const Cand& c : cand) {
    if (old_used[c.a] || match_of_new[c.b] >= 0) continue;
    old_used[c.a] = 1;
    match_of_new[c.b] = static_cast<int>(c.a);
  }
  for (std::size_t a = 0; a < live_.size(); ++a) {
    if (old_used[a]) continue;
    const VortexCell& o = live_[a];
    ended_.push_back({o.id, o.sense, o.born, o.born + o.age - 1, o.radius_sum / o.age});
  }
  for (std::size_t b = 0; b < found.cells.size(); ++b) {
    VortexCell& c = found.cells[b];
    if (match_of_new[b] >= 0) {
      const auto a = static_cast<std::size_t>(match_of_new[b]);
      c.id = live_[a].id;
      c.born = live_[a].born;
      c.age = live_[a].age + 1;
      c.radius_sum = live_[a].radius_sum + c.radius;
    } else {
      c.id = next_id_++;
      c.born = cycle;
      c.age = 1;
      c.radius_sum = c.radius;
    }
  }
  live_ = found.cells;
  last_cycle_ = cycle;
}

void VortexTracker::restore(const std::vector<VortexCell>& live, int next_id, int last_cycle) {
  live_ = live;
  next_id_ = next_id;
  last_cycle_ = last_cycle;
}

std::vector<VortexLife> VortexTracker::open_lives() const {
  std::vector<VortexLife> v;
  for (std::size_t a = 0; a < live_.size(); ++a) {
    const VortexCell& o = live_[a];
    v.push_back({o.id, o.sense, o.born, o.born + o.age - 1, o.radius_sum / o.age});
  }
  return v;
}

}  // namespace ratchet
