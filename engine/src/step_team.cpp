#include "step_team.h"

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace ratchet {

namespace {
long spins_from_environment() {
  const char* p = std::getenv("OMP_WAIT_POLICY");
  if (p && (std::strcmp(p, "active") == 0 || std::strcmp(p, "ACTIVE") == 0)) return LONG_MAX;
  if (p && (std::strcmp(p, "passive") == 0 || std::strcmp(p, "PASSIVE") == 0)) return 0;
  return 20000;  // pauses of ~20 ns here: ~0.4 ms, far above a step's wait, far below a frame
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}
}  // namespace

StepTeam::StepTeam(int size) : size_(size < 1 ? 1 : size), spins_(spins_from_environment()) {
  threads_.reserve(size_ - 1);
  for (int t = 1; t < size_; ++t) threads_.emplace_back([this, t] { worker(t); });
}

StepTeam::~StepTeam() {
  stop_.store(true, std::memory_order_relaxed);
  publish(epoch_, epoch_.load(std::memory_order_relaxed) + 1);
  for (std::thread& th : threads_) th.join();
}

// A sleeper counts itself before it reads the word again, and a publisher
// stores the word before it reads the count (both sequentially consistent):
// either the publisher sees the sleeper and wakes it, or the sleeper sees
// the new value and does not sleep.
void StepTeam::publish(std::atomic<std::uint32_t>& word, std::uint32_t value) {
  word.store(value, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) > 0) word.notify_all();
}

void StepTeam::wait_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen) {
  for (long k = 0; k < spins_; ++k) {
    if (word.load(std::memory_order_acquire) != seen) return;
    cpu_relax();
  }
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  while (word.load(std::memory_order_seq_cst) == seen) word.wait(seen, std::memory_order_seq_cst);
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
}

void StepTeam::run(const std::function<void(int)>& fn) {
  if (size_ == 1) {
    claim_.store(0, std::memory_order_relaxed);
    fn(0);
    return;
  }
  job_ = &fn;
  claim_.store(0, std::memory_order_relaxed);
  publish(epoch_, epoch_.load(std::memory_order_relaxed) + 1);
  fn(0);
  barrier();  // every member done: fn and job_ may go
}

void StepTeam::barrier() {
  if (size_ == 1) return;
  // The phase is read before arriving: the last arrival moves it on, and
  // resets the count before it does, so nobody leaves before the reset.
  const std::uint32_t ph = phase_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == size_ - 1) {
    arrived_.store(0, std::memory_order_relaxed);
    publish(phase_, ph + 1);
  } else {
    wait_change(phase_, ph);
  }
}

void StepTeam::worker(int t) {
  std::uint32_t seen = 0;
  for (;;) {
    wait_change(epoch_, seen);
    seen = epoch_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_relaxed)) return;
    (*job_)(t);
    barrier();
  }
}

std::vector<double> rebalance_shares(const std::vector<double>& f, const std::vector<double>& busy) {
  const std::size_t T = f.size();
  if (T == 0 || busy.size() != T) return f;
  double rate_sum = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    if (!(busy[t] > 0.0) || !(f[t] > 0.0)) return f;
    rate_sum += f[t] / busy[t];
  }
  std::vector<double> g(T);
  double sum = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    const double aim = (f[t] / busy[t]) / rate_sum;
    g[t] = std::clamp(0.5 * (f[t] + aim), 0.5 / static_cast<double>(T), 1.5 / static_cast<double>(T));
    sum += g[t];
  }
  for (double& x : g) x /= sum;
  return g;
}

}  // namespace ratchet
