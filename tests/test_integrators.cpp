// Convergence order of Gear-5 and velocity Verlet on a smooth problem: a disk
// squeezed between the fixed bottom wall and the massive, loaded top wall
// (two linear springs k_n, no damping: a smooth two-mode oscillator while
// both contacts stay closed).
#include <gtest/gtest.h>

#include <cmath>

#include "world_fixture.h"

using namespace ratchet;
using namespace ratchet::testing;

namespace {

constexpr double kR = 0.01, kDelta = 2e-5;

// State at a fixed time T for step dt (T a whole number of steps).
std::pair<double, double> run(Integrator kind, double omega_dt, int periods) {
  World w = make_world({{0.05, kR - 0.7 * kDelta, kR}}, 0.1, 2 * kR - 2 * kDelta);
  const double m = 1.0 / w.disks.inv_m[0];
  w.walls.mass[1] = 10 * m;
  w.walls.sigma[1] = w.law.k_n * kDelta / w.walls.L[0];  // equilibrium load
  const double omega = std::sqrt(2 * w.law.k_n / m);
  const double period = 2 * M_PI / omega;
  const long long steps = std::llround(periods * period * omega / (2 * M_PI) * (2 * M_PI) / omega_dt);
  w.start(kind, periods * period / static_cast<double>(steps));
  for (long long s = 0; s < steps; ++s) w.step();
  return {w.disks.y[0], w.walls.L[1]};
}

double order(Integrator kind, double coarse) {
  const auto ref = run(kind, coarse / 64, 5);
  auto err = [&](double h) {
    const auto s = run(kind, h, 5);
    return std::hypot(s.first - ref.first, s.second - ref.second);
  };
  const double e1 = err(coarse), e2 = err(coarse / 2), e3 = err(coarse / 4);
  // Two slopes must agree: we are in the asymptotic range.
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  EXPECT_NEAR(p1, p2, 0.35) << "errors " << e1 << " " << e2 << " " << e3;
  return p2;
}

}  // namespace

TEST(Integrators, VerletIsSecondOrder) {
  const double p = order(Integrator::verlet, 0.2);
  EXPECT_NEAR(p, 2.0, 0.1);
}

TEST(Integrators, Gear5ConvergesAtHighOrder) {
  // Allen & Tildesley's six-value Gear corrector for second-order equations is
  // formally of high order; measured here on the same problem.
  const double p = order(Integrator::gear5, 0.2);
  RecordProperty("gear5_order", std::to_string(p));
  std::printf("measured Gear-5 order: %.2f\n", p);
  EXPECT_GT(p, 3.5);
}

TEST(Integrators, StabilityLimitsAreWhatTheAmplificationMatrixSays) {
  // Undamped oscillator below and above the limit: the amplitude over the
  // last 2000 of 40000 steps against the first 2000. Verlet's limit is sharp
  // (1.05 of it explodes). Gear-5's is soft: above omega dt = 0.313 the
  // spectral radius exceeds 1 only by 4e-6 per step at 0.36 and 9e-4 at 0.6
  // (scripts/gear_stability.py), so the test goes to 2x the limit, where the
  // spurious mode grows by e^35 within the run.
  for (Integrator kind : {Integrator::verlet, Integrator::gear5}) {
    const double lim = TimeIntegrator::stability_limit(kind);
    for (double f : {0.95, kind == Integrator::verlet ? 1.05 : 2.0}) {
      World w = make_world({{0.05, kR - 0.7 * kDelta, kR}}, 0.1, 2 * kR - 2 * kDelta);
      w.walls.mass[1] = 1e30;  // a fixed top wall: the disk is one mode of omega^2 = 2 k_n / m
      const double m = 1.0 / w.disks.inv_m[0];
      const double omega = std::sqrt(2 * w.law.k_n / m);
      w.start(kind, f * lim / omega);
      double early = 0.0, late = 0.0;
      const int n = 40000;
      for (int s = 0; s < n; ++s) {
        w.step();
        const double a = std::fabs(w.disks.y[0] - (kR - kDelta));
        if (s < 2000) early = std::max(early, a);
        if (s >= n - 2000) late = std::max(late, a);
        if (!(a < 1.0)) {
          late = INFINITY;
          break;
        }
      }
      if (f < 1) EXPECT_LT(late / early, 1.001) << to_string(kind) << " at " << f << " of the limit";
      else EXPECT_GT(late / early, 1.05) << to_string(kind) << " at " << f << " of the limit";
    }
  }
}
