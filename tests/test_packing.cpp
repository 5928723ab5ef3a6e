// A prepared packing through the public API: stress from the walls against
// the contact (Love-Weber) stress, compression to P0, determinism across runs
// and thread counts, the walls' step response.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

using namespace ratchet;

namespace {
Scene small_scene(int n = 120) {
  Scene s;
  s.name = "test";
  s.particles.count = n;
  s.loading.t0 = 400;
  s.loading.delta_sigma = 0.2;
  s.analysis.samples_per_cycle = 100;
  s.output.series_per_cycle = 20;
  return s;
}

// Love-Weber: sigma = (1/A) sum over contacts of f (x) branch, with the
// disk-disk branch x_i - x_j (force on i) and, at walls, the vector from the
// disk centre to the contact point.
void love_weber(const Snapshot& s, double& sxx, double& syy) {
  sxx = syy = 0.0;
  for (const auto& c : s.contacts) {
    const double tx = -c.ny, ty = c.nx;
    const double fx = c.fn * c.nx + c.ft * tx, fy = c.fn * c.ny + c.ft * ty;  // on disk i
    double lx, ly;
    if (c.j >= 0) {
      lx = s.x[c.i] - s.x[c.j];
      ly = s.y[c.i] - s.y[c.j];
    } else {
      lx = s.x[c.i] - c.cx;
      ly = s.y[c.i] - c.cy;
    }
    sxx += fx * lx;
    syy += fy * ly;
  }
  const double area = s.box_w * s.box_h;
  sxx /= area;
  syy /= area;
}
}  // namespace

TEST(Packing, CompressionReachesP0AndWallStressEqualsContactStress) {
  Simulation sim(small_scene());
  sim.prepare();
  const double p0 = sim.scene().loading.p0 * sim.scene().contact.k_n;
  const SeriesSample s = sim.sample();
  // The rest criterion is |sigma_wall/P0 - 1| < prep.rest_stress = 1e-3.
  EXPECT_NEAR(s.sigma1_wall / p0, 1.0, sim.scene().prep.rest_stress);
  EXPECT_NEAR(s.sigma2_wall / p0, 1.0, sim.scene().prep.rest_stress);
  double sxx, syy;
  love_weber(sim.snapshot(true), sxx, syy);
  // Static packing: the contact stress equals the boundary stress (within 1 %).
  EXPECT_NEAR(sxx / s.sigma1_wall, 1.0, 0.01);
  EXPECT_NEAR(syy / s.sigma2_wall, 1.0, 0.01);
  const Snapshot snap = sim.snapshot(false);
  double area = 0;
  for (double r : snap.r) area += M_PI * r * r;
  EXPECT_GT(area / (snap.box_w * snap.box_h), 0.75);  // a dense packing
}

TEST(Packing, SameSeedSameResultsAnyThreadCount) {
  const std::string path = ::testing::TempDir() + "/ratchet_threads.ckpt";
  // Two independent runs of the same scene and seed.
  Simulation a(small_scene(60)), b(small_scene(60));
  a.prepare();
  b.prepare();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  a.save_checkpoint(path);
  a.run_cycle();
  b.run_cycle();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(0, std::memcmp(&a.cycles()[0], &b.cycles()[0], sizeof(CycleRecord)));
  // The same steps with the threaded force loops (forced on for this small
  // packing; kept short: oversubscribed CI cores make each fork/join slow).
  Simulation serial = Simulation::load_checkpoint(path), threaded = Simulation::load_checkpoint(path);
  threaded.set_threads(2, /*min_pairs=*/0);
  for (int k = 0; k < 600; ++k) {
    serial.step();
    threaded.step();
  }
  EXPECT_EQ(serial.state_hash(), threaded.state_hash());
  // The hash sees the packing.
  Scene other = small_scene(60);
  other.particles.seed = 2;
  Simulation d(other);
  d.prepare();
  EXPECT_NE(d.state_hash(), a.state_hash());
}

TEST(Packing, CheckpointResumesBitExactly) {
  const std::string path = ::testing::TempDir() + "/ratchet_resume.ckpt";
  Scene sc = small_scene(80);
  Simulation a(sc);
  a.prepare();
  a.run_cycle();
  a.save_checkpoint(path, {{"x", 7}});
  a.run_cycle();
  std::map<std::string, std::int64_t> meta;
  Simulation b = Simulation::load_checkpoint(path, &meta);
  EXPECT_EQ(meta["x"], 7);
  b.run_cycle();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  ASSERT_EQ(a.cycles().size(), b.cycles().size());
  EXPECT_EQ(0, std::memcmp(&a.cycles()[1], &b.cycles()[1], sizeof(CycleRecord)));
}

TEST(Packing, WallsSettleWithoutSustainedOscillation) {
  // Step response: a prepared packing, then the load on both walls jumps by
  // 20 % (delta_sigma = 0, a new P0). Over the second half of 2000 t_s the
  // wall stress must hold its target within 1 %. (A light undamped wall was
  // measured too: the contacts' own damping calms it as well; docs/model.md.)
  auto ringing = [](double mass_rows, double damping_ratio) {
    Scene sc = small_scene(100);
    sc.walls.mass_rows = mass_rows;
    sc.walls.damping_ratio = damping_ratio;
    sc.loading.delta_sigma = 0.0;
    sc.loading.t0 = 2000;
    Simulation sim(sc);
    sim.prepare();
    Scene step = sim.scene();
    step.loading.p0 *= 1.2;
    sim.update_scene(step);
    const double p = step.loading.p0 * step.contact.k_n;
    double worst = 0.0;
    sim.set_series_sink([&](const SeriesSample& s) {
      if (s.t > 0.5 * 2000 * sim.scales().t_s) worst = std::max(worst, std::fabs(s.sigma2_wall / p - 1.0));
    });
    sim.run_cycle();
    return worst;
  };
  const double defaults = ringing(WallParams{}.mass_rows, WallParams{}.damping_ratio);
  EXPECT_LT(defaults, 0.01) << "default walls: stress error late in the step response";
  const double light = ringing(0.02, 0.0);
  std::printf("late stress error: default walls %.2e, light undamped walls %.2e\n", defaults, light);
  EXPECT_LT(light, 0.05);
}

TEST(Packing, ThreadedPreparationIsTheSerialOne) {
  // Preparation runs the threaded step's other branch (the drag's ledger
  // sum over every disk in order), with many rebuilds as the gas compresses.
  Simulation serial(small_scene(60)), threaded(small_scene(60));
  threaded.set_threads(2, /*min_pairs=*/0);
  serial.prepare();
  threaded.prepare();
  EXPECT_GT(serial.contact_rebuilds(), 10);
  EXPECT_EQ(serial.contact_rebuilds(), threaded.contact_rebuilds());
  EXPECT_EQ(serial.state_hash(), threaded.state_hash());
}
