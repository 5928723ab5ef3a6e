// Two-disk head-on collisions against an independent high-precision
// integration of the same equation of motion, and energy conservation.
#include <gtest/gtest.h>

#include <cmath>

#include "impact_rk4.h"
#include "world_fixture.h"

using namespace ratchet;
using namespace ratchet::testing;

namespace {

constexpr double kR = 0.01, kV = 0.05, kDensity = 25.0, kKn = 2e6;

double meff() { return 0.5 * kDensity * M_PI * kR * kR; }
// Scale of the contact: the Hertz-like time for the area law at this speed.
double contact_time_scale() { return std::sqrt(meff() / kKn); }

struct Impact {
  double restitution, duration, peak_overlap, energy_ratio;
};

// Reference: RK4 with a tiny step (tests/impact_rk4.h).
Impact reference(double gamma_n) {
  const ratchet::test::ImpactRk4 k = ratchet::test::impact_rk4(kR, kKn, meff(), kV, gamma_n, contact_time_scale() * 2e-4,
                                                               1000 * contact_time_scale());
  return {k.restitution, k.duration, k.peak, 0.0};  // NaN when never released: fails the caller's checks
}

Impact simulate(Integrator kind, double dt_over_scale, double gamma_n) {
  const double gap = 1e-4;
  World w = make_world({{0.05 - kR - gap, 0.05, kR, kV, 0}, {0.05 + kR + gap, 0.05, kR, -kV, 0}}, 0.1, 0.1, kDensity);
  w.law.gamma_n = gamma_n;
  const double dt = dt_over_scale * contact_time_scale();
  w.start(kind, dt);
  const double e0 = w.kinetic_energy();
  double t_on = -1, t_off = -1, peak = 0, prev_gap = 2 * gap;
  for (int s = 0; s < 2000000 && t_off < 0; ++s) {
    w.step();
    const double g = (w.disks.x[1] - w.disks.x[0]) - 2 * kR;  // surface gap
    if (g < 0 && t_on < 0) t_on = w.clock.time - w.clock.dt * g / (g - prev_gap);
    if (g >= 0 && t_on >= 0) t_off = w.clock.time - w.clock.dt * g / (g - prev_gap);
    peak = std::max(peak, -g);
    prev_gap = g;
  }
  // Restitution from the separation speed after the contact.
  const double vrel = w.disks.vx[1] - w.disks.vx[0];
  return {vrel / (2 * kV), t_off - t_on, peak, w.kinetic_energy() / e0};
}

}  // namespace

TEST(TwoDisks, UndampedImpactConservesEnergy) {
  // A step of 1/50 of the contact scale resolves the contact with ~300 steps.
  // Verlet's energy error is O((omega dt)^2) while in contact and returns
  // close to zero after it; Gear-5 (c0 = 3/16) is not symplectic but of high
  // order. Bound: 1e-4 of the kinetic energy for both, far below any
  // physical damping used in the scenes (restitution ~0.99).
  for (Integrator kind : {Integrator::verlet, Integrator::gear5}) {
    const Impact s = simulate(kind, 0.02, 0.0);
    EXPECT_NEAR(s.energy_ratio, 1.0, 1e-4) << to_string(kind);
    EXPECT_NEAR(s.restitution, 1.0, 1e-4) << to_string(kind);
  }
}

TEST(TwoDisks, DampedImpactMatchesIndependentIntegration) {
  const double gamma_n = 0.05 / contact_time_scale();  // restitution ~0.6
  const Impact ref = reference(gamma_n);
  ASSERT_GT(ref.restitution, 0.3);
  ASSERT_LT(ref.restitution, 0.8);
  for (Integrator kind : {Integrator::verlet, Integrator::gear5}) {
    const Impact s = simulate(kind, 0.005, gamma_n);
    // dt = 0.005 of the scale; the contact lasts ~10 scales: 2000 steps. The
    // schemes' errors at contact onset/release are O(dt): 0.5 % is 10x that.
    EXPECT_NEAR(s.restitution / ref.restitution, 1.0, 5e-3) << to_string(kind);
    EXPECT_NEAR(s.duration / ref.duration, 1.0, 5e-3) << to_string(kind);
    EXPECT_NEAR(s.peak_overlap / ref.peak_overlap, 1.0, 5e-3) << to_string(kind);
  }
}
