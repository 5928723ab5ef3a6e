#include "observe/cycle_analysis.h"

#include <algorithm>
#include <cmath>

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

  // Scaled loop variables and the branch fits of MODEL.md §6:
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
  if (n < 4) {
    if (r.name != "collapse") r.reason = "fewer than 4 cycles";
    return r;
  }
  // The second half of the run: past the post-compaction transient.
  const std::size_t first = n / 2;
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
  // Accelerating: the last quarter's rate well above the one before it.
  if (n >= 8) {
    const std::size_t q = n / 4;
    const double late = (cycles[n - 1].gamma_p - cycles[n - 1 - q].gamma_p) / static_cast<double>(q);
    const double early = (cycles[n - 1 - q].gamma_p - cycles[n - 1 - 2 * q].gamma_p) / static_cast<double>(q);
    if (late > 2.0 * std::max(early, 0.0) && late > params.shakedown_ratio * std::fabs(r.gamma_r) * 10.0) {
      r.name = "collapse";
      r.reason = "the strain rate is accelerating (last quarter > 2x the quarter before)";
      return r;
    }
  }
  if (std::fabs(r.rate) < params.shakedown_ratio * std::fabs(r.gamma_r)) {
    r.name = "shakedown";
    r.reason = "|d gamma_P/dN| < analysis.shakedown_ratio * gamma_R over the second half";
  } else {
    r.name = "ratcheting";
    r.reason = "steady permanent strain per cycle over the second half";
  }
  return r;
}

}  // namespace ratchet
