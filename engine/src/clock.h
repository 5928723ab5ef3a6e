// The World's time step and time: the one place either is kept (the
// integrators, the contact laws and the ledger read dt here; Simulation
// reads the time here). Time runs in one of two ways, both advanced by
// tick() at the end of World::step:
//   summed (the preparation): time += dt per step, because its stages end
//     when the packing comes to rest, not at a step known in advance;
//   counted (the cyclic loading): time = n dt after the loading's n-th step,
//     exactly, so that cycle c ends at c * steps_per_cycle * dt whatever the
//     rounding of a running sum (the state hashes depend on it).
#pragma once

#include <cstdint>

namespace ratchet {

struct Clock {
  double dt = 0.0;    // s
  double time = 0.0;  // s
  bool counted = false;  // summed until the loading starts counting
  std::int64_t count = 0;  // counted: the steps since time 0

  // Counted from step n on (time itself is left as it is: a checkpoint
  // restores it as saved, and the next tick gives (n + 1) dt).
  void count_from(std::int64_t n) {
    counted = true;
    count = n;
  }
  void tick() {
    if (counted) time = static_cast<double>(++count) * dt;
    else time += dt;
  }
};

}  // namespace ratchet
