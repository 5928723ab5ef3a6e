// The clock (engine/src/clock.h): the preparation's time is the running sum
// of its steps, the loading's n dt exactly after its n-th step, also across
// a checkpoint and a change of the period.
#include <gtest/gtest.h>

#include <cstdint>

#include "clock.h"
#include "ratchet/simulation.h"

using namespace ratchet;

namespace {
Scene small_scene() {
  Scene s;
  s.name = "clock";
  s.particles.count = 60;
  s.loading.t0 = 300;
  s.analysis.samples_per_cycle = 60;
  s.output.series_per_cycle = 20;
  s.output.energy = false;
  return s;
}
}  // namespace

TEST(Clock, SumsOrCountsItsSteps) {
  Clock summed, counted;
  summed.dt = counted.dt = 0.1;
  counted.count_from(0);
  double sum = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    summed.tick();
    counted.tick();
    sum += 0.1;
    EXPECT_EQ(summed.time, sum);
    EXPECT_EQ(counted.time, static_cast<double>(k) * 0.1);
  }
  EXPECT_NE(summed.time, counted.time) << "the running sum rounds away from 1000 dt";
  // Counting from step n leaves the time as it was until the next tick.
  counted.time = 5.0;
  counted.count_from(7);
  EXPECT_EQ(counted.time, 5.0);
  counted.tick();
  EXPECT_EQ(counted.time, 8 * 0.1);
}

TEST(Clock, TheLoadingsTimeIsItsStepCountTimesDt) {
  Simulation sim(small_scene());
  sim.prepare();
  EXPECT_EQ(sim.time(), 0.0);
  const double dt = sim.scales().dt;
  const long long spc = sim.scales().steps_per_cycle;
  sim.run_cycle();
  EXPECT_EQ(sim.time(), static_cast<double>(spc) * dt);
  EXPECT_EQ(sim.cycles().back().t, static_cast<double>(spc) * dt);
  for (long long k = 0; k < spc / 3; ++k) sim.step();
  const std::int64_t n = spc + spc / 3;
  EXPECT_EQ(sim.time(), static_cast<double>(n) * dt);

  // A checkpoint mid-cycle continues the count.
  const std::string path = ::testing::TempDir() + "/ratchet_clock_mid_cycle.bin";
  sim.save_checkpoint(path);
  Simulation back = Simulation::load_checkpoint(path);
  EXPECT_EQ(back.time(), sim.time());
  back.step();
  sim.step();
  EXPECT_EQ(back.time(), static_cast<double>(n + 1) * dt);
  EXPECT_EQ(back.time(), sim.time());
  EXPECT_EQ(back.state_hash(), sim.state_hash());

  // A new period restarts the cycle: the count is that of whole cycles of it.
  Scene longer = sim.scene();
  longer.loading.t0 = 450;
  sim.update_scene(longer);
  const double dt2 = sim.scales().dt;
  const long long spc2 = sim.scales().steps_per_cycle;
  ASSERT_NE(spc2, spc);
  sim.step();
  EXPECT_EQ(sim.time(), static_cast<double>(1 * spc2 + 1) * dt2);
}
