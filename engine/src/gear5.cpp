// Fifth-order Gear predictor-corrector for second-order equations, in scaled
// derivatives r_k = dt^k / k! * d^k x / dt^k (Allen & Tildesley, app. E).
#include <array>
#include <stdexcept>

#include "integrators.h"

namespace ratchet {
namespace {

class Gear5 final : public TimeIntegrator {
 public:
  Gear5(bool rotations, bool velocity_forces) : TimeIntegrator(rotations) {
    c_ = {velocity_forces ? 3.0 / 20.0 : 3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};
  }

  void reset(const Disks& d, const Walls& w, double dt) override {
    const std::size_t n = d.size();
    for (int k = 1; k < 6; ++k) {
      X_[k].assign(n, 0.0);
      Y_[k].assign(n, 0.0);
      P_[k].assign(n, 0.0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      X_[1][i] = d.vx[i] * dt;
      Y_[1][i] = d.vy[i] * dt;
      P_[1][i] = d.w[i] * dt;
    }
    for (int m = 0; m < 2; ++m) {
      W_[m] = {};
      W_[m][1] = w.v[m] * dt;
    }
  }

  void prime(const Disks& d, const Walls& w, double dt) override {
    const double h2 = 0.5 * dt * dt;
    for (std::size_t i = 0; i < d.size(); ++i) {
      X_[2][i] = h2 * d.fx[i] * d.inv_m[i];
      Y_[2][i] = h2 * d.fy[i] * d.inv_m[i];
      P_[2][i] = rotations_ ? h2 * d.tq[i] * d.inv_I[i] : 0.0;
    }
    for (int m = 0; m < 2; ++m) W_[m][2] = h2 * w.accel(m);
  }

  void predict_disks(Disks& d, int b, int e, double dt) override {
    predict_dof(d.x, X_, d.vx, b, e, 1.0 / dt);
    predict_dof(d.y, Y_, d.vy, b, e, 1.0 / dt);
    if (rotations_) predict_dof(d.phi, P_, d.w, b, e, 1.0 / dt);
  }

  void predict_walls(Walls& w, double dt) override {
    for (int m = 0; m < 2; ++m) {
      auto& r = W_[m];
      r[0] = w.L[m];
      pascal(r);
      w.L[m] = r[0];
      w.v[m] = r[1] / dt;
    }
  }

  void correct_disks(Disks& d, int b, int e, double dt) override {
    const double h2 = 0.5 * dt * dt;
    correct_dof(d.x, X_, d.vx, d.fx, d.inv_m, h2, b, e, 1.0 / dt);
    correct_dof(d.y, Y_, d.vy, d.fy, d.inv_m, h2, b, e, 1.0 / dt);
    if (rotations_) correct_dof(d.phi, P_, d.w, d.tq, d.inv_I, h2, b, e, 1.0 / dt);
  }

  void correct_walls(Walls& w, double dt) override {
    const double h2 = 0.5 * dt * dt;
    for (int m = 0; m < 2; ++m) {
      auto& r = W_[m];
      const double delta = h2 * w.accel(m) - r[2];
      for (int k = 0; k < 6; ++k) r[k] += c_[k] * delta;
      w.L[m] = r[0];
      w.v[m] = r[1] / dt;
    }
  }

  std::vector<double> save() const override {
    std::vector<double> b;
    for (const auto* a : {&X_, &Y_, &P_})
      for (int k = 1; k < 6; ++k) b.insert(b.end(), (*a)[k].begin(), (*a)[k].end());
    for (int m = 0; m < 2; ++m) b.insert(b.end(), W_[m].begin(), W_[m].end());
    return b;
  }

  void load(const std::vector<double>& b) override {
    const std::size_t n = X_[1].size();
    if (b.size() != 15 * n + 12) throw std::runtime_error("Gear-5 state in checkpoint has the wrong size");
    std::size_t o = 0;
    for (auto* a : {&X_, &Y_, &P_})
      for (int k = 1; k < 6; ++k) {
        std::copy(b.begin() + o, b.begin() + o + n, (*a)[k].begin());
        o += n;
      }
    for (int m = 0; m < 2; ++m)
      for (int k = 0; k < 6; ++k) W_[m][k] = b[o++];
  }

 private:
  using Derivs = std::array<std::vector<double>, 6>;  // [0] unused: positions live in Disks

  static void pascal(std::array<double, 6>& r) {
    r[0] += r[1] + r[2] + r[3] + r[4] + r[5];
    r[1] += 2 * r[2] + 3 * r[3] + 4 * r[4] + 5 * r[5];
    r[2] += 3 * r[3] + 6 * r[4] + 10 * r[5];
    r[3] += 4 * r[4] + 10 * r[5];
    r[4] += 5 * r[5];
  }

  void predict_dof(std::vector<double>& x, Derivs& r, std::vector<double>& v, int b, int e, double inv_dt) const {
    predict_kernel(e - b, x.data() + b, r[1].data() + b, r[2].data() + b, r[3].data() + b, r[4].data() + b,
                   r[5].data() + b, v.data() + b, inv_dt);
  }

  void correct_dof(std::vector<double>& x, Derivs& r, std::vector<double>& v, const std::vector<double>& f,
                   const std::vector<double>& inv_mass, double h2, int b, int e, double inv_dt) const {
    correct_kernel(e - b, x.data() + b, r[1].data() + b, r[2].data() + b, r[3].data() + b, r[4].data() + b,
                   r[5].data() + b, v.data() + b, f.data() + b, inv_mass.data() + b, h2, inv_dt, c_.data());
  }

  // The loops over every disk, every step. Restrict-qualified parameters
  // (GCC honours restrict on parameters, not on local pointers): without
  // them the eight arrays need more run-time alias checks than GCC makes,
  // and the loops stay scalar.
  static void predict_kernel(int n, double* __restrict x, double* __restrict r1, double* __restrict r2,
                             double* __restrict r3, double* __restrict r4, const double* __restrict r5,
                             double* __restrict v, double inv_dt) {
    for (int i = 0; i < n; ++i) {
      x[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
      r1[i] += 2 * r2[i] + 3 * r3[i] + 4 * r4[i] + 5 * r5[i];
      r2[i] += 3 * r3[i] + 6 * r4[i] + 10 * r5[i];
      r3[i] += 4 * r4[i] + 10 * r5[i];
      r4[i] += 5 * r5[i];
      v[i] = r1[i] * inv_dt;
    }
  }

  static void correct_kernel(int n, double* __restrict x, double* __restrict r1, double* __restrict r2,
                             double* __restrict r3, double* __restrict r4, double* __restrict r5,
                             double* __restrict v, const double* __restrict f, const double* __restrict inv_mass,
                             double h2, double inv_dt, const double* __restrict c) {
    const double c0 = c[0], c1 = c[1], c3 = c[3], c4 = c[4], c5 = c[5];
    for (int i = 0; i < n; ++i) {
      const double delta = h2 * f[i] * inv_mass[i] - r2[i];
      x[i] += c0 * delta;
      r1[i] += c1 * delta;
      r2[i] += delta;  // c2 = 1
      r3[i] += c3 * delta;
      r4[i] += c4 * delta;
      r5[i] += c5 * delta;
      v[i] = r1[i] * inv_dt;
    }
  }

  std::array<double, 6> c_{};
  Derivs X_, Y_, P_;
  std::array<double, 6> W_[2]{};
};

}  // namespace

std::unique_ptr<TimeIntegrator> make_gear5(bool rotations, bool velocity_forces) {
  return std::make_unique<Gear5>(rotations, velocity_forces);
}

}  // namespace ratchet
