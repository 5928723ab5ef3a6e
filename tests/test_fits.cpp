// Fits on synthetic data with known parameters: exact recovery without noise,
// and with noise the stated standard errors must cover the truth about 68 %
// of the time over many independent samples (which checks the uncertainties,
// not only the estimates).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ratchet/fits.h"

using namespace ratchet;

namespace {
std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a * std::pow(b / a, static_cast<double>(i) / (n - 1)));
  return v;
}
// 400 trials: the binomial sd of the coverage is 0.023 at p = 0.683, so
// [0.61, 0.75] is a +-3 sd band.
constexpr int kTrials = 400;
void expect_coverage(int hits) {
  const double c = static_cast<double>(hits) / kTrials;
  EXPECT_GT(c, 0.61);
  EXPECT_LT(c, 0.75);
}
}  // namespace

TEST(Fits, PolynomialIsExactOnExactData) {
  std::vector<double> x, y;
  for (int i = 0; i <= 10; ++i) {
    x.push_back(0.05 * i);
    y.push_back(335.7 - 316.8 * x.back() + 229.1 * x.back() * x.back());  // the paper's M_R(delta_sigma)
  }
  const PolyFit f = fit_polynomial(x, y, 2);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.coef[0], 335.7, 1e-9);
  EXPECT_NEAR(f.coef[1], -316.8, 1e-8);
  EXPECT_NEAR(f.coef[2], 229.1, 1e-8);
  EXPECT_LT(f.error[2], 1e-8);
  EXPECT_NEAR(f.eval(0.3), 335.7 - 316.8 * 0.3 + 229.1 * 0.09, 1e-9);
  EXPECT_FALSE(fit_polynomial({1, 1, 1}, {1, 2, 3}, 1).valid);  // repeated x
  EXPECT_FALSE(fit_polynomial({1, 2}, {1, 2}, 2).valid);        // too few points
}

TEST(Fits, PolynomialErrorsCoverTheTruth) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  int hits_scatter = 0, hits_sigma = 0;
  double chi2 = 0;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<double> x, y, s;
    for (int i = 0; i < 15; ++i) {
      x.push_back(0.02 * i);
      y.push_back(0.336 - 0.208 * x.back() + 3.061 * x.back() * x.back() + noise(rng));
      s.push_back(0.01);
    }
    const PolyFit a = fit_polynomial(x, y, 2), b = fit_polynomial(x, y, 2, s);
    hits_scatter += std::abs(a.coef[2] - 3.061) < a.error[2];
    hits_sigma += std::abs(b.coef[2] - 3.061) < b.error[2];
    chi2 += b.reduced_chi2;
  }
  expect_coverage(hits_scatter);  // residual-based errors (t-distributed: a little under 68 %)
  expect_coverage(hits_sigma);
  EXPECT_NEAR(chi2 / kTrials, 1.0, 0.05);  // given errors explain the scatter
}

TEST(Fits, PowerLawRecoversExponentWithHonestErrors) {
  const std::vector<double> x = logspace(0.05, 0.5, 12);
  std::vector<double> y;
  for (double v : x) y.push_back(-3e-3 * std::pow(v, -2.0));  // negative: a rate of either sign
  const PowerLawFit exact = fit_power_law(x, y);
  ASSERT_TRUE(exact.valid) << exact.note;
  EXPECT_NEAR(exact.exponent, -2.0, 1e-12);
  EXPECT_NEAR(exact.prefactor, -3e-3, 1e-15);
  EXPECT_NEAR(exact.eval(0.2), -3e-3 * 25.0, 1e-12);
  EXPECT_EQ(exact.n, 12);

  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  int hits = 0;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<double> yn, s;
    for (double v : x) {
      const double truth = 3e-3 * std::pow(v, -2.0);
      yn.push_back(truth * (1 + noise(rng)));
      s.push_back(0.05 * truth);
    }
    const PowerLawFit f = fit_power_law(x, yn, s);
    ASSERT_TRUE(f.valid);
    hits += std::abs(f.exponent + 2.0) < f.exponent_error;
  }
  expect_coverage(hits);
}

