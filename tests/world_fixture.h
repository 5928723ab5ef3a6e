// Hand-built worlds for physics tests: a few disks in a box, SI units.
#pragma once

#include <cmath>
#include <vector>

#include "world.h"

namespace ratchet::testing {

struct DiskSpec {
  double x, y, r, vx = 0, vy = 0, w = 0;
};

// A box [0, L1] x [0, L2] whose moving walls are so heavy and far that they
// do not matter unless a test puts a disk against them.
inline World make_world(const std::vector<DiskSpec>& spec, double L1, double L2, double density = 25.0) {
  World w;
  w.disks.resize(spec.size());
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const auto& s = spec[i];
    const double m = density * M_PI * s.r * s.r;
    w.disks.r[i] = s.r;
    w.disks.inv_m[i] = 1.0 / m;
    w.disks.inv_I[i] = 2.0 / (m * s.r * s.r);
    w.disks.x[i] = s.x;
    w.disks.y[i] = s.y;
    w.disks.vx[i] = s.vx;
    w.disks.vy[i] = s.vy;
    w.disks.w[i] = s.w;
  }
  w.walls.L[0] = L1;
  w.walls.L[1] = L2;
  w.walls.mass[0] = w.walls.mass[1] = 1e30;
  w.contacts.set_skin(0.002);
  w.law.k_n = 2.0e6;
  w.law.k_t = 0.33 * 2.0e6;
  w.law.mu = 0.0;
  return w;
}

}  // namespace ratchet::testing
