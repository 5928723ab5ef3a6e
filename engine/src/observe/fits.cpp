#include "ratchet/fits.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

namespace ratchet {
namespace {

// Weighted linear least squares y = A c: coefficients, their covariance
// (scaled by chi^2/dof when no errors were given) and chi^2/dof.
struct Lsq {
  bool ok = false;
  Eigen::VectorXd c;
  Eigen::MatrixXd cov;
  double reduced_chi2 = 0.0;
};

Lsq lsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::VectorXd& w, bool have_sigma) {
  Lsq r;
  const auto n = A.rows(), p = A.cols();
  if (n < p) return r;
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::MatrixXd Aw = sw.asDiagonal() * A;
  const Eigen::VectorXd yw = sw.cwiseProduct(y);
  // Column scaling keeps the normal matrix of e.g. x^2 columns conditioned.
  Eigen::VectorXd scale = Aw.colwise().norm().transpose();
  for (Eigen::Index k = 0; k < p; ++k)
    if (!(scale[k] > 0)) return r;
  const Eigen::MatrixXd As = Aw * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
  if (qr.rank() < p) return r;
  const Eigen::VectorXd cs = qr.solve(yw);
  r.c = cs.cwiseQuotient(scale);
  const Eigen::MatrixXd N = (As.transpose() * As).inverse();
  r.cov = scale.cwiseInverse().asDiagonal() * N * scale.cwiseInverse().asDiagonal();
  const double chi2 = (yw - Aw * r.c).squaredNorm();
  r.reduced_chi2 = n > p ? chi2 / static_cast<double>(n - p) : 0.0;
  if (!have_sigma) r.cov *= r.reduced_chi2;
  r.ok = r.c.allFinite();
  return r;
}

}  // namespace

double PolyFit::eval(double x) const {
  double v = 0, xp = 1;
  for (double c : coef) v += c * xp, xp *= x;
  return v;
}

double PowerLawFit::eval(double x) const { return prefactor * std::pow(x, exponent); }

PolyFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree,
                       const std::vector<double>& sigma) {
  PolyFit f;
  if (x.size() != y.size() || (!sigma.empty() && sigma.size() != y.size())) {
    f.note = "x, y and sigma differ in length";
    return f;
  }
  if (degree < 0 || static_cast<int>(x.size()) < degree + 1) {
    f.note = "need at least degree + 1 points";
    return f;
  }
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::VectorXd Y(n), W(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double xp = 1;
    for (int k = 0; k <= degree; ++k) A(i, k) = xp, xp *= x[i];
    Y[i] = y[i];
    W[i] = sigma.empty() ? 1.0 : 1.0 / (sigma[i] * sigma[i]);
  }
  const Lsq r = lsq(A, Y, W, !sigma.empty());
  if (!r.ok) {
    f.note = "the points do not determine the polynomial (repeated x?)";
    return f;
  }
  f.valid = true;
  f.n = static_cast<int>(n);
  f.reduced_chi2 = r.reduced_chi2;
  for (int k = 0; k <= degree; ++k) {
    f.coef.push_back(r.c[k]);
    f.error.push_back(std::sqrt(std::max(0.0, r.cov(k, k))));
  }
  return f;
}

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& sigma, double x_lo, double x_hi) {
  PowerLawFit f;
  if (x.size() != y.size() || (!sigma.empty() && sigma.size() != y.size())) {
    f.note = "x, y and sigma differ in length";
    return f;
  }
  std::vector<double> lx, ly, ls;
  int sign = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= x_lo && x[i] <= x_hi)) continue;
    if (!(x[i] > 0)) {
      f.note = "x must be positive for a power law";
      return f;
    }
    const int s = y[i] > 0 ? 1 : y[i] < 0 ? -1 : 0;
    if (s == 0 || (sign != 0 && s != sign)) {
      f.note = "y is zero or changes sign in the range: no power law fits";
      return f;
    }
    sign = s;
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(std::abs(y[i])));
    if (!sigma.empty()) ls.push_back(sigma[i] / std::abs(y[i]));  // error of ln|y|, to first order
    if (f.n == 0 || x[i] < f.x_min) f.x_min = x[i];
    if (f.n == 0 || x[i] > f.x_max) f.x_max = x[i];
    ++f.n;
  }
  if (f.n < 2) {
    f.note = "fewer than 2 points in the range";
    return f;
  }
  const PolyFit p = fit_polynomial(lx, ly, 1, ls);
  if (!p.valid) {
    f.note = p.note;
    return f;
  }
  f.valid = true;
  f.exponent = p.coef[1];
  f.exponent_error = p.error[1];
  f.prefactor = sign * std::exp(p.coef[0]);
  f.log_prefactor_error = p.error[0];
  f.reduced_chi2 = p.reduced_chi2;
  return f;
}

