// The threads of the parallel step: a team that stays up between steps, so
// that a step costs no fork and join, with a barrier that spins briefly
// before it sleeps. On a 2-core virtual machine, with two threads spinning, an OpenMP
// parallel region cost ~3.5 us to start and join and an OpenMP barrier
// ~1.6 us, against ~1.1 us for a run of this team and ~0.4 us for its
// barrier; sleeping, 26 and 12.5 us against 3.1 and 2.1 us
// (bench/team_barriers.cpp). A two-thread step at 4000 disks is ~90 us.
//
// Waiting follows OMP_WAIT_POLICY as OpenMP would read it: "active" spins
// until released, "passive" sleeps at once (for machines with fewer free
// cores than threads, e.g. tests run in parallel), unset spins ~0.4 ms
// before it sleeps.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace ratchet {

// A cheap clock for the members' work times (World's share balance): the
// time-stamp counter where there is one (~20 cycles a read; only ratios of
// its counts are used), else the steady clock.
inline std::uint64_t ticks() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// The shares' new fractions of the pairs from their current fractions f
// (summing to 1) and the typical work time per step each took with them:
// share t did f[t] / busy[t] of the pairs per unit of time, so fractions in
// proportion to those rates would take equal times. Moved half way there
// (the timings are noisy), each kept within [1/2, 3/2] of an even share,
// and summing to 1. Unchanged where a time is missing (not positive).
std::vector<double> rebalance_shares(const std::vector<double>& f, const std::vector<double>& busy);

class StepTeam {
 public:
  explicit StepTeam(int size);  // starts size - 1 threads; the caller is member 0
  ~StepTeam();
  StepTeam(const StepTeam&) = delete;
  StepTeam& operator=(const StepTeam&) = delete;
  int size() const { return size_; }
  // Runs fn(t) for every member t, t = 0 on the calling thread, and returns
  // when every member has finished. Not reentrant.
  void run(const std::function<void(int)>& fn);
  // Inside run(): returns when every member has called it (as often).
  void barrier();
  // Inside run(): true for the first member to ask in this run, so work
  // goes to whoever is free first.
  bool claim() { return claim_.fetch_add(1, std::memory_order_relaxed) == 0; }

 private:
  void worker(int t);
  void wait_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen);
  void publish(std::atomic<std::uint32_t>& word, std::uint32_t value);

  int size_ = 1;
  long spins_ = 0;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;  // written before epoch_ moves, read after
  std::atomic<bool> stop_{false};
  // Each on its own cache line: the members write them from different cores.
  alignas(64) std::atomic<std::uint32_t> epoch_{0};  // one more per run()
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> phase_{0};  // one more per completed barrier
  alignas(64) std::atomic<int> sleepers_{0};
  alignas(64) std::atomic<int> claim_{0};
};

}  // namespace ratchet
