// The model has one stiffness scale: with P0 in units of k_n and every time
// (t0, 1/gamma_n, 1/gamma_t, the preparation's limits) in units of
// t_s = sqrt(m / k_n), a run at k_n and one at 10 k_n are the same run in
// those units. This is what the paper's Fig. 9 (top) shows with its two
// series, P0 varied at fixed k_n and k_n varied at fixed P0, on one curve of
// P0/k_n; here it is checked directly, so that a sweep needs only P0/k_n.
#include <gtest/gtest.h>

#include <cmath>

#include "ratchet/simulation.h"

using namespace ratchet;

namespace {
Scene scene_at(double k_n) {
  Scene s;
  s.name = "scale";
  s.particles.count = 120;
  s.contact.k_n = k_n;
  s.loading.p0 = 1e-3;
  s.loading.delta_sigma = 0.2;
  s.loading.t0 = 3000;
  s.analysis.samples_per_cycle = 60;
  s.output.series_per_cycle = 20;
  return s;
}

// Agreement to 1e-7 relative: one short cycle amplifies the different
// roundings of the two unit systems to about 1e-9 (measured), while any real
// dependence on k_n at fixed P0/k_n would be of order one (M_R / P0 moves
// as (P0/k_n)^-0.6, docs/reproduction.md).
void expect_close(double a, double b, const char* what) {
  EXPECT_NEAR(a, b, 1e-7 * std::max(std::abs(a), std::abs(b))) << what;
}
}  // namespace

TEST(ScaleInvariance, TenTimesTheStiffnessAtTheSameP0OverKnIsTheSameRunInItsUnits) {
  Simulation soft(scene_at(1.6e6)), stiff(scene_at(1.6e7));
  const double root10 = std::sqrt(10.0);
  EXPECT_NEAR(soft.scales().t_s / stiff.scales().t_s, root10, 1e-12 * root10);
  EXPECT_NEAR(soft.scales().dt / stiff.scales().dt, root10, 1e-12 * root10);
  EXPECT_EQ(soft.scales().steps_per_cycle, stiff.scales().steps_per_cycle);

  soft.prepare();
  stiff.prepare();
  const PackingState a = soft.prepared_state(), b = stiff.prepared_state();
  expect_close(a.phi, b.phi, "prepared solid fraction");
  expect_close(a.overlap_mean, b.overlap_mean, "prepared mean overlap");
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.rattlers, b.rattlers);

  soft.run_cycle();
  stiff.run_cycle();
  const CycleRecord& x = soft.cycles().back();
  const CycleRecord& y = stiff.cycles().back();
  expect_close(x.t / y.t, root10, "the cycle's end in seconds scales as t_s");
  expect_close(x.gamma_p, y.gamma_p, "gamma_P");
  expect_close(x.m_r, y.m_r, "M_R / P0");
  expect_close(x.zeta, y.zeta, "zeta");
  expect_close(x.a_h, y.a_h, "A_H");
  expect_close(x.overlap_mean, y.overlap_mean, "mean overlap");
  // Energies are in units of k_n R^2: the stiffer run's are 10 times larger.
  expect_close(10.0 * x.work, y.work, "the loading work, in units of k_n R^2");
  EXPECT_GT(std::abs(x.gamma_p), 1e-5) << "the cycle moved (the comparison is not of two rests)";
}
