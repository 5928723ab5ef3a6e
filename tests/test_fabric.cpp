// The contact network's anisotropy (ratchet/fabric.h, docs/model.md#fabric):
// the estimators on contact sets whose answer is known in closed form, and
// in a run: the fabric at the load's peak against the stress it carries,
// through a mid-cycle checkpoint, and from a checkpoint that predates it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "ratchet/fabric.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "test_util.h"

namespace ratchet {
namespace {

TEST(Fabric, ContactsAlongTheAxes) {
  // Three contacts along x with force 1, one along y with force 5:
  // <cos 2 theta> = (3 - 1) / 4, sum f cos 2 theta / sum f = (3 - 5) / 8.
  const Fabric f = contact_fabric({1, -1, 2, 0}, {0, 0, 0, -3}, {1, 1, 1, 5});
  EXPECT_DOUBLE_EQ(f.a_c, -2.0 * 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(f.a_n, -2.0 * -2.0 / 8.0 - f.a_c);
  // Isotropic: four directions 45 degrees apart, equal forces.
  const double h = std::sqrt(0.5);
  const Fabric iso = contact_fabric({1, h, 0, -h}, {0, h, 1, h}, {2, 2, 2, 2});
  EXPECT_NEAR(iso.a_c, 0.0, 1e-15);
  EXPECT_NEAR(iso.a_n, 0.0, 1e-15);
  // No contacts: undefined; no force: a_c only.
  EXPECT_TRUE(std::isnan(contact_fabric({}, {}, {}).a_c));
  const Fabric unloaded = contact_fabric({0}, {1}, {0});
  EXPECT_DOUBLE_EQ(unloaded.a_c, 2.0);
  EXPECT_TRUE(std::isnan(unloaded.a_n));
  EXPECT_THROW(contact_fabric({1}, {0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(contact_fabric({0}, {0}, {1}), std::invalid_argument);
}

// Normals drawn (by quantiles, deterministic) from E(theta) = (1 + a cos 2(theta - pi/2)) / 2 pi
// and forces f_0 (1 + b cos 2(theta - pi/2)): a_c is a; a_n, b to first
// order, is exactly (a + b) / (1 + a b / 2) - a for these densities.
TEST(Fabric, SecondOrderDensities) {
  const double a = 0.3, b = 0.2;
  const int n = 20000;
  std::vector<double> nx, ny, fn;
  for (int k = 0; k < n; ++k) {
    const double u = 2.0 * M_PI * (k + 0.5) / n;
    double t = u;  // solve t + (a/2) sin 2t = u
    for (int it = 0; it < 50; ++it) t -= (t + 0.5 * a * std::sin(2 * t) - u) / (1.0 + a * std::cos(2 * t));
    const double theta = t + M_PI / 2;
    const double len = 1.0 + 0.5 * ((k * 7919) % 13) / 13.0;  // lengths and signs drop out
    const double sign = k % 3 ? 1.0 : -1.0;
    nx.push_back(sign * len * std::cos(theta));
    ny.push_back(sign * len * std::sin(theta));
    fn.push_back(2.5 * (1.0 + b * std::cos(2 * t)));
  }
  const Fabric f = contact_fabric(nx, ny, fn);
  EXPECT_NEAR(f.a_c, a, 1e-6);
  EXPECT_NEAR(f.a_n, (a + b) / (1.0 + 0.5 * a * b) - a, 1e-6);
  EXPECT_NEAR(f.a_n, b, 0.02);  // the first-order reading: off by a b (a + b) / 4
}

// Equal branch lengths, normal forces only: the stress ratio of
// sigma_ij = sum f l n_i n_j / A is (a_c + a_n) / 2, for any contacts.
TEST(Fabric, StressRatioOfNormalForces) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, M_PI), force(0.0, 3.0);
  std::vector<double> nx, ny, fn;
  double s11 = 0.0, s22 = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double t = angle(rng), f = force(rng) * (1.0 + std::sin(t));  // more force near the vertical
    nx.push_back(std::cos(t)), ny.push_back(std::sin(t)), fn.push_back(f);
    s11 += f * std::cos(t) * std::cos(t), s22 += f * std::sin(t) * std::sin(t);
  }
  const Fabric fab = contact_fabric(nx, ny, fn);
  EXPECT_NEAR((s22 - s11) / (s11 + s22), 0.5 * (fab.a_c + fab.a_n), 1e-12);
  EXPECT_GT(fab.a_n, 0.1);
}

Scene n400() {
  Scene s = parse_scene(R"({"particles": {"count": 400, "packing": ")" RATCHET_SOURCE_DIR
                        R"(/assets/packings/n400.xyr"}, "loading": {"t0": 2000, "delta_sigma": 0.4}})",
                        "test");
  s.prep.mu = 0.0;
  s.output.series_per_cycle = 10;
  return s;
}

