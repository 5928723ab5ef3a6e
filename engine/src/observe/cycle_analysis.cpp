#include "observe/cycle_analysis.h"

#include "ratchet/steady_window.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ratchet {
namespace {

// Least squares slope of y = b u through the origin.
double fit_through_origin(const std::vector<double>& u, const std::vector<double>& y) {
  double su = 0.0, suy = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    su += u[k] * u[k];
    suy += u[k] * y[k];
  }
  return su > 0.0 ? suy / su : 0.0;
}

struct Line {
  double slope = 0.0, slope_error = 0.0;
};

Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  Line l;
  if (x.size() < 2) return l;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  l.slope = sxy / sxx;
  if (x.size() > 2) {
    double ss = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double e = y[k] - my - l.slope * (x[k] - mx);
      ss += e * e;
    }
    l.slope_error = std::sqrt(ss / (n - 2) / sxx);
  }
  return l;
}

}  // namespace

void analyse_cycle(const CycleInput& in, CycleRecord& rec) {
  const auto& s = in.samples;
  rec.eps1 = in.eps1_end;
  rec.eps2 = in.eps2_end;
  rec.gamma_p = in.eps2_end - in.eps1_end;
  rec.rate = rec.gamma_p - in.gamma0;
  rec.eps1_r = in.eps1_peak - in.eps1_end;
  rec.eps2_r = in.eps2_peak - in.eps2_end;
  rec.gamma_r = rec.eps2_r - rec.eps1_r;
  rec.m_r = rec.gamma_r != 0.0 ? in.delta_sigma / rec.gamma_r : 0.0;
  rec.zeta = rec.eps2_r != 0.0 ? -rec.eps1_r / rec.eps2_r : 0.0;

  rec.a_h = 0.0;
  double sl_sum = 0.0, sl_peak = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    rec.a_h += 0.5 * (s[k].q + s[k + 1].q) * (s[k + 1].gamma - s[k].gamma);
    sl_sum += s[k + 1].sliding;
    sl_peak = std::max(sl_peak, s[k + 1].sliding);
  }
  rec.sliding_mean = s.size() > 1 ? sl_sum / static_cast<double>(s.size() - 1) : 0.0;
  rec.sliding_peak = sl_peak;

  // Scaled loop variables and the branch fits of docs/model.md §8.4:
  // gamma*_L - q*/M_R = +B_L ((ds/2)^2 - q*^2), gamma*_U - q*/M_R = -B_U (...).
  const double half = 0.5 * in.delta_sigma;
  const std::size_t mid = (s.size() - 1) / 2;
  std::vector<double> uL, yL, uU, yU;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double qs = half - s[k].q;
    const double gs = in.gamma0 + 0.5 * rec.gamma_r - s[k].gamma;
    const double u = half * half - qs * qs;
    const double y = gs - (rec.m_r != 0.0 ? qs / rec.m_r : 0.0);
    if (k <= mid) uL.push_back(u), yL.push_back(y);
    if (k >= mid) uU.push_back(u), yU.push_back(y);
  }
  rec.b_l = fit_through_origin(uL, yL);
  rec.b_u = -fit_through_origin(uU, yU);
}

