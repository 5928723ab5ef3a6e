// Failure detection for a running World: what a run must stop on, with a
// message naming the disk (or wall), the step and the quantity that failed.
// Called every ~t_s of simulated time (Simulation), so a blow-up is caught
// while its cause is still visible rather than after it has become a NaN.
// O(N) per call, plus O(contacts) when the pair scan could fail (at the
// first call after each contact-list rebuild, and whenever the disks have
// moved too far for the bound in run_checks.cpp); no allocation.
#pragma once

#include "world.h"

namespace ratchet {

struct RunLimits {
  // Kinetic energy (disks and walls) above this is a blow-up, J. Simulation
  // sets N P0 R_mean^2: the work of the confining stress moving every disk by
  // its own radius (a quasi-static run stays ~1e-4 of it even in collapse;
  // see docs/accuracy.md, "Hard cases").
  double kinetic_max = 0.0;  // 0 = not checked
};

// Throws RunError (ratchet/simulation.h) for, in this order of checks:
//  - a wall with a non-finite or non-positive position, velocity or force;
//  - a disk with a non-finite position, velocity, angular velocity, force or
//    torque, or whose centre is outside the box (pushed through a wall);
//  - two disks overlapping by more than the smaller radius (one pushed
//    through the other: the area law's force saturates there, so the model
//    no longer holds them apart);
//  - kinetic energy above limits.kinetic_max.
// `phase` prefixes the message ("preparation", "cyclic loading").
// verdict_first = false skips the cheap verdict that passing runs stop at
// (the verdicts and messages are the same; tests compare the two paths).
void check_world(const World& w, const char* phase, const RunLimits& limits, bool verdict_first = true);

// For input packings: the first pair (i < j) overlapping by more than the
// smaller radius, as {i, j}, or {-1, -1}.
struct DeepPair {
  int i = -1, j = -1;
  double overlap = 0.0;  // r_i + r_j - d
};
DeepPair deepest_overlap(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r);

}  // namespace ratchet
