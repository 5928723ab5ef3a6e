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
