// The lens area against an independent computation (2D quadrature of the
// indicator of the intersection), and the geometric edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact_law.h"

using namespace ratchet;

namespace {
// Area of the intersection by integrating the chord length of disk j inside
// disk i along x: independent of the segment formula. Adaptive Simpson.
double chord_in_both(double ri, double rj, double d, double x) {
  // Disk i centred at 0, disk j at (d, 0): both are symmetric in y.
  const double hi2 = ri * ri - x * x, hj2 = rj * rj - (x - d) * (x - d);
  if (hi2 <= 0 || hj2 <= 0) return 0.0;
  return 2.0 * std::min(std::sqrt(hi2), std::sqrt(hj2));
}
// Each piece [u, v] has square-root endpoints: x = (u+v)/2 - (v-u)/2 cos(theta)
// makes the integrand smooth, and composite Simpson in theta converges fast.
double piece(double ri, double rj, double d, double u, double v) {
  const int n = 4000;
  const double h = M_PI / n;
  double s = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double th = k * h;
    const double x = 0.5 * (u + v) - 0.5 * (v - u) * std::cos(th);
    const double f = chord_in_both(ri, rj, d, x) * 0.5 * (v - u) * std::sin(th);
    s += f * (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0));
  }
  return s * h / 3.0;
}
double quadrature_area(double ri, double rj, double d) {
  const double a = std::max(-ri, d - rj), b = std::min(ri, d + rj);
  if (b <= a) return 0.0;
  // Split at the radical line where min() switches circles (a kink).
  const double xr = std::clamp((d * d + ri * ri - rj * rj) / (2 * d), a, b);
  return piece(ri, rj, d, a, xr) + piece(ri, rj, d, xr, b);
}
}  // namespace

TEST(LensArea, MatchesQuadratureOverRandomGeometries) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ur(0.005, 0.015), uf(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    const double ri = ur(rng), rj = ur(rng);
    // Overlap depths from touching to nearly concentric.
    const double lo = std::fabs(ri - rj), hi = ri + rj;
    const double d = lo + (hi - lo) * std::pow(uf(rng), 0.3);
    const double exact = lens_area(ri, rj, d), quad = quadrature_area(ri, rj, d);
    // The quadrature converges to ~1e-12 relative; the formula must match it.
    EXPECT_NEAR(exact, quad, 1e-10 * quad + 1e-20) << "ri=" << ri << " rj=" << rj << " d=" << d;
  }
}

TEST(LensArea, SmallOverlapSeriesLimit) {
  // For tiny overlaps delta the lens is two parabolic segments:
  // A = (4/3) sqrt(2 R_eff) delta^{3/2} (1 + O(delta/R)), R_eff = ri rj / (ri + rj).
  const double ri = 0.01, rj = 0.007;
  for (double nominal : {1e-12, 1e-10, 1e-8, 1e-6}) {
    const double d = ri + rj - nominal;
    const double delta = (ri + rj) - d;  // exact (Sterbenz): the overlap the formula sees
    const double reff = ri * rj / (ri + rj);
    const double approx = 4.0 / 3.0 * std::sqrt(2 * reff) * std::pow(delta, 1.5);
    EXPECT_NEAR(lens_area(ri, rj, d) / approx, 1.0, 2.0 * delta / reff + 1e-12) << delta;
  }
}

TEST(LensArea, SegmentSeriesMatchesTheAngleFormulaWhereItIsUsed) {
  // The series branch (u = h/R < 0.15) against R^2 (x - sin x)/2 with
  // x = 2 atan2(h, a) in long double (whose own cancellation limits it to
  // u >= 0.01 at this tolerance) ...
  const double R = 0.01;
  for (double u : {0.01, 0.05, 0.1, 0.14, 0.1499999}) {
    const double h = u * R, a = std::sqrt(R * R - h * h);
    const long double x = 2.0L * std::atan2((long double)h, (long double)a);
    const long double ref = (long double)R * R * 0.5L * (x - std::sin(x));
    EXPECT_NEAR(segment(R, h, a) / (double)ref, 1.0, 4e-15) << u;
  }
  // ... and, for tiny u, against its two leading terms (the rest is 1.6 u^4 / 10 of them).
  for (double u : {1e-6, 1e-5}) {
    const double h = u * R;
    EXPECT_NEAR(segment(R, h, std::sqrt(R * R - h * h)) / (R * R * (2.0 / 3 * u * u * u + u * u * u * u * u / 5)), 1.0,
                1e-15);
  }
  // Continuity across the switch.
  const double h1 = 0.15 * R * (1 - 1e-12), h2 = 0.15 * R * (1 + 1e-12);
  EXPECT_NEAR(segment(R, h1, std::sqrt(R * R - h1 * h1)) / segment(R, h2, std::sqrt(R * R - h2 * h2)), 1.0, 1e-10);
}

