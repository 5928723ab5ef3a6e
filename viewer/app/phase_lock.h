// Two engine threads in lock step by cycle phase (the viewer's compare mode):
// each publishes its phase N + k / steps_per_cycle after every step, and
// while the lock is on, a side steps only when it is not ahead of the other
// by more than `slack` cycles. The phases of runs with different time steps
// (dt compared) then stay together in cycles, not in steps. Lock-free: two
// atomics, read and written once per step.
#pragma once

#include <atomic>

namespace ratchet::viewer {

struct PhaseLock {
  std::atomic<bool> on{false};
  std::atomic<double> phase[2] = {0.0, 0.0};
  double slack = 2e-3;  // cycles: about a frame's worth of steps of a 1000-disk run

  void set(int side, double p) { phase[side].store(p, std::memory_order_release); }
  bool may_step(int side) const {
    return !on.load(std::memory_order_acquire) ||
           phase[side].load(std::memory_order_relaxed) <= phase[1 - side].load(std::memory_order_acquire) + slack;
  }
};

}  // namespace ratchet::viewer