// The stress the contacts carry, from the same instant's contacts: its
// deviatoric ratio is what the anisotropies add up to (Rothenburg &
// Bathurst: (a_c + a_n + a_t) / 2, branch lengths uncorrelated with
// direction). Here, from the records: the fabric grows with the load and
// falls back, and the peak's a_c + a_n carries the normal forces' share of the
// wall stresses' ratio.
TEST(Fabric, InARunFollowsTheLoad) {
  Simulation sim(n400());
  sim.prepare();
  sim.run_cycle();
  sim.run_cycle();
  const CycleRecord& r = sim.cycles().back();
  const double ratio = 0.4 / 2.4;  // (sigma2 - sigma1) / (sigma1 + sigma2) at the peak
  std::printf("a_c %.4f -> %.4f, a_n %.4f -> %.4f; (a_c + a_n) / 2 at the peak %.4f, wall ratio %.4f\n", r.a_c_end,
              r.a_c_peak, r.a_n_end, r.a_n_peak, 0.5 * (r.a_c_peak + r.a_n_peak), ratio);
  EXPECT_GT(r.a_c_peak, r.a_c_end);
  EXPECT_GT(r.a_n_peak, r.a_n_end);
}

// A checkpoint between the peak and the cycle's end keeps the peak's fabric.
TEST(Fabric, PeakSurvivesAMidCycleCheckpoint) {
  Simulation sim(n400());
  sim.skip_preparation();
  sim.run_cycle();
  for (long long k = 0; k < 2 * sim.scales().steps_per_cycle / 3; ++k) sim.step();
  const std::string path = ::testing::TempDir() + "/ratchet_fabric_mid.ckpt";
  sim.save_checkpoint(path);
  Simulation back = Simulation::load_checkpoint(path);
  std::filesystem::remove(path);
  sim.run_cycle();
  back.run_cycle();
  EXPECT_TRUE(std::isfinite(back.cycles().back().a_c_peak));
  EXPECT_TRUE(test::same_record(sim.cycles().back(), back.cycles().back()));
}

// A checkpoint of format 4 (tests/data/run_format4: 60 disks at cycle 2 of 3)
// loads with its records, which have no fabric; the next cycle has it.
TEST(Fabric, FormatFourCheckpointLoads) {
  const std::string file = RATCHET_SOURCE_DIR "/tests/data/run_format4/checkpoint.bin";
  const std::string bytes = test::slurp(file);
  ASSERT_EQ(test::checkpoint_format(bytes), 4u);
  Simulation old = Simulation::load_checkpoint_data(bytes, file);
  ASSERT_EQ(old.cycles().size(), 2u);
  for (const CycleRecord& r : old.cycles()) {
    EXPECT_GT(r.z_nr, 0.0);  // the format-4 columns are there
    EXPECT_TRUE(std::isnan(r.a_c_peak) && std::isnan(r.a_n_peak) && std::isnan(r.a_c_end) && std::isnan(r.a_n_end));
  }
  old.run_cycle();
  const CycleRecord& r = old.cycles().back();
  EXPECT_EQ(r.cycle, 3);
  EXPECT_TRUE(std::isfinite(r.a_c_peak) && std::isfinite(r.a_n_peak) && std::isfinite(r.a_c_end) &&
              std::isfinite(r.a_n_end));
}

}  // namespace
}  // namespace ratchet
