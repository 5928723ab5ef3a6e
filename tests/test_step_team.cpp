// The parallel step's team (engine/src/step_team.h): every member runs each
// job once, a barrier separates what members write before it from what they
// read after it, one member wins each claim, and the team comes and goes
// cleanly, with spinning and with sleeping waits.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "step_team.h"

using namespace ratchet;

namespace {
void exercise(int size) {
  StepTeam team(size);
  ASSERT_EQ(team.size(), size);
  std::vector<long long> slot(size, -1);
  std::vector<int> runs(size, 0);
  std::atomic<int> claims{0};
  std::atomic<bool> all_seen{true};
  for (int job = 0; job < 300; ++job) {
    team.run([&](int t) {
      ++runs[t];  // each member its own slot: a second run of t would race (TSan) and miscount
      slot[t] = static_cast<long long>(job) * 100 + t;
      team.barrier();
      // Every member's write of this job is visible after the barrier.
      for (int u = 0; u < size; ++u)
        if (slot[u] != static_cast<long long>(job) * 100 + u) all_seen = false;
      team.barrier();  // nobody writes the next job's value before all have read
      if (team.claim()) claims.fetch_add(1);
    });
    ASSERT_TRUE(all_seen.load()) << "job " << job;
  }
  for (int t = 0; t < size; ++t) EXPECT_EQ(runs[t], 300) << "member " << t;
  EXPECT_EQ(claims.load(), 300);  // one claim per run
}

struct Policy {
  explicit Policy(const char* p) {
    const char* old = std::getenv("OMP_WAIT_POLICY");
    had = old != nullptr;
    if (had) saved = old;
    setenv("OMP_WAIT_POLICY", p, 1);
  }
  ~Policy() {
    if (had) setenv("OMP_WAIT_POLICY", saved.c_str(), 1);
    else unsetenv("OMP_WAIT_POLICY");
  }
  bool had = false;
  std::string saved;
};
}  // namespace

TEST(StepTeam, SleepingWaitsRunEveryJobOnEveryMember) {
  Policy p("passive");
  for (int size : {1, 2, 3}) exercise(size);
}

TEST(StepTeam, SpinningWaitsRunEveryJobOnEveryMember) {
  Policy p("");  // unset-like: spins a while, then sleeps
  exercise(2);
}

// The share balance's rule: fractions in proportion to each share's pairs
// per unit of time, moved half way, kept within [1/2, 3/2] of an even share.
TEST(StepTeam, RebalanceSharesMovesHalfWayToEqualTimes) {
  auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t t = 0; t < a.size(); ++t) EXPECT_NEAR(a[t], b[t], 1e-12) << "share " << t;
  };
  // Equal times: nothing to move.
  near(rebalance_shares({0.5, 0.5}, {7.0, 7.0}), {0.5, 0.5});
  near(rebalance_shares({0.3, 0.7}, {2.0, 2.0}), {0.3, 0.7});
  // Share 0 took 1.1, share 1 0.9 with half the pairs each: rates 0.5/1.1
  // and 0.5/0.9, so equal times at 0.45 / 0.55; half way: 0.475 / 0.525.
  near(rebalance_shares({0.5, 0.5}, {1.1, 0.9}), {0.475, 0.525});
  // Repeated with times that follow the fractions (time = fraction / speed),
  // the fractions converge to equal times.
  std::vector<double> f{0.5, 0.5};
  const double speed[2] = {1.0, 1.5};
  for (int k = 0; k < 40; ++k) f = rebalance_shares(f, {f[0] / speed[0], f[1] / speed[1]});
  near(f, {0.4, 0.6});
  // Far off: clamped to [0.25, 0.75] for two shares, still summing to 1.
  near(rebalance_shares({0.3, 0.7}, {10.0, 1.0}), {0.25, 0.75});
  // Three shares sum to 1.
  const std::vector<double> g = rebalance_shares({1.0 / 3, 1.0 / 3, 1.0 / 3}, {1.0, 2.0, 3.0});
  EXPECT_NEAR(g[0] + g[1] + g[2], 1.0, 1e-15);
  EXPECT_GT(g[0], g[1]);
  EXPECT_GT(g[1], g[2]);
  // A missing time (a member that logged no step) leaves the fractions alone.
  near(rebalance_shares({0.4, 0.6}, {0.0, 1.0}), {0.4, 0.6});
}
