// The disks' state as a structure of arrays: hot loops run over contiguous
// memory. Positions and velocities are always the state forces are evaluated
// at (the predicted state inside a Gear step); integrator-private arrays
// (higher derivatives) live in the integrator.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace ratchet {

struct Disks {
  std::vector<double> r;             // radius
  std::vector<double> inv_m, inv_I;  // 1/m, 1/I with m = rho pi r^2, I = m r^2 / 2
  std::vector<double> x, y, phi;     // centre and rotation angle
  std::vector<double> vx, vy, w;     // velocity and angular velocity
  std::vector<double> fx, fy, tq;    // force and torque accumulated this step
  // The input index (position in the packing) of each disk: the engine may
  // keep the disks in another order (integration.disk_order), everything it
  // shows outside uses this one. Identity after resize().
  std::vector<int> id;

  std::size_t size() const { return r.size(); }
  double mass(std::size_t i) const { return 1.0 / inv_m[i]; }
  // For messages: a World assembled by hand may have no ids.
  long long input_id(std::size_t i) const { return i < id.size() ? id[i] : static_cast<long long>(i); }
  void resize(std::size_t n) {
    for (auto* v : {&r, &inv_m, &inv_I, &x, &y, &phi, &vx, &vy, &w, &fx, &fy, &tq}) v->assign(n, 0.0);
    id.resize(n);
    std::iota(id.begin(), id.end(), 0);
  }
};

// The biaxial box [0, L1] x [0, L2]: left and bottom walls fixed, right (index
// 0, coordinate L1) and top (index 1, coordinate L2) walls stress-controlled,
// each a body of mass M obeying M a = F_disks - sigma L_other - c v (docs/model.md §4.2).
struct Walls {
  double L[2] = {0.0, 0.0};        // L1 (right wall x), L2 (top wall y)
  double v[2] = {0.0, 0.0};        // outward velocities
  double f_disks[2] = {0.0, 0.0};  // outward force of the disks on each moving wall
  double sigma[2] = {0.0, 0.0};    // applied stress sigma1 (on the right wall), sigma2 (top)
  double mass[2] = {1.0, 1.0};
  double damping[2] = {0.0, 0.0};  // c, N s/m

  double load(int k) const { return sigma[k] * L[1 - k]; }
  double accel(int k) const { return (f_disks[k] - load(k) - damping[k] * v[k]) / mass[k]; }
};

}  // namespace ratchet
