// The cycle measurements on a synthetic loop built from the paper's branch
// formulas (MODEL.md §6): the analysis must give back what built it.
#include <gtest/gtest.h>

#include <cmath>

#include "observe/cycle_analysis.h"

using namespace ratchet;

TEST(CycleAnalysis, RecoversTheBranchFitsAndTheLoopArea) {
  const double ds = 0.2, MR = 300.0, BL = 0.045, BU = 0.055, gamma0 = 1e-3, eps2_share = 0.75;
  const double gR = ds / MR, half = ds / 2;
  CycleInput in;
  in.delta_sigma = ds;
  in.gamma0 = gamma0;
  const int S = 400;
  for (int k = 0; k <= S; ++k) {
    const double q = 0.5 * ds * (1 - std::cos(2 * M_PI * k / S));
    const double qs = half - q;
    const bool loading = k <= S / 2;
    const double gs = qs / MR + (loading ? BL : -BU) * (half * half - qs * qs);
    in.samples.push_back({q, gamma0 + gR / 2 - gs, 0.1 + 0.05 * std::sin(2 * M_PI * k / S)});
  }
  // End of cycle back at gamma0 (shakedown-like), peak strains split 3:1.
  in.eps2_end = 0.5 * gamma0, in.eps1_end = -0.5 * gamma0;
  in.eps2_peak = in.eps2_end + eps2_share * gR, in.eps1_peak = in.eps1_end - (1 - eps2_share) * gR;
  CycleRecord r;
  analyse_cycle(in, r);
  EXPECT_NEAR(r.gamma_r, gR, 1e-15);
  EXPECT_NEAR(r.m_r, MR, 1e-9);
  EXPECT_NEAR(r.zeta, (1 - eps2_share) / eps2_share, 1e-12);
  EXPECT_NEAR(r.b_l, BL, 1e-9);
  EXPECT_NEAR(r.b_u, BU, 1e-9);
  // Closed-form area (B_L + B_U) ds^3 / 6; trapezoids on 400 samples: 1e-4.
  EXPECT_NEAR(r.a_h / ((BL + BU) * ds * ds * ds / 6), 1.0, 1e-4);
  EXPECT_NEAR(r.sliding_peak, 0.15, 1e-4);
  EXPECT_NEAR(r.sliding_mean, 0.1, 1e-3);
}

TEST(CycleAnalysis, RegimeRule) {
  AnalysisParams p;
  auto records = [](double rate, double accel) {
    std::vector<CycleRecord> c(20);
    double g = 0;
    for (int k = 0; k < 20; ++k) {
      g += rate * std::exp(accel * k);
      c[k].cycle = k + 1;
      c[k].gamma_p = g;
      c[k].gamma_r = 1e-3;
    }
    return c;
  };
  EXPECT_EQ(classify(records(1e-8, 0), p).name, "shakedown");
  EXPECT_EQ(classify(records(1e-5, 0), p).name, "ratcheting");
  EXPECT_NEAR(classify(records(1e-5, 0), p).rate, 1e-5, 1e-12);
  EXPECT_EQ(classify(records(1e-5, 0.3), p).name, "collapse");  // accelerating
  EXPECT_EQ(classify(records(1e-2, 0), p).name, "collapse");  // beyond collapse_strain
  EXPECT_EQ(classify(std::vector<CycleRecord>(2), p).name, "undetermined");
}
