// The steady window (docs/model.md §8.11, ratchet/steady_window.h): the MSER
// truncation on series whose answer is known in closed form, and the window
// of synthetic runs with a post-compaction transient.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "observe/cycle_analysis.h"
#include "ratchet/steady_window.h"

using namespace ratchet;

TEST(SteadyWindow, MserCutsAStepExactly) {
  // 10 for 20 values, then 0: every d < 20 keeps part of the step, every
  // d >= 20 has zero spread; the earliest of those is 20.
  std::vector<double> y(60, 0.0);
  for (int k = 0; k < 20; ++k) y[k] = 10.0;
  EXPECT_EQ(mser_truncation(y), 20u);
  // A constant: nothing to cut.
  EXPECT_EQ(mser_truncation(std::vector<double>(40, 3.0)), 0u);
}

TEST(SteadyWindow, MserOfATrendIsItsBound) {
  // y = k: the m values kept have spread m (m^2 - 1) / 12, MSER = (m^2 - 1) / (12 m),
  // strictly falling as d grows: the minimum is at the bound n/2.
  for (std::size_t n : {9u, 40u, 61u}) {
    std::vector<double> y(n);
    for (std::size_t k = 0; k < n; ++k) y[k] = static_cast<double>(k);
    EXPECT_EQ(mser_truncation(y), n / 2) << n;
  }
}

namespace {
// A run of n cycles: M_R rises to its plateau and the dissipation falls to
// its own, both with time constant tau (cycles), with Gaussian noise; the
// increments of gamma_P are the steady rate with a 50 % noise (independent
// rearrangements) plus the compaction's 2e-3 (1 - exp(-N/tau)).
std::vector<CycleRecord> run(int n, double tau, double rate, unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<CycleRecord> c(static_cast<std::size_t>(n));
  double gamma_p = 0.0;
  for (int k = 0; k < n; ++k) {
    const double N = k + 1, tr = tau > 0 ? std::exp(-N / tau) : 0.0;
    auto& r = c[static_cast<std::size_t>(k)];
    r.cycle = k + 1;
    r.m_r = 300.0 * (1.0 - 0.4 * tr) + 3.0 * noise(g);
    r.friction = 0.1 * (1.0 + 5.0 * tr) + 0.002 * noise(g);
    r.viscous = 0.002;
    r.rate = rate * (1.0 + 0.5 * noise(g)) + (tau > 0 ? 2e-3 / tau * tr : 0.0);
    gamma_p += r.rate;
    r.gamma_p = gamma_p;
    r.gamma_r = 0.2 / 300.0;
  }
  return c;
}
}  // namespace

TEST(SteadyWindow, StartsAfterTheTransientAndFitsTheSteadyRate) {
  // tau = 6 over 100 cycles. The transients sink below their noise at
  // N = 6 ln 40 = 22 (M_R: 120 exp(-N/6) against 3) and 6 ln 250 = 33 (the
  // dissipation: 0.5 exp(-N/6) against 0.002); over 400 seeds the window
  // started at cycles 27-51 (median 33), 4 of them at the bound.
  AnalysisParams p;
  p.window = WindowRule::steady;
  int steady = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto c = run(100, 6.0, 2e-5, seed);
    const SteadyWindow w = find_window(c, WindowRule::steady);
    steady += w.steady;
    EXPECT_GE(w.first_cycle, 22) << seed;
    EXPECT_LE(w.first_cycle, 51) << seed;
    EXPECT_EQ(w.last_cycle, 100);
    const Regime r = classify(c, p);
    EXPECT_EQ(r.window_first, w.first_cycle);
    EXPECT_EQ(r.window_steady, w.steady);
    // What compaction is left from N = 22 on adds at most 3.3e-4 exp(-22/6)
    // = 8.5e-6 to an increment, decaying: the fitted rate within 15 % of
    // the steady one, plus its own standard error.
    EXPECT_NEAR(r.rate, 2e-5, 0.15 * 2e-5 + 5 * r.rate_error) << seed;
    EXPECT_EQ(r.name, "ratcheting");
  }
  EXPECT_GE(steady, 18);
}

TEST(SteadyWindow, AStationaryRunKeepsAlmostAllItsCycles) {
  // No transient: over 400 seeds of 60 cycles the window started at cycles
  // 2-29 (median 3), never at the bound.
  int not_steady = 0;
  std::vector<int> firsts;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const SteadyWindow w = find_window(run(60, 0.0, 1e-5, seed), WindowRule::steady);
    not_steady += !w.steady;
    firsts.push_back(w.first_cycle);
  }
  EXPECT_LE(not_steady, 4);
  std::sort(firsts.begin(), firsts.end());
  EXPECT_LT(firsts[100], 10);   // the median window keeps most of the run
}

TEST(SteadyWindow, ATransientLongerThanHalfTheRunIsNotSteady) {
  // tau = 40 over 60 cycles: M_R still rises through the second half.
  const SteadyWindow w = find_window(run(60, 40.0, 2e-5, 7), WindowRule::steady);
  EXPECT_FALSE(w.steady) << w.note;
  EXPECT_EQ(w.first_cycle, 31);
}

TEST(SteadyWindow, SecondHalfIsTheOldRule) {
  const auto c = run(30, 6.0, 2e-5, 3);
  const SteadyWindow w = find_window(c, WindowRule::second_half);
  EXPECT_EQ(w.first, 15u);
  EXPECT_EQ(w.first_cycle, 16);
  EXPECT_FALSE(w.steady);
  AnalysisParams p;   // default: second_half
  const Regime r = classify(c, p);
  EXPECT_EQ(r.window_first, 16);
  EXPECT_EQ(r.window_last, 30);
}