Regime classify(const std::vector<CycleRecord>& cycles, const AnalysisParams& params) {
  Regime r;
  const std::size_t n = cycles.size();
  double gmax = 0.0;
  for (const auto& c : cycles) gmax = std::max(gmax, std::fabs(c.gamma_p));
  if (gmax > params.collapse_strain) {
    r.name = "collapse";
    r.reason = "permanent strain exceeded analysis.collapse_strain";
  }
  // The window past the post-compaction transient (ratchet/steady_window.h):
  // the second half, or found from the data.
  const SteadyWindow win = find_window(cycles, params.window);
  const std::size_t first = win.first;
  r.window_first = win.first_cycle;
  r.window_last = win.last_cycle;
  r.window_steady = win.steady;
  r.window_note = win.note;
  const std::string over = params.window == WindowRule::second_half
                               ? "over the second half"
                               : "over the window of cycles " + std::to_string(win.first_cycle) + "-" +
                                     std::to_string(win.last_cycle);
  if (n < 4) {
    if (r.name != "collapse") r.reason = "fewer than 4 cycles";
    return r;
  }

  std::vector<double> N, g;
  double gr = 0.0;
  for (std::size_t k = first; k < n; ++k) {
    N.push_back(cycles[k].cycle);
    g.push_back(cycles[k].gamma_p);
    gr += cycles[k].gamma_r;
  }
  const Line l = fit_line(N, g);
  r.rate = l.slope;
  r.rate_error = l.slope_error;
  r.gamma_r = gr / static_cast<double>(n - first);
  if (r.name == "collapse") return r;
  // Accelerating. The paper's incremental collapse (docs/model.md §8.8, at high
  // delta_sigma) is strain accumulating at a high rate until the structure
  // fails: strain without bound, which collapse_strain catches once gamma_P is
  // large. A per-cycle strain that keeps growing is our earlier sign of it (not
  // the paper's definition). The ratcheting runs of 1000
  // disks drift with rearrangement jumps (one cycle with many times the drift,
  // docs/reproduction.md), and the old test, last quarter's rate > 2x the
  // quarter before, called a drift with one such jump collapse. So the test
  // asks two things of the per-cycle increments d_N = gamma_P(N) - gamma_P(N-1)
  // over the second half (m of them), oriented by the sign of their sum:
  //  - a trend: their least-squares slope against N exceeds accel_sigmas
  //    standard errors. On a constant drift one jump, of any size at any
  //    cycle, gives t^2 = (m-2) R^2 / (1-R^2) with R^2 <= 3/(m+1) (the jump at
  //    the last cycle), i.e. at most sqrt(3) = 1.73 standard errors, whatever
  //    m; two jumps of any sizes give at most 2.90 with m >= 8 (3.0 with
  //    m = 7, 3.46 with m = 5: found by scanning positions and sizes). With
  //    m >= 8 the default 3 keeps one or two jumps out; Gaussian noise on the
  //    drift passes it in ~0.5 % of 30-cycle runs (Student t, 13 degrees of
  //    freedom), and both tests in 3 of 1000 noisy synthetic runs (tests).
  //  - a size: the median increment of the window's last third exceeds
  //    accel_ratio times that of its first third, and 10x the shakedown rate
  //    (so that a shakedown run's dwindling strain never counts). Medians, so
  //    that in a 30-cycle run (thirds of 5) two jumps in a third do not make
  //    its rate.
  // A sustained step of the rate to accel_ratio x within the window passes
  // both; over half a run it cannot be told from growth. A rate growing
  // linearly (gamma_P ~ N^2) does not: over cycles n/2..n it grows < 2x.
  // With fewer than 8 increments (runs of fewer than 15 cycles) only
  // collapse_strain can say collapse.
  constexpr std::size_t kMinIncrements = 8;
  const std::size_t m = n - first;
  const bool testable = m >= kMinIncrements;
  if (testable) {
    std::vector<double> d;
    for (std::size_t k = first; k < n; ++k) d.push_back(cycles[k].gamma_p - cycles[k - 1].gamma_p);
    const double sign = cycles[n - 1].gamma_p >= cycles[first - 1].gamma_p ? 1.0 : -1.0;
    for (double& v : d) v *= sign;
    const Line trend = fit_line(N, d);
    const double sigmas = trend.slope_error > 0.0 ? trend.slope / trend.slope_error
                          : trend.slope > 0.0     ? INFINITY
                                                  : 0.0;
    const std::size_t third = m / 3;
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const std::size_t h = v.size() / 2;
      return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
    };
    const double early = median(std::vector<double>(d.begin(), d.begin() + third));
    const double late = median(std::vector<double>(d.end() - third, d.end()));
    if (sigmas > params.accel_sigmas && late > params.accel_ratio * std::max(early, 0.0) &&
        late > params.shakedown_ratio * std::fabs(r.gamma_r) * 10.0) {
      char why[400];
      std::snprintf(why, sizeof why,
                    "the strain rate is accelerating: %s the per-cycle increments of gamma_P "
                    "rise by %.3g standard errors (> analysis.accel_sigmas) and the median of the last third is "
                    "%.3g, the first third's %.3g (ratio > analysis.accel_ratio)",
                    over.c_str(), sigmas, late * sign, early * sign);
      r.name = "collapse";
      r.reason = why;
      return r;
    }
  }
  if (std::fabs(r.rate) < params.shakedown_ratio * std::fabs(r.gamma_r)) {
    r.name = "shakedown";
    r.reason = "|d gamma_P/dN| < analysis.shakedown_ratio * gamma_R " + over;
  } else if (r.rate < 0.0) {
    // Ratcheting is strain accumulating in the direction of the load: gamma
    // grows under the vertical load. A permanent strain that falls cycle
    // after cycle is the sample giving back strain (relaxing from its
    // preparation, or an anisotropy left by it), not ratcheting.
    r.name = "relaxing";
    r.reason = "gamma_P falls " + over + " (d gamma_P/dN < 0, beyond the shakedown bound): the sample "
               "gives strain back against the load, it does not ratchet";
  } else {
    r.name = "ratcheting";
    r.reason = testable ? "steady permanent strain per cycle " + over
                        : "steady permanent strain per cycle " + over + " (fewer than 8 cycles in it: "
                          "not tested for an accelerating rate)";
  }
  return r;
}

}  // namespace ratchet
