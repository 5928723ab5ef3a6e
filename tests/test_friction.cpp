// The tangential law: Coulomb bound, sliding along a wall, and the closed
// contact path that separates the classic and objective variants (docs/model.md §3.4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "world_fixture.h"

using namespace ratchet;
using namespace ratchet::testing;

TEST(Friction, CoulombLimitIsNeverExceeded) {
  // 36 disks squeezed by the loaded walls, with friction and damping.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ur(0.006, 0.012), uv(-0.05, 0.05);
  std::vector<DiskSpec> spec;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) spec.push_back({0.013 + 0.025 * a, 0.013 + 0.025 * b, ur(rng), uv(rng), uv(rng), 0});
  World w = make_world(spec, 0.15, 0.15);
  w.law.mu = 0.3;
  w.law.gamma_n = w.law.gamma_t = 50.0;
  w.law.law = TangentialLaw::classic;
  for (int k = 0; k < 2; ++k) {
    w.walls.mass[k] = 0.05;
    w.walls.sigma[k] = 2000.0;
    w.walls.damping[k] = 20.0;
  }
  w.start(Integrator::verlet, 2e-6);
  long long checked = 0, sliding = 0;
  for (int s = 0; s < 30000; ++s) {
    w.step();
    for (const Pair& p : w.contacts.pairs) {
      if (!p.touching) continue;
      const double dx = w.disks.x[p.i] - w.disks.x[p.j], dy = w.disks.y[p.i] - w.disks.y[p.j];
      const double d = std::sqrt(dx * dx + dy * dy);  // the engine's expression, bit for bit
      // Verlet evaluates forces at the positions it ends the step with, so
      // the bound can be recomputed from them exactly.
      const double fn_e = w.law.k_n * lens_area(w.disks.r[p.i], w.disks.r[p.j], d) / (w.disks.r[p.i] + w.disks.r[p.j]);
      ASSERT_LE(std::fabs(w.law.k_t * p.xi), w.law.mu * fn_e * (1 + 1e-12) + 1e-300) << "pair " << p.i << "-" << p.j;
      ++checked;
      if (p.sliding) ++sliding;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(sliding, 10);  // the test exercised the limit
}

TEST(Friction, DiskSqueezedBetweenWallsSlidesAsCoulombSays) {
  const double r = 0.01, delta = 1e-6, v0 = 1.0, mu = 0.3;  // slides ~3.3 mm, elastic stage ~1 um
  World w = make_world({{0.05, r - delta, r, v0, 0.0, 0.0}}, 0.5, 2 * r - 2 * delta);
  w.law.mu_wall = mu;
  w.walls.sigma[1] = w.law.k_n * delta / w.walls.L[0];  // the top wall is held at its place
  const double m = 1.0 / w.disks.inv_m[0];
  w.start(Integrator::verlet, 1e-6);
  // Both walls rub: deceleration 2 mu k_n delta / m; the torques cancel.
  const double a = 2 * mu * w.law.k_n * delta / m;
  double x_stop = -1.0, t1 = -1, v1 = 0, t2 = -1, v2 = 0;
  for (int s = 0; s < 2000000 && x_stop < 0; ++s) {
    w.step();
    const double v = w.disks.vx[0];
    if (t1 < 0 && w.clock.time > 0.25 * v0 / a) t1 = w.clock.time, v1 = v;
    if (t2 < 0 && w.clock.time > 0.75 * v0 / a) t2 = w.clock.time, v2 = v;
    if (t1 > 0 && t2 < 0) {
      for (const WallContact& c : w.contacts.walls)
        if (c.touching && (c.wall == kBottom || c.wall == kTop)) {
          ASSERT_TRUE(c.sliding);
          EXPECT_NEAR(std::fabs(w.law.k_t * c.xi), mu * w.law.k_n * delta, 1e-3 * mu * w.law.k_n * delta);
        }
    }
    if (v <= 0.0) x_stop = w.disks.x[0] - 0.05;
  }
  EXPECT_NEAR((v1 - v2) / (t2 - t1), a, 1e-3 * a);
  EXPECT_NEAR(w.disks.w[0], 0.0, 1e-9);
  // v0^2 / 2a, plus the elastic stage before sliding (mu k_n delta / k_t, ~1e-3 of it).
  EXPECT_NEAR(x_stop / (v0 * v0 / (2 * a)), 1.0, 3e-3);
}

namespace {
// Drives one contact kinematically: push j toward i, spin both disks by
// alpha, pull j back, spin back. Returns the residual tangential force.
double closed_path_residual(TangentialLaw law, double* expected_classic) {
  const double r = 0.01, d0 = 2 * r - 1e-5, push = 2e-5, alpha = 2e-4;
  World w = make_world({{0.05, 0.05, r}, {0.05 + d0, 0.05, r}}, 0.2, 0.2);
  w.law.mu = 10.0;  // never slides: the path is purely elastic
  w.law.law = law;
  w.clock.dt = 1e-6;
  w.contacts.rebuild(w.disks, w.walls);
  const int n = 1000;
  auto drive = [&](double vxj, double omega) {
    for (int k = 0; k < n; ++k) {
      w.disks.vx[1] = vxj;
      w.disks.w[0] = w.disks.w[1] = omega;
      w.compute_forces();
      w.disks.x[1] += vxj * w.clock.dt;
      w.disks.phi[0] += omega * w.clock.dt;
      w.disks.phi[1] += omega * w.clock.dt;
    }
  };
  const double u = push / (n * w.clock.dt), om = alpha / (n * w.clock.dt);
  drive(-u, 0.0);
  const double d1 = w.disks.x[1] - w.disks.x[0];
  drive(0.0, om);
  drive(+u, 0.0);
  drive(0.0, -om);
  w.disks.vx[1] = 0.0;
  w.disks.w[0] = w.disks.w[1] = 0.0;
  // Classic: xi = -d1 alpha + d0 alpha, since its arms a_i + a_j = d.
  if (expected_classic) *expected_classic = w.law.k_t * (d0 - d1) * alpha;
  return -w.law.k_t * w.contacts.pairs[0].xi;
}
}  // namespace

TEST(Friction, ClosedPathLeavesResidualOnlyForClassic) {
  double expected = 0.0;
  const double classic = closed_path_residual(TangentialLaw::classic, &expected);
  const double objective = closed_path_residual(TangentialLaw::objective, nullptr);
  RecordProperty("classic_residual_N", std::to_string(classic));
  std::printf("closed path residual tangential force: classic %.6e N (expected %.6e), objective %.3e N\n", classic,
              -expected, objective);
  EXPECT_NEAR(classic, -expected, 1e-6 * std::fabs(expected));
  EXPECT_GT(std::fabs(classic), 1e-4);  // k_t * 2e-5 m * 2e-4 = 2.6e-3 N
  EXPECT_LT(std::fabs(objective), 1e-12 * std::fabs(classic) + 1e-15);
}

TEST(Friction, RigidRotationOfAPairStoresNothingInObjective) {
  // Both centres orbit their midpoint at Omega and both disks spin at Omega:
  // frame indifference requires no tangential displacement.
  for (TangentialLaw law : {TangentialLaw::classic, TangentialLaw::objective}) {
    const double r = 0.01, d = 2 * r - 1e-4, om = 50.0, dt = 1e-6;
    World w = make_world({{0.1 - d / 2, 0.1, r}, {0.1 + d / 2, 0.1, r}}, 0.2, 0.2);
    w.law.mu = 10.0;
    w.law.law = law;
    w.clock.dt = dt;
    w.contacts.rebuild(w.disks, w.walls);
    double th = 0.0;
    for (int k = 0; k < 2000; ++k) {
      for (int i = 0; i < 2; ++i) {
        const double s = i == 0 ? -0.5 : 0.5;
        w.disks.x[i] = 0.1 + s * d * std::cos(th);
        w.disks.y[i] = 0.1 + s * d * std::sin(th);
        w.disks.vx[i] = -s * d * om * std::sin(th);
        w.disks.vy[i] = s * d * om * std::cos(th);
        w.disks.w[i] = om;
      }
      w.compute_forces();
      th += om * dt;
    }
    EXPECT_LT(std::fabs(w.contacts.pairs[0].xi), 1e-12) << to_string(law);
  }
}