PowerLawFit fit_k_theta(const std::vector<double>& p0, const std::vector<double>& delta_sigma,
                        const std::vector<double>& m_r, const std::vector<double>& m_r_sigma) {
  PowerLawFit f;
  if (p0.size() != m_r.size() || delta_sigma.size() != m_r.size() ||
      (!m_r_sigma.empty() && m_r_sigma.size() != m_r.size())) {
    f.note = "p0, delta_sigma, m_r (and m_r_sigma) differ in length";
    return f;
  }
  std::vector<double> theta, mr, s;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    theta.push_back(p0[i] * (2.0 + 0.5 * delta_sigma[i]));
    mr.push_back(m_r[i] * p0[i]);
    if (!m_r_sigma.empty()) s.push_back(m_r_sigma[i] * p0[i]);
  }
  return fit_power_law(theta, mr, s);
}

LoopFit fit_limit_loop(const std::vector<double>& q, const std::vector<double>& gamma, double delta_sigma,
                       double gamma0, double gamma_r) {
  LoopFit f;
  if (q.size() != gamma.size() || q.size() < 5) {
    f.note = "need q and gamma of the same length, at least 5 samples";
    return f;
  }
  const double half = 0.5 * delta_sigma;
  const auto n = static_cast<Eigen::Index>(q.size());
  const std::size_t mid = (q.size() - 1) / 2;
  // Unknowns (1/M_R, B_L, B_U); the peak sample belongs to both branches and
  // there u = 0, so it constrains only 1/M_R.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, 3);
  Eigen::VectorXd Y(n), W = Eigen::VectorXd::Ones(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double qs = half - q[static_cast<std::size_t>(k)];
    const double u = half * half - qs * qs;
    A(k, 0) = qs;
    if (static_cast<std::size_t>(k) <= mid) A(k, 1) = u;
    else A(k, 2) = -u;
    Y[k] = gamma0 + 0.5 * gamma_r - gamma[static_cast<std::size_t>(k)];
  }
  const Lsq r = lsq(A, Y, W, false);
  if (!r.ok || r.c[0] == 0) {
    f.note = "the loop does not determine M_R, B_L, B_U";
    return f;
  }
  f.valid = true;
  f.n = static_cast<int>(n);
  f.m_r = 1.0 / r.c[0];
  f.m_r_error = std::sqrt(std::max(0.0, r.cov(0, 0))) * f.m_r * f.m_r;  // d(1/c) = dc / c^2
  f.b_l = r.c[1];
  f.b_l_error = std::sqrt(std::max(0.0, r.cov(1, 1)));
  f.b_u = r.c[2];
  f.b_u_error = std::sqrt(std::max(0.0, r.cov(2, 2)));
  f.a_h_model = (f.b_l + f.b_u) * delta_sigma * delta_sigma * delta_sigma / 6.0;
  return f;
}

MeanError mean_error(const std::vector<double>& v) {
  MeanError m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  for (double x : v) m.mean += x;
  m.mean /= m.n;
  if (m.n > 1) {
    double ss = 0;
    for (double x : v) ss += (x - m.mean) * (x - m.mean);
    m.sd = std::sqrt(ss / (m.n - 1));
    m.error = m.sd / std::sqrt(static_cast<double>(m.n));
  }
  return m;
}

RegimeMap regime_map(const std::vector<RegimePoint>& points) {
  RegimeMap m;
  for (const auto& p : points) m.delta_sigma.push_back(p.delta_sigma), m.mu.push_back(p.mu);
  for (auto* axis : {&m.delta_sigma, &m.mu}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  m.cells.assign(m.delta_sigma.size() * m.mu.size(), RegimeCell{});
  std::vector<std::vector<double>> rates(m.cells.size());
  for (const auto& p : points) {
    const auto i = static_cast<std::size_t>(std::lower_bound(m.delta_sigma.begin(), m.delta_sigma.end(), p.delta_sigma) -
                                            m.delta_sigma.begin());
    const auto j = static_cast<std::size_t>(std::lower_bound(m.mu.begin(), m.mu.end(), p.mu) - m.mu.begin());
    const std::size_t c = j * m.delta_sigma.size() + i;
    RegimeCell& cell = m.cells[c];
    if (p.regime == "shakedown") ++cell.shakedown;
    else if (p.regime == "ratcheting") ++cell.ratcheting;
    else if (p.regime == "collapse") ++cell.collapse;
    else if (p.regime == "relaxing") ++cell.relaxing;
    else ++cell.undetermined;
    rates[c].push_back(p.rate);
  }
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    RegimeCell& cell = m.cells[c];
    cell.rate = mean_error(rates[c]);
    const std::pair<int, const char*> counts[] = {{cell.shakedown, "shakedown"}, {cell.ratcheting, "ratcheting"},
                                                  {cell.collapse, "collapse"}, {cell.relaxing, "relaxing"},
                                                  {cell.undetermined, "undetermined"}};
    int best = 0;
    for (const auto& [k, name] : counts) {
      if (k > best) best = k, cell.majority = name;
      else if (k == best && k > 0) cell.majority = "mixed";
    }
  }
  return m;
}

}  // namespace ratchet
