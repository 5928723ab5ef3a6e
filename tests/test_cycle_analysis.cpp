// The cycle measurements on a synthetic loop built from the paper's branch
// formulas (docs/model.md §8.3-8.4): the analysis must give back what built it.
#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <random>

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
  // The sign: gamma_P falling at a ratcheting rate gives strain back; not ratcheting.
  const Regime back = classify(records(-1e-5, 0), p);
  EXPECT_EQ(back.name, "relaxing");
  EXPECT_NEAR(back.rate, -1e-5, 1e-12);
  EXPECT_NE(back.reason.find("falls"), std::string::npos) << back.reason;
  EXPECT_EQ(classify(records(-1e-8, 0), p).name, "shakedown");  // too slow to say, either sign
}

// ------------------------------------------- the accelerating test (collapse)
namespace {

// gamma_P records from per-cycle increments d[0..n-1] (cycle k+1 ends at the
// sum of d[0..k]), gamma_R = 1.7e-3 as in the 1000-disk ensemble at ds = 0.2.
std::vector<CycleRecord> from_increments(const std::vector<double>& d) {
  std::vector<CycleRecord> c(d.size());
  double g = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    g += d[k];
    c[k].cycle = static_cast<int>(k) + 1;
    c[k].gamma_p = g;
    c[k].gamma_r = 1.7e-3;
  }
  return c;
}

// The test this one replaced: last quarter's rate > 2x the quarter before's.
bool old_rule_accelerating(const std::vector<CycleRecord>& c) {
  const std::size_t n = c.size(), q = n / 4;
  const double late = (c[n - 1].gamma_p - c[n - 1 - q].gamma_p) / static_cast<double>(q);
  const double early = (c[n - 1 - q].gamma_p - c[n - 1 - 2 * q].gamma_p) / static_cast<double>(q);
  return late > 2.0 * std::max(early, 0.0);
}

// Uniform in [-1, 1) from the raw mt19937_64 stream (specified by the
// standard, unlike the distributions), so the records are the same everywhere.
struct Noise {
  std::mt19937_64 gen;
  explicit Noise(std::uint64_t seed) : gen(seed) {}
  double operator()() { return static_cast<double>(gen() >> 11) * 0x1.0p-52 - 1.0; }
};

// A steady drift of 3e-5 per cycle (the ensemble's mean rate) with +-noise.
std::vector<double> drift(int n, double noise, Noise& u) {
  std::vector<double> d(n);
  for (auto& v : d) v = 3e-5 * (1.0 + noise * u());
  return d;
}

}  // namespace

TEST(CycleAnalysis, OneOrTwoJumpsOnASteadyDriftAreRatcheting) {
  const AnalysisParams p;
  Noise u(1);
  // Like the ensemble's 3 runs: 30 cycles, a drift, a jump in the last
  // quarter (cycles 24-30) that more than doubles its rate. The old test called
  // them collapse.
  for (int cycle = 24; cycle <= 30; ++cycle)
    for (double size : {10.0, 30.0, 100.0, 1000.0}) {
      auto d = drift(30, 0.2, u);
      d[cycle - 1] += size * 3e-5;
      const auto c = from_increments(d);
      SCOPED_TRACE(testing::Message() << "jump of " << size << "x the drift at cycle " << cycle);
      EXPECT_TRUE(old_rule_accelerating(c));
      const Regime r = classify(c, p);
      EXPECT_EQ(r.name, "ratcheting") << r.reason;
    }
  // Two jumps, of any sizes, anywhere in the last quarter; and one anywhere in the
  // second half, on an exactly constant drift (where one jump gives sqrt(3) sigmas).
  for (int a = 23; a <= 30; ++a)
    for (int b = a + 1; b <= 30; ++b)
      for (double sa : {10.0, 50.0})
        for (double sb : {5.0, 20.0, 100.0}) {
          auto d = drift(30, 0.3, u);
          d[a - 1] += sa * 3e-5, d[b - 1] += sb * 3e-5;
          SCOPED_TRACE(testing::Message() << "jumps at cycles " << a << " and " << b);
          EXPECT_EQ(classify(from_increments(d), p).name, "ratcheting");
        }
  for (int cycle = 16; cycle <= 30; ++cycle) {
    std::vector<double> d(30, 3e-5);
    d[cycle - 1] += 0.01;
    EXPECT_EQ(classify(from_increments(d), p).name, "ratcheting") << "jump at cycle " << cycle;
  }
}

