// Snapshot: an immutable copy of what a view or a file writer needs of the
// simulation at one instant. Plain arrays, no engine internals; produced by
// Simulation::snapshot(), consumed by VTK writers and the renderer.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ratchet/ratchet_contacts.h"

namespace ratchet {

struct VortexCells;  // ratchet/vortex.h

struct SnapshotContact {
  int i = 0, j = 0;          // disk indices (j < 0: a wall, -1 left, -2 bottom, -3 right, -4 top)
  double fn = 0.0;           // normal force magnitude (elastic + viscous), N
  double ft = 0.0;           // tangential force along t = (-n_y, n_x), N
  double nx = 0.0, ny = 0.0; // unit normal, from j to i
  double cx = 0.0, cy = 0.0; // contact point
  bool sliding = false;      // |f_t| = mu f_n
};

// The paper's contact picture: over the last completed cycle, the
// displacement of the material point of each disk that sat at the contact
// point at the cycle's start, minus the contact point's own displacement.
struct EmbeddedContactDisplacement {
  int i = 0, j = 0;
  double cx = 0.0, cy = 0.0;    // contact point at the cycle's start
  double six = 0.0, siy = 0.0;  // s_i = displacement of i's embedded point minus that of the contact point
  double sjx = 0.0, sjy = 0.0;
};

struct Snapshot {
  double time = 0.0;         // s, since the start of cyclic loading (negative during preparation)
  double time_s = 0.0;       // t_s, the time unit
  int cycle = 0;             // completed loading cycles
  int phase = 0;             // 0 preparation, 1 cyclic loading
  double box_w = 0.0, box_h = 0.0;  // L1, L2: the box is [0, L1] x [0, L2]
  double sigma1 = 0.0, sigma2 = 0.0;  // applied wall stresses, N/m
  double sigma1_wall = 0.0, sigma2_wall = 0.0;  // measured: the disks' force on the wall / its length
  double p0 = 0.0;                    // the confining pressure P0, N/m (the unit of the stress labels)
  std::vector<double> x, y, r, phi;   // disk centres, radii, rotation angles
  std::vector<double> vx, vy, omega;  // velocities
  std::vector<int> z;                 // contacts per disk
  // Per-cycle displacement of each disk centre over the last completed cycle
  // (empty unless fields are on).
  std::vector<double> dx, dy;
  // The rattlers of that cycle (ratchet/rattlers.h), 1 per rattler; empty
  // before the first cycle ends. Kinematic views leave them out.
  std::vector<std::uint8_t> rattler;
  std::vector<SnapshotContact> contacts;
  // The contact picture of the last completed cycle (empty unless
  // output.contact_displacements is on).
  std::vector<EmbeddedContactDisplacement> embedded;
  // The whole-cycle contacts that slid over the last completed cycle, with
  // their ages (ratchet/ratchet_contacts.h); those of age >= ratchet_cycles
  // are the ratchet contacts.
  std::vector<RatchetContact> ratchet;
  int ratchet_cycles = 3;
  // The vortex cells of dx, dy with their tracking ids, when the producer
  // tracked them (the viewer's engine thread); null otherwise, and a view
  // that needs them finds them itself (untracked).
  std::shared_ptr<const VortexCells> vortex;
};

}  // namespace ratchet
