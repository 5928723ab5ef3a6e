#include "status.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ratchet::viewer {

std::vector<std::string> run_warnings(const std::vector<SeriesSample>& s, const StatusInputs& in,
                                      const StatusThresholds& th) {
  std::vector<std::string> out;
  char b[200];
  if (in.dt_bound > 0 && in.dt > th.dt_fraction * in.dt_bound) {
    std::snprintf(b, sizeof b, "dt is %.2f of its stability bound: lower integration.dt_fraction", in.dt / in.dt_bound);
    out.emplace_back(b);
  }
  const std::size_t n = s.size(), m = static_cast<std::size_t>(std::max(in.samples_per_cycle, 2));
  if (in.p0 > 0 && n >= m / 2) {
    const std::size_t first = n > m ? n - m : 0;
    for (int axis = 0; axis < 2; ++axis) {
      double sum = 0;
      for (std::size_t k = first; k < n; ++k) {
        const double e = axis == 0 ? s[k].sigma1_wall - s[k].sigma1 : s[k].sigma2_wall - s[k].sigma2;
        sum += e * e;
      }
      const double rms = std::sqrt(sum / static_cast<double>(n - first)) / in.p0;
      if (rms > th.wall_rms) {
        std::snprintf(b, sizeof b,
                      "wall %d misses its stress by %.1f %% of P0 (rms, last cycle): ringing? raise walls.mass_rows or "
                      "walls.damping_ratio",
                      axis + 1, 100 * rms);
        out.emplace_back(b);
      }
    }
  }
  if (n > m) {
    const double now = s[n - 1].kinetic, before = s[n - 1 - m].kinetic;
    if (before > 0 && now > th.kinetic_growth * before) {
      std::snprintf(b, sizeof b, "kinetic energy x%.3g in one cycle: an instability, or the packing collapsing",
                    now / before);
      out.emplace_back(b);
    }
  }
  return out;
}

}  // namespace ratchet::viewer