TEST(CycleAnalysis, NoisySteadyRatchetingIsRatcheting) {
  const AnalysisParams p;
  Noise u(2);
  // 500 runs of 30 cycles: increments uniform in [0, 2] x the drift, and a
  // second 500 with up to two jumps of 10-50x at random cycles besides. A 3-sigma
  // slope passes noise in ~0.5 % of runs; the size test takes most of those out.
  int collapse = 0, ratcheting = 0;
  for (int run = 0; run < 1000; ++run) {
    auto d = drift(30, 1.0, u);
    if (run >= 500)
      for (int j = 0; j < run % 3; ++j) d[static_cast<int>(15 * (u() + 1)) % 30] += (30 + 20 * u()) * 3e-5;
    const std::string name = classify(from_increments(d), p).name;
    collapse += name == "collapse";
    ratcheting += name == "ratcheting";
  }
  EXPECT_LE(collapse, 5);
  EXPECT_EQ(ratcheting + collapse, 1000);
}

TEST(CycleAnalysis, AStrainRateThatKeepsGrowingIsCollapse) {
  const AnalysisParams p;
  Noise u(3);
  // Exponential runaway: the rate doubles every 3 cycles, from 1e-6: gamma_P
  // ends at 3.9e-3 after 30 cycles, far below collapse_strain; with and without
  // +-30 % noise on each cycle's increment; and in extension (negative).
  for (double noise : {0.0, 0.3})
    for (double sign : {1.0, -1.0}) {
      std::vector<double> d(30);
      for (int k = 0; k < 30; ++k) d[k] = sign * 1e-6 * std::exp2(k / 3.0) * (1.0 + noise * u());
      const auto c = from_increments(d);
      ASSERT_LT(std::fabs(c.back().gamma_p), p.collapse_strain);
      const Regime r = classify(c, p);
      EXPECT_EQ(r.name, "collapse") << "noise " << noise << ", sign " << sign;
      EXPECT_THAT(r.reason, testing::HasSubstr("accelerating"));
    }
  // Power law gamma_P = 2e-8 N^4 (the rate ~ N^3, x4.5 over the second half).
  std::vector<double> d(30);
  for (int k = 0; k < 30; ++k) d[k] = 2e-8 * (std::pow(k + 1, 4) - std::pow(k, 4));
  EXPECT_EQ(classify(from_increments(d), p).name, "collapse");
  // Not a runaway: gamma_P ~ N^2, a rate growing linearly, by 1.6x from the
  // first third of the second half to the last; and the exponential above over
  // 14 cycles (too few to test).
  for (int k = 0; k < 30; ++k) d[k] = 1e-6 * (2 * k + 1);
  EXPECT_EQ(classify(from_increments(d), p).name, "ratcheting");
  std::vector<double> short_run(14);
  for (int k = 0; k < 14; ++k) short_run[k] = 1e-6 * std::exp2(k / 3.0);
  const Regime r = classify(from_increments(short_run), p);
  EXPECT_EQ(r.name, "ratcheting");
  EXPECT_THAT(r.reason, testing::HasSubstr("not tested for an accelerating rate"));
  // Beyond collapse_strain the other rule says so, whatever the rate does.
  for (int k = 0; k < 30; ++k) d[k] = 2e-3;
  EXPECT_THAT(classify(from_increments(d), p).reason, testing::HasSubstr("collapse_strain"));
}

TEST(CycleAnalysis, DwindlingStrainIsShakedown) {
  const AnalysisParams p;
  // The post-compaction transient dying out: 3e-5 per cycle falling e-fold in 3 cycles.
  std::vector<double> d(30);
  for (int k = 0; k < 30; ++k) d[k] = 3e-5 * std::exp(-k / 3.0);
  EXPECT_EQ(classify(from_increments(d), p).name, "shakedown");
  // A strain that grows ninefold over the second half but stays at 1e-8..1e-7
  // per cycle: accelerating relative to itself, still far below 10x the
  // shakedown rate (3.4e-5 with gamma_R = 1.7e-3): shakedown.
  for (int k = 0; k < 30; ++k) d[k] = 1e-9 * std::exp2(k / 4.5);
  const Regime r = classify(from_increments(d), p);
  EXPECT_EQ(r.name, "shakedown") << r.reason;
}
