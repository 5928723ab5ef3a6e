#include "run_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <numeric>
#include <vector>

#include "ratchet/simulation.h"

namespace ratchet {

namespace {

[[noreturn]] void fail(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void fail(const char* fmt, ...) {
  char msg[600];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  throw RunError(msg);
}

bool finite(double a, double b, double c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

// Whether the pairs need scanning: no pair of this list can be deeper than
// r_max (d < max(r_i, r_j)) if at the last full scan every pair had at
// least `clearance` to spare and no disk has since moved more than
// moved + moved_then (both measured from the list's reference positions),
// since d can shrink by at most twice that. In a packing the clearance is
// about r_min and the displacements below the skin, so after a rebuild's
// first check the pairs are skipped until the next rebuild.
bool pairs_need_scan(const World& w, double moved2) {
  const World::PairClearance& c = w.pair_clearance;
  return moved2 < 0.0 || c.build != w.contacts.builds ||
         !(c.clearance > 2.0 * (std::sqrt(moved2) + c.moved) * (1.0 + 1e-9));
}

// The smallest d - max(r_i, r_j) over pairs [begin, end) (none fails when
// it is > 0).
double clearance(const World& w, int begin, int end) {
  const Disks& d = w.disks;
  double c = std::numeric_limits<double>::infinity();
  for (int k = begin; k < end; ++k) {
    const Pair& p = w.contacts.pairs[k];
    const double dx = d.x[p.i] - d.x[p.j], dy = d.y[p.i] - d.y[p.j];
    c = std::min(c, std::sqrt(dx * dx + dy * dy) - std::max(d.r[p.i], d.r[p.j]));
  }
  return c;
}

void record_clearance(const World& w, double c, double moved2) {
  if (moved2 >= 0.0) w.pair_clearance = {w.contacts.builds, c, std::sqrt(moved2)};
}

// The disks' checks below as one verdict: true only when every disk passes
// them and the kinetic energy is clearly below its limit; then the pairs,
// only if pairs_need_scan. On w.threads threads when the step runs on them,
// else on this one. It passes nothing the serial loops fail: its
// finiteness flag catches every non-finite value (and, rarely, finite ones
// whose sum overflows, left to the serial loops), the box and pair tests
// are the serial loops' own on maxima and minima (the same in any order),
// and the kinetic energy is summed in another order and
// with the masses instead of their inverses, so it passes only with a
// margin (1e-6 relative, far above the ~N eps either can change it by) and
// anything closer is left to the serial sum. So whatever it returns,
// check_world's verdict and message are the serial ones. No division and
// no branch per disk.
bool all_pass(const World& w, const RunLimits& limits) {
  const int np = static_cast<int>(w.contacts.pairs.size());
  const int T = w.threads > 1 && np >= w.parallel_min_pairs ? w.threads : 1;
  // The step's own scan if it took one (World::scan_with_step), else one
  // range of disks per member, the step's own (World::disk_cut): a thread
  // reads the disks whose lines its core holds already.
  std::vector<World::DiskScan> fresh;
  const std::vector<World::DiskScan>* parts = &w.disk_scan;
  if (w.disk_scan_step != w.steps || static_cast<int>(w.disk_scan.size()) != T) {
    fresh.resize(T);
    if (T == 1) fresh[0] = w.scan_disks(0, static_cast<int>(w.disks.size()));
    else w.team().run([&](int t) { fresh[t] = w.scan_disks(w.disk_cut(t), w.disk_cut(t + 1)); });
    parts = &fresh;
  }
  // Combined in member order. A centre outside [0, L] fails as the serial
  // loop's comparisons would (a non-finite one is already counted bad).
  int bad = 0;
  double ke = 0.0, moved2 = -1.0;
  for (const World::DiskScan& p : *parts) {
    bad += p.bad + (p.x_min < 0.0) + (p.x_max > w.walls.L[0]) + (p.y_min < 0.0) + (p.y_max > w.walls.L[1]);
    ke += p.ke;
    moved2 = std::max(moved2, p.moved2);
  }
  for (int m = 0; m < 2; ++m) ke += 0.5 * w.walls.mass[m] * w.walls.v[m] * w.walls.v[m];
  if (bad != 0 || !(limits.kinetic_max <= 0.0 || ke <= limits.kinetic_max * (1.0 - 1e-6))) return false;
  if (!pairs_need_scan(w, moved2)) return true;
  std::vector<double> clear(T);
  if (T == 1) {
    clear[0] = clearance(w, 0, np);
  } else {
    w.team().run([&](int t) {
      clear[t] = clearance(w, static_cast<int>(static_cast<long long>(np) * t / T),
                           static_cast<int>(static_cast<long long>(np) * (t + 1) / T));
    });
  }
  double c = std::numeric_limits<double>::infinity();
  for (double ct : clear) c = std::min(c, ct);
  if (!(c > 0.0)) return false;
  record_clearance(w, c, moved2);
  return true;
}

}  // namespace

void check_world(const World& w, const char* phase, const RunLimits& limits, bool verdict_first) {
  const Disks& d = w.disks;
  const long long step = static_cast<long long>(w.steps);
  const double dt = w.clock.dt;
  for (int a = 0; a < 2; ++a) {
    const char* name = a == 0 ? "right" : "top";
    if (!finite(w.walls.L[a], w.walls.v[a], w.walls.f_disks[a]) || !std::isfinite(w.walls.sigma[a]) ||
        w.walls.L[a] <= 0.0) {
      fail("%s: the %s wall blew up at step %lld (position %g m, velocity %g m/s, force of the disks %g N, "
           "applied stress %g N/m); reduce integration.dt_fraction (dt = %g s) or increase walls.mass_rows",
           phase, name, step, w.walls.L[a], w.walls.v[a], w.walls.f_disks[a], w.walls.sigma[a], dt);
    }
  }
  // The cheap verdict first: a run that passes (nearly every call) skips
  // the scans below, which name what failed. They took ~5 % of a
  // one-thread run's instructions at N = 4000 (two divisions and nine
  // branches per disk; docs/performance.md, "Where a step's time goes"), and with threads
  // they would be the largest serial part.
  if (verdict_first && all_pass(w, limits)) return;
  const double L1 = w.walls.L[0], L2 = w.walls.L[1];
  const double moved2 = w.contacts.moved2_since_build(d, 0, static_cast<int>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i) {
    const bool state_ok = finite(d.x[i], d.y[i], d.phi[i]) && finite(d.vx[i], d.vy[i], d.w[i]);
    const bool force_ok = finite(d.fx[i], d.fy[i], d.tq[i]);
    if (!state_ok || !force_ok) {
      fail("%s: disk %lld (radius %g m) has a non-finite %s at step %lld: position (%g, %g) m, velocity (%g, %g) "
           "m/s, omega %g 1/s, force (%g, %g) N, torque %g N m; reduce integration.dt_fraction (dt = %g s)",
           phase, d.input_id(i), d.r[i], state_ok ? "force" : "state", step, d.x[i], d.y[i], d.vx[i], d.vy[i], d.w[i], d.fx[i],
           d.fy[i], d.tq[i], dt);
    }
    const char* wall = d.x[i] < 0.0 ? "left" : d.x[i] > L1 ? "right" : d.y[i] < 0.0 ? "bottom" : d.y[i] > L2 ? "top"
                                                                                                          : nullptr;
    if (wall) {
      fail("%s: disk %lld (radius %g m) was pushed through the %s wall at step %lld: centre (%g, %g) m in the box "
           "[0, %g] x [0, %g] m, velocity (%g, %g) m/s; the load or the time step is too large for the contact "
           "stiffness (lower loading.p0 or delta_sigma, or integration.dt_fraction)",
           phase, d.input_id(i), d.r[i], wall, step, d.x[i], d.y[i], L1, L2, d.vx[i], d.vy[i]);
    }
  }
  // Every listed pair, not only those flagged touching: the flags are those
  // of the last force evaluation.
  const bool scan = pairs_need_scan(w, moved2);
  double clear = std::numeric_limits<double>::infinity();  // as clearance() makes it
  for (const Pair& p : w.contacts.pairs) {
    if (!scan) break;
    // overlap > r_min  <=>  d < r_max.
    const double dx = d.x[p.i] - d.x[p.j], dy = d.y[p.i] - d.y[p.j];
    const double rmin = std::min(d.r[p.i], d.r[p.j]), rmax = std::max(d.r[p.i], d.r[p.j]);
    clear = std::min(clear, std::sqrt(dx * dx + dy * dy) - rmax);
    if (dx * dx + dy * dy < rmax * rmax) {
      const double overlap = d.r[p.i] + d.r[p.j] - std::sqrt(dx * dx + dy * dy);
      // Named in input order, smaller index first, as a packing file lists them.
      const bool flip = d.input_id(p.i) > d.input_id(p.j);
      const int a = flip ? p.j : p.i, b = flip ? p.i : p.j;
      fail("%s: disks %lld and %lld (radii %g and %g m) overlap by %g m, more than the smaller radius %g m, at step %lld "
           "(normal force %g N): one was pushed through the other; the load or the time step is too large for the "
           "contact stiffness (lower loading.p0 or delta_sigma, or integration.dt_fraction)",
           phase, d.input_id(a), d.input_id(b), d.r[a], d.r[b], overlap, rmin, step, p.fn);
    }
  }
  if (scan) record_clearance(w, clear, moved2);
  if (limits.kinetic_max > 0.0) {
    const double ke = w.kinetic_energy();
    if (!(ke <= limits.kinetic_max)) {
      std::size_t worst = 0;
      double e_worst = -1.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const double e = 0.5 * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]) / d.inv_m[i] + 0.5 * d.w[i] * d.w[i] / d.inv_I[i];
        if (e > e_worst) e_worst = e, worst = i;
      }
      fail("%s: the kinetic energy blew up at step %lld: %g J, above the limit %g J (N P0 R^2); the fastest is disk "
           "%lld (radius %g m) at (%g, %g) m with velocity (%g, %g) m/s and omega %g 1/s; reduce "
           "integration.dt_fraction (dt = %g s)",
           phase, step, ke, limits.kinetic_max, d.input_id(worst), d.r[worst], d.x[worst], d.y[worst], d.vx[worst], d.vy[worst],
           d.w[worst], dt);
    }
  }
}

DeepPair deepest_overlap(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r) {
  // Sweep in x: only pairs closer in x than the sum of radii can overlap.
  std::vector<int> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  const double rmax = r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
  DeepPair best;
  for (std::size_t a = 0; a < order.size(); ++a) {
    const int i = order[a];
    for (std::size_t b = a + 1; b < order.size() && x[order[b]] - x[i] < r[i] + rmax; ++b) {
      const int j = order[b];
      const double overlap = r[i] + r[j] - std::hypot(x[i] - x[j], y[i] - y[j]);
      if (overlap > std::min(r[i], r[j]) && overlap > best.overlap) {
        best.i = std::min(i, j);
        best.j = std::max(i, j);
        best.overlap = overlap;
      }
    }
  }
  return best;
}

}  // namespace ratchet