TEST(LensArea, EdgeCasesAreFiniteAndExact) {
  const double ri = 0.01, rj = 0.006;
  EXPECT_EQ(lens_area(ri, rj, ri + rj), 0.0);                        // touching
  EXPECT_EQ(lens_area(ri, rj, ri + rj + 1e-9), 0.0);                 // apart
  EXPECT_DOUBLE_EQ(lens_area(ri, rj, ri - rj), M_PI * rj * rj);      // internally tangent
  EXPECT_DOUBLE_EQ(lens_area(ri, rj, 0.5 * (ri - rj)), M_PI * rj * rj);  // inside
  EXPECT_DOUBLE_EQ(lens_area(ri, rj, 0.0), M_PI * rj * rj);          // concentric
  EXPECT_DOUBLE_EQ(lens_area(ri, ri, 0.0), M_PI * ri * ri);          // equal and concentric
  // Continuous at the inside transition and at half overlap of equal disks.
  EXPECT_NEAR(lens_area(ri, rj, ri - rj + 1e-12), M_PI * rj * rj, 1e-9 * M_PI * rj * rj);
  EXPECT_NEAR(lens_area(ri, ri, ri), 2 * ri * ri * (M_PI / 3 - std::sqrt(3.0) / 4), 1e-18);
  for (double d : {0.0, 1e-300, 1e-20, 1e-9, ri - rj, ri, ri + rj - 1e-15}) {
    const Lens g = lens(ri, rj, d);
    EXPECT_TRUE(std::isfinite(g.area) && std::isfinite(g.a_i) && std::isfinite(g.a_j)) << d;
  }
  // Branch lengths of the classic law add up to the centre distance.
  const Lens g = lens(ri, rj, 0.014);
  EXPECT_NEAR(g.a_i + g.a_j, 0.014, 1e-18);
  EXPECT_GT(g.a_i, g.a_j);  // the chord is nearer the smaller disk's centre
}

TEST(LensArea, ElasticEnergyIsTheIntegralOfTheForce) {
  // dU/dd = -k_n A(d) / L_c: a centred difference of the quadrature energy.
  const double ri = 0.01, rj = 0.008, kn = 2e6;
  for (double d : {0.0179, 0.017, 0.012, 0.0015}) {
    const double h = 1e-7;
    const double dU = (normal_elastic_energy(ri, rj, d + h, kn) - normal_elastic_energy(ri, rj, d - h, kn)) / (2 * h);
    const double f = kn * lens_area(ri, rj, d) / (ri + rj);
    EXPECT_NEAR(-dU / f, 1.0, 1e-6) << d;
  }
  EXPECT_EQ(normal_elastic_energy(ri, rj, ri + rj, kn), 0.0);
}

// The segment series of contact_law.h over both of its ranges (u < 0.15 with
// 10 terms, u < 0.4 with 19) against the same series summed to 40 terms in
// long double, which is in turn checked against the angle formula in long
// double where that formula's cancellation is mild (u >= 0.2).
TEST(LensArea, SegmentSeriesIsExactToRoundOffOverBothRanges) {
  auto reference = [](long double u) {
    long double c = 2.0L / 3.0L, sum = 0.0L, p = 1.0L;
    for (int k = 0; k < 40; ++k) {
      sum += c * p;
      p *= u * u;
      c *= (2.0L * k + 1.0L) * (2.0L * k + 3.0L) / ((2.0L * k + 2.0L) * (2.0L * k + 5.0L));  // c_{k+1}/c_k
    }
    return u * u * u * sum;
  };
  for (long double u : {0.2L, 0.3L, 0.39L}) {
    const long double angle = std::asin(u) - u * std::sqrt(1.0L - u * u);
    EXPECT_NEAR((double)(reference(u) / angle), 1.0, 1e-17) << (double)u;
  }
  const double R = 0.013;
  double worst = 0.0;
  for (int s = 1; s < 4000; ++s) {
    const double u = 0.4 * s / 4000.0;
    const double h = u * R, a = std::sqrt(R * R - h * h);
    const long double want = (long double)R * R * reference((long double)h / R);
    worst = std::max(worst, std::fabs((double)(segment(R, h, a) / want - 1.0L)));
  }
  // Round-off, not truncation: u = h / R is rounded (half an ulp), u^3 triples
  // that, and four products and the sum add theirs: ~4 ulps (the 10-term
  // Horner form this replaced measured 5.1e-16 here).
  EXPECT_LT(worst, 1e-15);
  // Continuity where the series hands over to the angle formula.
  const double h1 = 0.4 * R * (1 - 1e-12), h2 = 0.4 * R * (1 + 1e-12);
  EXPECT_NEAR(segment(R, h1, std::sqrt(R * R - h1 * h1)) / segment(R, h2, std::sqrt(R * R - h2 * h2)), 1.0, 1e-10);
}
