#include "contact_law.h"

namespace ratchet {

double normal_elastic_energy(double ri, double rj, double d, double k_n) {
  const double rs = ri + rj;
  if (d >= rs) return 0.0;
  // A(s) ~ (rs - s)^{3/2} near touching, so with s = rs - u^2 the integrand
  // 2 u A(rs - u^2) is smooth in u on [0, sqrt(rs - d)].
  static const double xg[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                               0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double wg[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                               0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double umax = std::sqrt(rs - d);
  // Split at the inside/outside kink (A is constant once one disk is inside).
  const double d_in = std::fabs(ri - rj);
  double total = 0.0;
  auto integrate = [&](double u0, double u1) {
    const double c = 0.5 * (u1 - u0), m = 0.5 * (u1 + u0);
    double s = 0.0;
    for (int k = 0; k < 8; ++k) {
      const double u = m + c * xg[k];
      s += wg[k] * 2.0 * u * lens_area(ri, rj, rs - u * u);
    }
    return s * c;
  };
  if (d < d_in) {
    const double uk = std::sqrt(rs - d_in);
    total = integrate(0.0, uk);
    total += (d_in - d) * lens_area(ri, rj, d_in);
  } else {
    // Two panels: the integrand's curvature is concentrated near touching.
    total = integrate(0.0, 0.5 * umax) + integrate(0.5 * umax, umax);
  }
  return k_n * total / rs;
}

}  // namespace ratchet
