// What the contact laws of docs/model.md §3-4 share: the lens geometry and
// area of two overlapping disks (§3.1-3.2), the Cundall-Strack spring update
// with its Coulomb truncation (§3.5), and the scene's parameters in SI. The
// laws themselves (normal, classic and objective tangential, wall) are the
// policy types of laws/laws.h. Inline: these run in the innermost loop.
#pragma once

#include <cmath>
#include <cstdint>

#include "ratchet/scene.h"

namespace ratchet {

// Geometry of two overlapping circles at centre distance d. a_i, a_j are the
// signed distances from each centre to the common chord (a_i + a_j = d): the
// classic law's branch lengths. Robust for every geometry: no acos, and the
// only square root is of a product of non-negative factors.
struct Lens {
  double area = 0.0;
  double a_i = 0.0, a_j = 0.0;
  bool inside = false;  // one disk wholly inside the other
};

// (x - sin x) / 2, the area of a circular segment of unit radius with central
// angle x. The series avoids the cancellation of x - sin x for small overlaps
// (relative error < 1e-16 for x < 0.5).
inline double segment_unit(double x) {
  if (x < 0.5) {
    const double x2 = x * x;
    // x^3/12 - x^5/240 + x^7/10080 - x^9/725760 + x^11/79833600 - x^13/12454041600
    return x * x2 *
           (1.0 / 12 + x2 * (-1.0 / 240 + x2 * (1.0 / 10080 + x2 * (-1.0 / 725760 + x2 * (1.0 / 79833600 - x2 / 12454041600.0)))));
  }
  return 0.5 * (x - std::sin(x));
}

// Area of the segment of a circle of radius R cut by a chord of half-length
// h at distance a from the centre (a > 0: the smaller segment), as R^2 f(u)
// with u = h / R and f(u) = asin(u) - u sqrt(1 - u^2), from the series
//   f(u) = u^3 sum_k c_k u^(2k),  c_k = 2 C(2k,k) / (4^k (2k+3)),
// where it is exact to double precision: 10 terms for u < 0.15 (overlaps
// below ~1 % of R, nearly every contact at the paper's pressures; the next
// term is < 2e-17 of the sum) and 19 for u < 0.4 (stiffer packings; < 2e-17
// likewise). Beyond, the angle formula (two atan2 and a sin: ~10x the cost).
// The polynomials are evaluated in Estrin's scheme: a tree of independent
// multiply-adds instead of Horner's chain of dependent ones, which halves
// the latency of this, the force loop's longest dependency chain.
template <class T>
inline T segment_series_10(T y) {  // sum_{k<10} c_k y^k
  const T y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
  const T q0 = 2.0 / 3 + y * (1.0 / 5), q1 = 3.0 / 28 + y * (5.0 / 72), q2 = 35.0 / 704 + y * (63.0 / 1664),
          q3 = 77.0 / 2560 + y * (429.0 / 17408), q4 = 6435.0 / 311296 + y * (12155.0 / 688128);
  return (q0 + y2 * q1) + y4 * (q2 + y2 * q3) + y8 * q4;
}
template <class T>
inline T segment_series_19(T y) {  // sum_{k<19} c_k y^k
  const T y2 = y * y, y4 = y2 * y2, y8 = y4 * y4, y16 = y8 * y8;
  const T q0 = 2.0 / 3 + y * (1.0 / 5), q1 = 3.0 / 28 + y * (5.0 / 72), q2 = 35.0 / 704 + y * (63.0 / 1664),
               q3 = 77.0 / 2560 + y * (429.0 / 17408), q4 = 6435.0 / 311296 + y * (12155.0 / 688128),
               q5 = 46189.0 / 3014656 + y * (88179.0 / 6553600),
               q6 = 676039.0 / 56623104 + y * (1300075.0 / 121634816),
               q7 = 5014575.0 / 520093696 + y * (3231615.0 / 369098752),
               q8 = 60108039.0 / 7516192768 + y * (583401555.0 / 79456894976) + y2 * (756261275.0 / 111669149696);
  const T r0 = q0 + y2 * q1, r1 = q2 + y2 * q3, r2 = q4 + y2 * q5, r3 = q6 + y2 * q7;
  return (r0 + y4 * r1) + y8 * (r2 + y4 * r3) + y16 * q8;
}
inline double segment(double R, double h, double a) {
  const double u = h / R;
  if (a > 0.0 && u < 0.4) {
    const double y = u * u;
    return R * R * u * y * (u < 0.15 ? segment_series_10(y) : segment_series_19(y));
  }
  return R * R * segment_unit(2.0 * std::atan2(h, a));
}

// Two doubles in one SSE2 register (GCC/Clang vector extension): the lens's
// two segments share every step of the series, so they are summed side by
// side, lane by lane the same operations as segment() (bit-identical when
// both take the same range).
typedef double Double2 __attribute__((vector_size(16)));

// Always inlined: it runs once per contact per step, and as a call it
// returns its four fields through memory. inv_ri, inv_rj = 1 / r and inv_2d =
// 1 / (2 d) come from the caller: the force loop keeps 1 / r per disk and has
// 1 / d already, so the lens needs no division (the divider was the loop's
// bottleneck).
[[gnu::always_inline]] inline Lens lens(double ri, double rj, double d, double inv_ri, double inv_rj,
                                        double inv_2d) {
  Lens g;
  const double rs = ri + rj;
  if (d >= rs) return g;
  if (d <= std::fabs(ri - rj)) {
    const double rmin = ri < rj ? ri : rj;
    g.area = M_PI * rmin * rmin;
    g.inside = true;
    // No chord: branch lengths are the radii (the contact point is undefined).
    g.a_i = ri;
    g.a_j = rj;
    return g;
  }
  // Heron: 16 * (triangle area)^2 with sides d, ri, rj; each factor >= 0 here.
  const double p = (rs - d) * (d + ri - rj) * (d - ri + rj) * (d + rs);
  const double h = std::sqrt(p > 0.0 ? p : 0.0) * inv_2d;  // half chord
  g.a_i = (d * d + ri * ri - rj * rj) * inv_2d;
  g.a_j = d - g.a_i;
  if (g.a_i > 0.0 && g.a_j > 0.0) {
    const Double2 R = {ri, rj}, inv_R = {inv_ri, inv_rj};
    const Double2 u = h * inv_R;
    const double umax = u[0] > u[1] ? u[0] : u[1];
    if (umax < 0.4) {
      const Double2 y = u * u;
      // Both in the range of the larger: exact to round-off either way.
      const Double2 seg = R * R * u * y * (umax < 0.15 ? segment_series_10(y) : segment_series_19(y));
      g.area = seg[0] + seg[1];
      return g;
    }
  }
  g.area = segment(ri, h, g.a_i) + segment(rj, h, g.a_j);
  return g;
}

inline Lens lens(double ri, double rj, double d) { return lens(ri, rj, d, 1.0 / ri, 1.0 / rj, 0.5 / d); }
inline double lens_area(double ri, double rj, double d) { return lens(ri, rj, d).area; }

// Elastic energy stored in the normal spring at distance d:
// U(d) = (k_n / L_c) * integral_d^{L_c} A(s) ds. Gauss-Legendre in s = L_c - u^2,
// where the integrand is smooth; used by the energy ledger, never per step.
double normal_elastic_energy(double ri, double rj, double d, double k_n);

// Scene parameters turned into the numbers the kernels use (SI, per second).
struct ContactLaw {
  double k_n = 0.0, k_t = 0.0, mu = 0.0, mu_wall = 0.0;
  double gamma_n = 0.0, gamma_t = 0.0, gamma_b = 0.0;  // 1/s
  TangentialLaw law = TangentialLaw::classic;
  bool friction() const { return mu > 0.0 && k_t > 0.0; }
  bool wall_friction() const { return mu_wall > 0.0 && k_t > 0.0; }
};

// One Cundall-Strack update of the stored elastic tangential displacement xi
// (along t) with the tangential rate vt over dt, truncated so that
// |k_t xi| <= limit. Returns the elastic tangential force -k_t xi on body i.
// slip receives the truncated part (for the frictional dissipation).
inline double tangential_update(double& xi, double vt, double dt, double k_t, double limit, bool& sliding,
                                double& slip) {
  const double trial = xi + vt * dt;
  const double f = -k_t * trial;
  if (std::fabs(f) > limit) {
    const double fs = std::copysign(limit, f);
    xi = -fs / k_t;
    slip = trial - xi;
    sliding = true;
    return fs;
  }
  xi = trial;
  slip = 0.0;
  sliding = false;
  return f;
}

}  // namespace ratchet
