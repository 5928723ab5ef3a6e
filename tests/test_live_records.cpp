// Per-cycle records switched on while a cycle runs (the viewer's "vortex"
// and "contact picture" toggles, `--set` on a resume) start with the next
// cycle: the cycle in progress reports nothing rather than a displacement from
// an undefined start or a ledger missing its first half.
#include <gtest/gtest.h>

#include <cmath>

#include "ratchet/simulation.h"

using namespace ratchet;

namespace {
Scene small_scene() {
  Scene s;
  s.name = "live";
  s.particles.count = 60;
  s.loading.t0 = 400;
  s.loading.delta_sigma = 0.2;
  s.analysis.samples_per_cycle = 100;
  s.output.series_per_cycle = 20;
  s.output.energy = false;
  return s;
}
}  // namespace

TEST(LiveRecords, SwitchedOnMidCycleStartWithTheNextCycle) {
  Simulation sim(small_scene());
  sim.prepare();
  sim.run_cycle();
  for (long long k = 0; k < sim.scales().steps_per_cycle / 2; ++k) sim.step();
  Scene on = sim.scene();
  on.output.fields = true;
  on.output.contact_displacements = true;
  on.output.energy = true;
  sim.update_scene(on);
  sim.run_cycle();  // the cycle that was half over
  Snapshot s = sim.snapshot();
  EXPECT_TRUE(s.dx.empty()) << "a displacement field from a start that was never recorded";
  EXPECT_TRUE(s.embedded.empty());
  EXPECT_EQ(sim.cycles().back().work, 0.0) << "a ledger missing the first half of its cycle";
  EXPECT_EQ(sim.cycles().back().friction, 0.0);

  sim.run_cycle();  // a whole cycle with everything on
  s = sim.snapshot();
  ASSERT_EQ(s.dx.size(), s.x.size());
  EXPECT_FALSE(s.embedded.empty());
  const CycleRecord& r = sim.cycles().back();
  EXPECT_GT(r.work, 0.0);
  // The ledger of a full cycle closes (the test_packing bound is 1e-3 of the dissipation).
  EXPECT_LT(std::abs(r.imbalance), 1e-2 * (r.friction + r.viscous));
}

TEST(LiveRecords, SwitchedOffThenOnDoesNotReuseAnOldStart) {
  Scene sc = small_scene();
  sc.output.fields = true;
  Simulation sim(sc);
  sim.prepare();
  sim.run_cycle();
  Scene off = sim.scene();
  off.output.fields = false;
  sim.update_scene(off);
  sim.run_cycle();  // without a record: the snapshot must not show cycle 1's field as the latest
  EXPECT_TRUE(sim.snapshot().dx.empty());
  for (long long k = 0; k < sim.scales().steps_per_cycle / 3; ++k) sim.step();
  sim.update_scene(sc);  // back on, mid-cycle: the start of cycle 1 must not be used
  sim.run_cycle();
  EXPECT_TRUE(sim.snapshot().dx.empty()) << "the field was computed from a stale start";
  sim.run_cycle();
  EXPECT_EQ(sim.snapshot().dx.size(), sim.snapshot().x.size());
}
