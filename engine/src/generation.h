// The disks of a scene before anything runs (docs/model.md §7.1): radii drawn
// from the seed on a loose grid, or a packing file's or checkpoint's
// positions; and the engine's internal order of them.
#pragma once

#include <vector>

#include "ratchet/scene.h"

namespace ratchet {

struct Packing {
  std::vector<double> x, y, r;
  double w = 0.0, h = 0.0;
};

// The scene's disks: particles.packing when set, else the loose grid.
Packing initial_packing(const ParticleParams& p);

// The internal order of integration.disk_order = spatial: the disks sorted
// by the Morton code of their centre on a 2^16 x 2^16 grid of square cells
// over the box, ties (never in practice) in input order. Contiguous indices
// are then close in space: the pair loop's reads of both disks stay in cache
// and a thread's contiguous share of disks is a compact region. Depends on
// the positions only: the same for every thread count and machine.
std::vector<int> spatial_order(const Packing& k);

}  // namespace ratchet
