// Preparation protocols (docs/model.md#preparation): friction during the
// compression as the control of the solid fraction, the rest at the run's
// friction that follows, and a prepared sample started from exactly as it
// was saved.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

using namespace ratchet;
namespace fs = std::filesystem;

namespace {

Scene small(int count = 200) {
  Scene s;
  s.particles.count = count;
  s.loading.t0 = 400;
  s.loading.cycles = 2;
  s.analysis.samples_per_cycle = 40;
  s.output.series_per_cycle = 20;
  return s;
}

std::string temp(const std::string& name) { return ::testing::TempDir() + "/ratchet_prep_" + name; }

}  // namespace

TEST(Preparation, FrictionlessCompressionIsDenserAndBetterConnected) {
  // Frictional compression jams a packing looser, near the frictional
  // isostatic z = 3; frictionless near z = 4 (d + 1 with d = 2 ... 2d): the
  // direction and the bounds are the physics of jamming, the values ours.
  PackingState st[2];
  const double mus[2] = {0.0, 0.5};
  for (int k = 0; k < 2; ++k) {
    Scene s = small();
    s.prep.mu = mus[k];
    Simulation sim(s);
    sim.prepare();
    st[k] = sim.prepared_state();
  }
  EXPECT_GT(st[0].phi, st[1].phi + 0.01);
  EXPECT_GT(st[0].z_nr, 3.8);
  EXPECT_LT(st[1].z_nr, 3.6);
  EXPECT_GT(st[1].z_nr, 2.9);
  // Without rattlers the coordination can only be higher.
  for (const PackingState& p : st) {
    EXPECT_GE(p.z_nr, p.z);
    EXPECT_GT(p.overlap_mean, 0.0);
    EXPECT_LT(p.overlap_mean, 0.1);
  }
}

TEST(Preparation, AfterTheRestAtTheRunsFrictionEveryContactObeysIt) {
  // Compressed with mu = 0.5, loaded with mu = 0.1: the springs built above
  // 0.1 f_n are truncated in the second rest, not in the first loading step.
  Scene s = small();
  s.prep.mu = 0.5;
  s.contact.mu = 0.1;
  // No contact damping (the preparation's drag on the disks brings them to
  // rest): the snapshot's forces are then the elastic ones the Coulomb
  // bound applies to, exactly.
  s.contact.inv_gamma_n = s.contact.inv_gamma_t = 0.0;
  Simulation sim(s);
  sim.prepare();
  const Snapshot snap = sim.snapshot(true);
  int checked = 0;
  for (const SnapshotContact& c : snap.contacts) {
    if (c.j < 0 || c.fn <= 0) continue;
    EXPECT_LE(std::fabs(c.ft), 0.1 * c.fn * (1 + 1e-12)) << c.i << "-" << c.j;
    ++checked;
  }
  EXPECT_GT(checked, 200);
  EXPECT_EQ(sim.prepared_state().phi, sim.packing_state().phi);
}

TEST(Preparation, APreparedSampleStartsExactlyAsSaved) {
  Scene s = small();
  s.prep.mu = 0.0;
  Simulation direct(s);
  direct.prepare();
  const std::string ckpt = temp("as_prepared.ckpt");
  direct.save_checkpoint(ckpt);
  direct.run_cycle();
  direct.run_cycle();

  Scene t = s;
  t.particles.packing = ckpt;
  t.prep.start = PrepStart::as_prepared;
  Simulation again(t);
  again.prepare();
  EXPECT_EQ(again.prepared_state().phi, direct.prepared_state().phi);
  again.run_cycle();
  again.run_cycle();
  ASSERT_EQ(again.cycles().size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(again.cycles()[k].gamma_p, direct.cycles()[k].gamma_p);
    EXPECT_EQ(again.cycles()[k].m_r, direct.cycles()[k].m_r);
    EXPECT_EQ(again.cycles()[k].work, direct.cycles()[k].work);
  }
  EXPECT_EQ(again.state_hash(), direct.state_hash());

  // The same positions compressed again (the old way) do not give the same run.
  Scene u = s;
  u.particles.packing = ckpt;
  Simulation recompressed(u);
  recompressed.prepare();
  recompressed.run_cycle();
  EXPECT_NE(recompressed.cycles()[0].gamma_p, direct.cycles()[0].gamma_p);
}

