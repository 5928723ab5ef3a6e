// t_s, omega_max, the bound, dt and the steps per cycle.
#include "time_scales.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "generation.h"
#include "integrators.h"

namespace ratchet {

double mean_mass(const std::vector<double>& r, double density) {
  double s = 0.0;
  for (double v : r) s += density * M_PI * v * v;
  return s / static_cast<double>(r.size());
}

long long check_period(const TimeScales& t) {
  return std::max(1LL, static_cast<long long>(std::llround(t.t_s / t.dt)));
}

TimeScales scales_for(const Scene& sc, const std::vector<double>& radii) {
  TimeScales t;
  const double kn = sc.contact.k_n, kt = sc.contact.k_n * sc.contact.kt_over_kn;
  t.t_s = std::sqrt(mean_mass(radii, sc.particles.density) / kn);
  const double rmin = *std::min_element(radii.begin(), radii.end());
  const double m_min = sc.particles.density * M_PI * rmin * rmin;
  // Two smallest disks: normal mode with k_eff = k_n chord / L_c <= k_n and
  // m_eff = m/2; tangential mode through the rims, 1/m_eff = 2/m + 2 R^2/I = 6/m.
  const double w_n = std::sqrt(2.0 * kn / m_min);
  const double w_t = (sc.contact.mu > 0 || sc.contact.mu_wall > 0) ? std::sqrt(6.0 * kt / m_min) : 0.0;
  t.omega_max = std::max(w_n, w_t);
  t.dt_bound = TimeIntegrator::stability_limit(sc.integration.integrator) / t.omega_max;
  double dt = sc.integration.dt > 0.0 ? sc.integration.dt : sc.integration.dt_fraction * t.dt_bound;
  if (dt > t.dt_bound * (1.0 + 1e-12)) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "integration.dt = %.6g s exceeds the stability bound %.6g s of %s for this scene "
                  "(%.4g / omega_max, omega_max = %.6g 1/s from the smallest disk); use dt <= %.6g s or "
                  "integration.dt_fraction <= 1",
                  dt, t.dt_bound, to_string(sc.integration.integrator),
                  TimeIntegrator::stability_limit(sc.integration.integrator), t.omega_max, t.dt_bound);
    throw std::invalid_argument(msg);
  }
  // Whole steps per cycle, a multiple of everything sampled within it.
  const long long a = sc.analysis.samples_per_cycle, b = sc.output.series_per_cycle;
  const long long unit = std::lcm(std::lcm(a, b), 2LL);
  const double period = sc.loading.t0 * t.t_s;
  const double units = std::ceil(period / dt / static_cast<double>(unit));
  // Radii of wildly different sizes (a packing file or checkpoint may hold
  // any) make t_s, from the mean mass, huge against the smallest disk's step:
  // refuse before the count overflows (found by fuzz_checkpoint under UBSan).
  if (!(units * static_cast<double>(unit) <= 1e12)) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "one loading cycle (t0 = %g t_s = %.6g s) would take %.3g steps of dt = %.6g s: the smallest disk "
                  "(radius %.6g m) is far too small against the mean one; check the radii of the packing",
                  sc.loading.t0, period, units * static_cast<double>(unit), dt, rmin);
    throw std::invalid_argument(msg);
  }
  t.steps_per_cycle = static_cast<long long>(units) * unit;
  t.dt = period / static_cast<double>(t.steps_per_cycle);
  return t;
}

TimeScales Simulation::time_scales(const Scene& scene) {
  return scales_for(scene, initial_packing(scene.particles).r);
}

}  // namespace ratchet
