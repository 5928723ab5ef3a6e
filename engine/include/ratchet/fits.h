// The fits of the paper's analysis (docs/model.md §8.4, §9), with uncertainties:
// power laws (and the range used), polynomials, the k-theta law of the
// resilient modulus, the limit-loop branch fits with M_R, B_L, B_U free, means
// over seeds, and the regime map over (delta_sigma, mu). Pure functions.
//
// Uncertainties are one standard error. Without per-point errors they come
// from the scatter of the residuals (the covariance times chi^2 / dof); with
// per-point errors from the covariance alone, and reduced_chi2 says whether
// those errors explain the scatter.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace ratchet {

struct PolyFit {
  bool valid = false;
  std::string note;                 // why not valid
  std::vector<double> coef;         // c0 + c1 x + c2 x^2 ...
  std::vector<double> error;        // standard errors of coef
  int n = 0;                        // points used
  double reduced_chi2 = 0.0;        // sum of squared (weighted) residuals / (n - params)
  double eval(double x) const;
};

// Least squares polynomial of `degree`; sigma (optional, same size as y) are
// the points' standard errors.
PolyFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree,
                       const std::vector<double>& sigma = {});

struct PowerLawFit {
  bool valid = false;
  std::string note;
  double prefactor = 0.0;           // y = prefactor * x^exponent (prefactor carries the sign of y)
  double exponent = 0.0, exponent_error = 0.0;
  double log_prefactor_error = 0.0; // standard error of ln |prefactor|
  double x_min = 0.0, x_max = 0.0;  // the range of x actually used
  int n = 0;
  double reduced_chi2 = 0.0;
  double eval(double x) const;
};

// ln|y| = ln|a| + b ln x over x in [x_lo, x_hi]; x must be positive and all
// used y of one sign (a power law cannot change sign: not valid otherwise).
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& sigma = {}, double x_lo = 0.0,
                          double x_hi = std::numeric_limits<double>::infinity());

// The k-theta law (Hicks 1971; the paper's eq. kteta): M_R = k (theta/eta)^n,
// theta = |tr sigma|. For the cyclic load theta is its cycle mean,
// sigma1 + sigma2 = P0 (2 + delta_sigma / 2); eta = k_n normalises. Inputs in
// the units of the outputs: p0 in k_n, m_r in P0 (M_R = m_r * P0 in k_n).
// Returns the power law M_R / k_n = k (theta / k_n)^n: prefactor k, exponent n.
PowerLawFit fit_k_theta(const std::vector<double>& p0, const std::vector<double>& delta_sigma,
                        const std::vector<double>& m_r, const std::vector<double>& m_r_sigma = {});

// One limit loop: the samples of a cycle (q from the wall stresses, gamma),
// loading half first, with the scaled variables of docs/model.md §8.4:
// gamma* = gamma0 + gamma_R/2 - gamma, q* = delta_sigma/2 - q, fitted jointly as
// gamma*_L = q*/M_R + B_L u and gamma*_U = q*/M_R - B_U u, u = (delta_sigma/2)^2 - q*^2
// (M_R, B_L, B_U free, unlike cycle_analysis, which takes M_R from the end points).
struct LoopFit {
  bool valid = false;
  std::string note;
  double m_r = 0.0, m_r_error = 0.0;
  double b_l = 0.0, b_l_error = 0.0;
  double b_u = 0.0, b_u_error = 0.0;
  double a_h_model = 0.0;           // (B_L + B_U) delta_sigma^3 / 6, the fitted loop's area
  int n = 0;
};
LoopFit fit_limit_loop(const std::vector<double>& q, const std::vector<double>& gamma, double delta_sigma,
                       double gamma0, double gamma_r);

struct MeanError {
  double mean = 0.0, sd = 0.0, error = 0.0;  // error = sd / sqrt(n)
  int n = 0;
};
MeanError mean_error(const std::vector<double>& v);

// Regime map over (delta_sigma, mu): each run gives a point with its regime
// name; the map has the distinct values of both (sorted) and per cell the
// counts of each regime, the majority (ties: "mixed") and the mean rate.
struct RegimePoint {
  double delta_sigma = 0.0, mu = 0.0;
  std::string regime;
  double rate = 0.0;
};
struct RegimeCell {
  int shakedown = 0, ratcheting = 0, collapse = 0, relaxing = 0, undetermined = 0;
  std::string majority = "none";    // none: no run here
  MeanError rate;
};
struct RegimeMap {
  std::vector<double> delta_sigma, mu;  // axes
  std::vector<RegimeCell> cells;        // index i_mu * delta_sigma.size() + i_ds
  const RegimeCell& at(std::size_t i_ds, std::size_t i_mu) const { return cells[i_mu * delta_sigma.size() + i_ds]; }
};
RegimeMap regime_map(const std::vector<RegimePoint>& points);

}  // namespace ratchet
