// The independent reference for a head-on impact of two equal disks: RK4 on
//   delta'' = -k_n A(delta) / (L_c m_eff) - gamma_n delta'
// from first touch (delta = 0, delta' = 2 v0) until delta returns to 0, the
// crossing refined linearly (its error is O(h^2)). Used by the two-disk test
// and by the work-precision study (bench/accuracy.cpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "contact_law.h"

namespace ratchet::test {

struct ImpactRk4 {
  double restitution = NAN, duration = NAN, peak = NAN;  // duration in s, peak overlap in m; NaN: never released
};

inline ImpactRk4 impact_rk4(double R, double k_n, double m_eff, double v0, double gamma_n, double h, double t_max) {
  const double L = 2 * R;
  auto acc = [&](double d, double v) { return -k_n * lens_area(R, R, L - d) / (L * m_eff) - gamma_n * v; };
  double d = 0.0, v = 2 * v0, t = 0.0, peak = 0.0;
  while (t < t_max) {
    const double k1d = v, k1v = acc(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = acc(d + h * k3d, v + h * k3v);
    const double dn = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d), vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (dn <= 0.0 && t > 0) {
      const double f = d / (d - dn);
      return {-(v + f * (vn - v)) / (2 * v0), t + f * h, peak};
    }
    d = dn, v = vn, t += h;
    peak = std::max(peak, d);
  }
  return {};
}

}  // namespace ratchet::test