TEST(Preparation, AsPreparedRefusesWhatIsNotAPreparedSampleAtThisStress) {
  Scene s = small(60);
  Simulation raw(s);
  const std::string unprepared = temp("unprepared.ckpt");
  raw.save_checkpoint(unprepared);
  Scene t = s;
  t.prep.start = PrepStart::as_prepared;
  t.particles.packing = unprepared;
  try {
    Simulation bad(t);
    FAIL() << "an unprepared checkpoint was taken as prepared";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ratchet prepare"), std::string::npos) << e.what();
  }
  raw.prepare();
  const std::string prepared = temp("prepared.ckpt");
  raw.save_checkpoint(prepared);
  t.particles.packing = prepared;
  t.loading.p0 = 2 * s.loading.p0;
  try {
    Simulation bad(t);
    FAIL() << "a sample prepared at another P0 was taken as prepared";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("P0"), std::string::npos) << e.what();
  }
  // Without a packing, or with a text packing, as_prepared has nothing to start from.
  Scene none = s;
  none.prep.start = PrepStart::as_prepared;
  EXPECT_THROW(validate(none), SceneError);
}

TEST(Preparation, PrepMuIsValidated) {
  Scene s = small(60);
  s.prep.mu = -0.5;
  EXPECT_THROW(validate(s), SceneError);
  s.prep.mu = -1.0;  // the default: contact.mu
  EXPECT_NO_THROW(validate(s));
  s.prep.mu = 0.0;
  EXPECT_NO_THROW(validate(s));
}

TEST(Preparation, SolidFractionWithTheOverlapsCountedOnce) {
  // Two overlapping disks: phi counts the lens twice, phi_net once; the lens
  // of two circles of radius R at distance d is 2 R^2 acos(d / 2R) - (d/2) sqrt(4R^2 - d^2).
  const std::string path = temp("two.xyr");
  {
    std::ofstream f(path);
    f << "box 1 1\n0.5 0.5 0.1\n0.68 0.5 0.1\n";
  }
  Scene s;
  s.particles.count = 2;
  s.particles.packing = path;
  s.loading.t0 = 50;
  s.analysis.samples_per_cycle = 20;
  s.output.series_per_cycle = 10;
  Simulation sim(s);
  sim.skip_preparation();
  sim.step();  // the first force evaluation marks the contact touching
  const Snapshot snap = sim.snapshot(false);
  const double R = 0.1, d = std::hypot(snap.x[1] - snap.x[0], snap.y[1] - snap.y[0]);
  ASSERT_LT(d, 2 * R);
  const double lens = 2 * R * R * std::acos(d / (2 * R)) - 0.5 * d * std::sqrt(4 * R * R - d * d);
  const PackingState st = sim.packing_state();
  const double box = snap.box_w * snap.box_h;
  EXPECT_NEAR(st.phi, 2 * M_PI * R * R / box, 1e-14);
  EXPECT_NEAR(st.phi - st.phi_net, lens / box, 1e-12 * st.phi);
  EXPECT_NEAR(st.overlap_mean, (2 * R - d) / R, 1e-12);
  EXPECT_EQ(st.z, 1.0);
}

TEST(Preparation, ASolidFractionAskedForIsReachedByChoosingTheFriction) {
  Scene base = small();
  base.prep.mu = 0.0;
  Simulation dense(base);
  dense.prepare();
  base.prep.mu = 0.5;
  Simulation loose(base);
  loose.prepare();
  const double hi = dense.prepared_state().phi, lo = loose.prepared_state().phi;
  ASSERT_GT(hi - lo, 0.01);
  Scene s = small();
  s.prep.phi_target = 0.5 * (hi + lo);
  s.prep.phi_tolerance = 0.002;
  Simulation sim(s);
  sim.prepare();
  EXPECT_NEAR(sim.prepared_state().phi, s.prep.phi_target, s.prep.phi_tolerance);
  const double chosen = sim.scene().prep.mu;
  EXPECT_GT(chosen, 0.0);
  EXPECT_LT(chosen, 1.0);
  EXPECT_EQ(sim.scene().prep.phi_target, s.prep.phi_target);
  // The friction it chose prepares the same sample without a target.
  Scene again = small();
  again.prep.mu = chosen;
  Simulation same(again);
  same.prepare();
  EXPECT_EQ(same.state_hash(), sim.state_hash());
  // Beyond the densest: refused, naming the range.
  s.prep.phi_target = hi + 0.05;
  Simulation too_dense(s);
  try {
    too_dense.prepare();
    FAIL() << "an unreachable solid fraction was accepted";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("above the densest"), std::string::npos) << e.what();
  }
}
