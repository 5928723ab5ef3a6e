#include "ratchet/steady_window.h"

#include <algorithm>
#include <cmath>

namespace ratchet {

std::size_t mser_truncation(const std::vector<double>& y) {
  const std::size_t n = y.size();
  if (n < 2) return 0;
  // Suffix sums give every MSER(d) in one pass from the end.
  std::size_t best = 0;
  double best_v = INFINITY, s = 0.0, s2 = 0.0;
  std::vector<double> v(n / 2 + 1, INFINITY);
  for (std::size_t k = n; k-- > 0;) {
    s += y[k];
    s2 += y[k] * y[k];
    if (k <= n / 2) {
      const double m = static_cast<double>(n - k);
      const double ss = std::max(0.0, s2 - s * s / m);
      v[k] = ss / (m * m);
    }
  }
  // The earliest minimum: on a stationary series nothing is thrown away.
  for (std::size_t d = 0; d <= n / 2; ++d)
    if (v[d] < best_v * (1.0 - 1e-12)) best_v = v[d], best = d;
  return best;
}

SteadyWindow find_window(const std::vector<CycleRecord>& c, WindowRule rule) {
  SteadyWindow w;
  const std::size_t n = c.size();
  if (n == 0) {
    w.note = "no cycles";
    return w;
  }
  w.last_cycle = c.back().cycle;
  auto finish = [&](std::size_t first) {
    w.first = first;
    w.first_cycle = c[first].cycle;
    return w;
  };
  if (rule == WindowRule::second_half) {
    w.note = "the second half of the cycles (analysis.window = \"second_half\")";
    return finish(n / 2);
  }
  if (n < 4) {
    w.note = "fewer than 4 cycles: the second half, not steady";
    return finish(n / 2);
  }
  std::vector<double> m_r, dis, inc;
  bool has_energy = false;
  for (std::size_t k = 0; k < n; ++k) {
    m_r.push_back(c[k].m_r);
    dis.push_back(c[k].friction + c[k].viscous);
    has_energy = has_energy || dis.back() != 0.0;
    inc.push_back(c[k].rate);
  }
  w.cut_m_r = mser_truncation(m_r);
  w.cut_dissipation = has_energy ? mser_truncation(dis) : 0;
  w.cut_increment = mser_truncation(inc);
  // Never the first cycle: its gamma_P increment is the first loading from
  // the isotropic preparation, a monotonic strain, not a cycle's ratchet.
  const std::size_t first = std::max({w.cut_m_r, w.cut_dissipation, w.cut_increment, std::size_t{1}});
  const std::size_t bound = n / 2;
  w.steady = first < bound;
  const char* by = first == w.cut_m_r ? "M_R" : first == w.cut_dissipation ? "the dissipation per cycle"
                                                                            : "the gamma_P increment";
  if (w.steady)
    w.note = std::string("from the MSER truncation of ") + by + (has_energy ? "" : " (no energy ledger)");
  else
    w.note = std::string(by) + " still drifts over the first half of the run (MSER at its bound): "
             "not steady, run more cycles";
  return finish(first);
}

}  // namespace ratchet