TEST(Fits, PowerLawUsesOnlyTheGivenRangeAndRefusesSignChanges) {
  // A cubic law up to 0.4, then a kink (collapse): the range keeps the kink out.
  std::vector<double> x, y;
  for (double v = 0.05; v < 1.0; v += 0.05) {
    x.push_back(v);
    y.push_back(v <= 0.4 ? 2e-3 * v * v * v : 10.0 * v);
  }
  const PowerLawFit f = fit_power_law(x, y, {}, 0.0, 0.4);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.exponent, 3.0, 1e-12);
  EXPECT_NEAR(f.x_min, 0.05, 1e-12);
  EXPECT_LE(f.x_max, 0.4);
  EXPECT_GT(f.x_max, 0.34);
  EXPECT_GT(std::abs(fit_power_law(x, y).exponent - 3.0), 0.2);  // the whole range is not a cubic
  const PowerLawFit bad = fit_power_law({0.1, 0.2, 0.3}, {1e-5, -2e-5, 3e-5});
  EXPECT_FALSE(bad.valid);
  EXPECT_NE(bad.note.find("sign"), std::string::npos);
  EXPECT_FALSE(fit_power_law({0.0, 0.2}, {1, 2}).valid);
}

TEST(Fits, KThetaLawFromResilientModuli) {
  // M_R / k_n = k (theta / k_n)^n with theta = P0 (2 + ds/2), reported as m_r in units of P0.
  const double k = 0.9, n = 0.34;
  std::vector<double> p0 = logspace(1e-4, 1e-2, 9), ds, mr;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    ds.push_back(i % 2 ? 0.2 : 0.1);
    const double theta = p0[i] * (2 + ds.back() / 2);
    mr.push_back(k * std::pow(theta, n) / p0[i]);
  }
  const PowerLawFit f = fit_k_theta(p0, ds, mr);
  ASSERT_TRUE(f.valid) << f.note;
  EXPECT_NEAR(f.exponent, n, 1e-12);
  EXPECT_NEAR(f.prefactor, k, 1e-12);
}

TEST(Fits, LimitLoopRecoversModulusAndBranchCurvatures) {
  const double ds = 0.2, MR = 300.0, BL = 0.04543, BU = 0.05554, gamma0 = 1e-3;  // the paper's B_L, B_U
  const double gR = ds / MR, half = ds / 2;
  auto loop = [&](double sd, unsigned seed, std::vector<double>& q, std::vector<double>& g) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sd);
    q.clear(), g.clear();
    const int S = 200;
    for (int k = 0; k <= S; ++k) {
      const double qq = 0.5 * ds * (1 - std::cos(2 * M_PI * k / S));
      const double qs = half - qq;
      const double gs = qs / MR + (k <= S / 2 ? BL : -BU) * (half * half - qs * qs);
      q.push_back(qq);
      g.push_back(gamma0 + gR / 2 - gs + noise(rng));
    }
  };
  std::vector<double> q, g;
  loop(0.0, 1, q, g);
  const LoopFit f = fit_limit_loop(q, g, ds, gamma0, gR);
  ASSERT_TRUE(f.valid) << f.note;
  EXPECT_NEAR(f.m_r, MR, 1e-8);
  EXPECT_NEAR(f.b_l, BL, 1e-10);
  EXPECT_NEAR(f.b_u, BU, 1e-10);
  EXPECT_NEAR(f.a_h_model, (BL + BU) * ds * ds * ds / 6, 1e-14);
  // Noise of 2 % of gamma_R on every sample.
  int hits_l = 0, hits_m = 0;
  for (int t = 0; t < kTrials; ++t) {
    loop(0.02 * gR, 100 + t, q, g);
    const LoopFit n = fit_limit_loop(q, g, ds, gamma0, gR);
    hits_l += std::abs(n.b_l - BL) < n.b_l_error;
    hits_m += std::abs(n.m_r - MR) < n.m_r_error;
  }
  expect_coverage(hits_l);
  expect_coverage(hits_m);
}

TEST(Fits, MeanErrorAndRegimeMap) {
  const MeanError m = mean_error({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.sd, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(m.error, std::sqrt(5.0 / 3.0) / 2, 1e-15);
  const RegimeMap r = regime_map({{0.1, 0.1, "shakedown", 1e-7},
                                  {0.1, 0.1, "shakedown", 3e-7},
                                  {0.1, 0.1, "ratcheting", 2e-6},
                                  {0.3, 0.1, "ratcheting", 1e-5},
                                  {0.3, 0.1, "collapse", 1e-1},
                                  {0.1, 0.3, "ratcheting", 1e-6}});
  ASSERT_EQ(r.delta_sigma, (std::vector<double>{0.1, 0.3}));
  ASSERT_EQ(r.mu, (std::vector<double>{0.1, 0.3}));
  EXPECT_EQ(r.at(0, 0).majority, "shakedown");
  EXPECT_EQ(r.at(0, 0).shakedown, 2);
  EXPECT_NEAR(r.at(0, 0).rate.mean, 8e-7, 1e-20);
  EXPECT_EQ(r.at(1, 0).majority, "mixed");
  EXPECT_EQ(r.at(0, 1).majority, "ratcheting");
  EXPECT_EQ(r.at(1, 1).majority, "none");
}
