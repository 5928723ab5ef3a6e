// Velocity Verlet: forces see x(t+dt) and the half-step velocity v(t+dt/2)
// (as LAMMPS's fix nve does), then the velocity is completed.
#include <stdexcept>

#include "integrators.h"

namespace ratchet {
namespace {

class Verlet final : public TimeIntegrator {
 public:
  explicit Verlet(bool rotations) : TimeIntegrator(rotations) {}

  void reset(const Disks& d, const Walls&, double) override {
    ax_.assign(d.size(), 0.0);
    ay_.assign(d.size(), 0.0);
    al_.assign(d.size(), 0.0);
    aw_[0] = aw_[1] = 0.0;
  }

  void prime(const Disks& d, const Walls& w, double) override {
    for (std::size_t i = 0; i < d.size(); ++i) {
      ax_[i] = d.fx[i] * d.inv_m[i];
      ay_[i] = d.fy[i] * d.inv_m[i];
      al_[i] = rotations_ ? d.tq[i] * d.inv_I[i] : 0.0;
    }
    for (int m = 0; m < 2; ++m) aw_[m] = w.accel(m);
  }

  void predict_disks(Disks& d, int b, int e, double dt) override {
    const double h = 0.5 * dt;
    drift(e - b, d.x.data() + b, d.y.data() + b, d.vx.data() + b, d.vy.data() + b, ax_.data() + b, ay_.data() + b, h,
          dt);
    if (rotations_)
      for (int i = b; i < e; ++i) {
        d.w[i] += h * al_[i];
        d.phi[i] += dt * d.w[i];
      }
  }

  void predict_walls(Walls& w, double dt) override {
    const double h = 0.5 * dt;
    for (int m = 0; m < 2; ++m) {
      w.v[m] += h * aw_[m];
      w.L[m] += dt * w.v[m];
    }
  }

  void correct_disks(Disks& d, int b, int e, double dt) override {
    const double h = 0.5 * dt;
    kick(e - b, d.vx.data() + b, d.vy.data() + b, ax_.data() + b, ay_.data() + b, d.fx.data() + b, d.fy.data() + b,
         d.inv_m.data() + b, h);
    if (rotations_)
      for (int i = b; i < e; ++i) {
        al_[i] = d.tq[i] * d.inv_I[i];
        d.w[i] += h * al_[i];
      }
  }

  void correct_walls(Walls& w, double dt) override {
    const double h = 0.5 * dt;
    for (int m = 0; m < 2; ++m) {
      aw_[m] = w.accel(m);
      w.v[m] += h * aw_[m];
    }
  }

  std::vector<double> save() const override {
    std::vector<double> b(ax_);
    b.insert(b.end(), ay_.begin(), ay_.end());
    b.insert(b.end(), al_.begin(), al_.end());
    b.push_back(aw_[0]);
    b.push_back(aw_[1]);
    return b;
  }

  void load(const std::vector<double>& b) override {
    const std::size_t n = ax_.size();
    if (b.size() != 3 * n + 2) throw std::runtime_error("Verlet state in checkpoint has the wrong size");
    std::copy(b.begin(), b.begin() + n, ax_.begin());
    std::copy(b.begin() + n, b.begin() + 2 * n, ay_.begin());
    std::copy(b.begin() + 2 * n, b.begin() + 3 * n, al_.begin());
    aw_[0] = b[3 * n];
    aw_[1] = b[3 * n + 1];
  }

 private:
  // Restrict-qualified parameters (GCC honours restrict on parameters only)
  // let these loops over every disk vectorise.
  static void drift(int n, double* __restrict x, double* __restrict y, double* __restrict vx, double* __restrict vy,
                    const double* __restrict ax, const double* __restrict ay, double h, double dt) {
    for (int i = 0; i < n; ++i) {
      vx[i] += h * ax[i];
      vy[i] += h * ay[i];
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
    }
  }
  static void kick(int n, double* __restrict vx, double* __restrict vy, double* __restrict ax, double* __restrict ay,
                   const double* __restrict fx, const double* __restrict fy, const double* __restrict inv_m,
                   double h) {
    for (int i = 0; i < n; ++i) {
      ax[i] = fx[i] * inv_m[i];
      ay[i] = fy[i] * inv_m[i];
      vx[i] += h * ax[i];
      vy[i] += h * ay[i];
    }
  }

  std::vector<double> ax_, ay_, al_;
  double aw_[2] = {0.0, 0.0};
};

}  // namespace

std::unique_ptr<TimeIntegrator> make_verlet(bool rotations) {
  return std::make_unique<Verlet>(rotations);
}

}  // namespace ratchet
