// Ratchet contacts (docs/model.md §8.10) on constructed cases, where the slip
// of every contact over every cycle is known: the tracker's counts and ages,
// its sign convention against rolling, its friction-work estimate; then in a
// run, its estimate against the energy ledger's friction and its state
// through a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/binary.h"
#include "observe/ratchet_contacts.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "ratchet/vortex.h"
#include "test_util.h"
#include "world_fixture.h"

namespace ratchet {
namespace {

// Field by field (bitwise: NaN equals NaN), the padding after `cycle` left out.
using test::same_record;

// Four disks of radius R in two touching pairs (0, 1) and (2, 3), each pair
// along x (n from j to i is -x for i left of j, t = (-n_y, n_x) = (0, -1)).
struct Rig {
  static constexpr double R = 0.01, gap = 1.9 * R;  // centre distance: overlap 0.1 R
  Disks d;
  ContactList c;
  RatchetTracker tracker;
  RatchetTracker::Law law{TangentialLaw::classic, 1000.0};
  Rig() {
    d.resize(4);
    for (int k = 0; k < 4; ++k) d.r[k] = R;
    d.x = {0.0, gap, 1.0, 1.0 + gap};
    d.y = {0.0, 0.0, 0.0, 0.0};
    for (int k : {0, 2}) {
      Pair p;
      p.i = k, p.j = k + 1, p.touching = 1;
      c.pairs.push_back(p);
    }
  }
  // One cycle of `samples` samples in which disk i of each pair moves along
  // y by dy[pair] in equal steps (the pair's partner stays put, the springs
  // do not change: everything slides).
  RatchetStats cycle(double dy0, double dy1, int samples = 8, double slip_min = 1e-9, int K = 3) {
    y_start[0] = d.y[0], y_start[1] = d.y[2];
    tracker.begin_cycle(d, c, law);
    for (int s = 0; s < samples; ++s) {
      d.y[0] += dy0 / samples;
      d.y[2] += dy1 / samples;
      tracker.sample(d, c, law);
    }
    return tracker.end_cycle(d, slip_min, K);
  }
  // The exact slip of pair p over the last cycle: disk i moved along y from
  // y0 to y1 past a fixed j, the tangent turning with the centre line:
  // -int gap / sqrt(gap^2 + y^2) dy.
  double y_start[2] = {0.0, 0.0};
  double exact_slip(int pair) const {
    const double y1 = d.y[2 * pair];
    return -gap * (std::asinh(y1 / gap) - std::asinh(y_start[pair] / gap));
  }
  const RatchetContact* find(int i) const {
    for (const RatchetContact& r : tracker.last())
      if (r.i == i) return &r;
    return nullptr;
  }
};

// Disk i moving by +dy relative to j moves its surface at the contact by
// dy along y = -t: a slip of about -dy along t (exactly: exact_slip). The
// midpoint rule over 8 samples a cycle is exact to (dy/8 / gap)^2 of it.
TEST(RatchetContacts, SameWayEveryCycleAgesAlternatingDoesNot) {
  Rig g;
  const double d = 1e-5;
  for (int n = 1; n <= 6; ++n) {
    const RatchetStats st = g.cycle(d, n % 2 ? d : -d);
    const RatchetContact* a = g.find(0);
    const RatchetContact* b = g.find(2);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->slip, g.exact_slip(0), 1e-9 * d);
    EXPECT_NEAR(b->slip, g.exact_slip(1), 1e-9 * d);
    EXPECT_NEAR(a->slip, -d, 1e-5 * d);  // the centre line turns by at most 6 d / gap = 3e-3 rad
    EXPECT_NEAR(b->slip, n % 2 ? -d : d, 1e-5 * d);
    EXPECT_EQ(a->age, n);  // same way n cycles in a row
    EXPECT_EQ(b->age, 1);  // the previous cycle went the other way
    EXPECT_EQ(st.count, n >= 3 ? 1 : 0);
    EXPECT_DOUBLE_EQ(st.mean_age, n >= 3 ? n : 0.0);
  }
}

// A cycle without a slip above the threshold ends the run; so does a cycle
// in which the contact opened.
TEST(RatchetContacts, RunEndsOnAStillCycleOrAnOpenContact) {
  Rig g;
  const double d = 1e-5;
  for (int n = 0; n < 3; ++n) g.cycle(d, d);
  EXPECT_EQ(g.find(0)->age, 3);
  g.cycle(1e-12, d);  // pair 0 below slip_min = 1e-9
  EXPECT_EQ(g.find(0), nullptr);
  EXPECT_EQ(g.find(2)->age, 4);
  g.cycle(d, d);
  EXPECT_EQ(g.find(0)->age, 1);
  // Pair (2, 3) open at one sample in the middle of the cycle.
  g.tracker.begin_cycle(g.d, g.c, g.law);
  for (int s = 0; s < 8; ++s) {
    g.d.y[0] += d / 8;
    g.d.y[2] += d / 8;
    g.c.pairs[1].touching = s != 4;
    g.tracker.sample(g.d, g.c, g.law);
  }
  g.tracker.end_cycle(g.d, 1e-9, 3);
  EXPECT_EQ(g.find(0)->age, 2);
  EXPECT_EQ(g.find(2), nullptr);
}

// Rolling without slip (the surfaces move together): disk 0 turns about
// disk 1 with its centre moving along t by ds and its rotation ds / a_i,
// so that v_t = v.t - a_i w_i = 0 (docs/model.md §3.3): no slip, no work.
TEST(RatchetContacts, RollingIsNoSlip) {
  Rig g;
  const double ds = 1e-6, a_i = 0.5 * Rig::gap;  // equal disks: the chord halfway
  g.tracker.begin_cycle(g.d, g.c, g.law);
  g.c.pairs[0].xi = 1e-4;  // a loaded spring: a slip would do work against k_t xi
  for (int s = 0; s < 10; ++s) {
    g.d.y[0] -= ds;  // along t = (0, -1)
    g.d.phi[0] += ds / a_i;
    g.tracker.sample(g.d, g.c, g.law);
  }
  // The spring at the first sample jumped by 1e-4 without a displacement:
  // that jump slid (|slid| = 1e-4); afterwards nothing.
  const RatchetStats st = g.tracker.end_cycle(g.d, 1e-9, 3);
  const RatchetContact* a = g.find(0);
  ASSERT_TRUE(a);
  // slip = u - (xi_end - xi_0) = (~0) - 1e-4; the rolling part cancels to
  // second order in the small turn (10 steps of 1e-4 rad about a moving chord).
  EXPECT_NEAR(a->slip, -1e-4, 1e-9);
  EXPECT_NEAR(a->dissipation, 1000.0 * 0.5 * 1e-4 * 1e-4, 1e-12);
  EXPECT_NEAR(st.friction_estimate, a->dissipation, 1e-15);
}

// The work estimate: k_t |xi| |slip| at a constant spring; the share of a
// ratchet contact against one of three times its work.
TEST(RatchetContacts, DissipationShare) {
  Rig g;
  g.c.pairs[0].xi = 2e-4;
  g.c.pairs[1].xi = -2e-4;
  const double d = 1e-5;
  RatchetStats st;
  for (int n = 0; n < 3; ++n) st = g.cycle(d, (n % 2 ? 3 : -3) * d);
  const double w0 = 1000.0 * 2e-4 * std::fabs(g.exact_slip(0)), w1 = 1000.0 * 2e-4 * std::fabs(g.exact_slip(1));
  // The midpoint rule: exact to (3 d / 8 / gap)^2 = 4e-8 of it.
  EXPECT_NEAR(g.find(0)->dissipation, w0, 1e-7 * w0);
  EXPECT_NEAR(g.find(2)->dissipation, w1, 1e-7 * w1);
  EXPECT_EQ(st.count, 1);
  EXPECT_NEAR(st.dissipation_share, w0 / (w0 + w1), 1e-7);
  EXPECT_NEAR(st.dissipation_share, 0.25, 1e-4);
}

// The tracker's state through its own serialization, mid-cycle.
TEST(RatchetContacts, SavedMidCycleContinuesIdentically) {
  Rig g;
  for (int n = 0; n < 2; ++n) g.cycle(1e-5, 1e-5);
  g.tracker.begin_cycle(g.d, g.c, g.law);
  g.d.y[0] += 3e-6;
  g.tracker.sample(g.d, g.c, g.law);
  BinaryWriter w;
  g.tracker.save(w);
  RatchetTracker back;
  BinaryReader r(w.buf, "test");
  back.load(r, g.d.size());
  EXPECT_EQ(r.pos(), w.buf.size());
  g.d.y[0] += 7e-6;
  g.tracker.sample(g.d, g.c, g.law);
  back.sample(g.d, g.c, g.law);
  const RatchetStats a = g.tracker.end_cycle(g.d, 1e-9, 3), b = back.end_cycle(g.d, 1e-9, 3);
  EXPECT_EQ(a.count, 1);
  EXPECT_EQ(b.count, a.count);
  ASSERT_EQ(back.last().size(), g.tracker.last().size());
  EXPECT_EQ(back.last()[0].slip, g.tracker.last()[0].slip);
  EXPECT_EQ(back.last()[0].age, 3);
}

// Inside a cell or on its rim: the node under the point or one of its eight neighbours.
TEST(RatchetContacts, FractionAtCells) {
  VortexCells cells;
  cells.nx = cells.ny = 10;
  cells.hx = cells.hy = 0.1;
  cells.label.assign(100, -1);
  cells.label[5 * 10 + 5] = 0;  // node (5, 5): [0.5, 0.6)^2
  const std::vector<double> x = {0.55, 0.45, 0.35, 0.65, 0.05}, y = {0.55, 0.45, 0.55, 0.65, 0.95};
  EXPECT_DOUBLE_EQ(fraction_at_cells(cells, x, y), 3.0 / 5.0);
  EXPECT_TRUE(std::isnan(fraction_at_cells(cells, {}, {})));
}

// Against the force loop's own ledger: disk 0 pressed on disk 1 (fixed)
// and driven along the tangent by y0(t) = A sin(2 pi t / T) (kinematically:
// position and velocity set each step, the forces computed there), so that
// the contact sticks near the turning points and slides between. The
// ledger sums |f_t^e slip| every step; the tracker, 400 samples a cycle. Both
// laws. The drive's amplitude is 40 times the spring's reach mu f_n / k_t,
// small enough (mu = 0.01: A = 2e-3 R) that the overlap, hence f_n, stays
// constant to 1e-4 while the disk moves sideways.
TEST(RatchetContacts, WorkEstimateAgainstLedger) {
  for (TangentialLaw tl : {TangentialLaw::classic, TangentialLaw::objective}) {
    SCOPED_TRACE(to_string(tl));
    const double R = 0.01, gap = 1.98 * R;
    World w = testing::make_world({{0.5, 0.5, R}, {0.5 + gap, 0.5, R}}, 1.0, 1.0);
    w.law.mu = 0.01;
    w.law.law = tl;
    w.ledger = true;
    w.start(Integrator::verlet, 1e-6);
    w.compute_forces();
    const double fn = w.contacts.pairs.at(0).fn;
    const double A = 40.0 * w.law.mu * fn / w.law.k_t;
    const int steps = 40000, every = 100;
    const double dt = w.clock.dt, T = steps * dt;
    RatchetTracker tr;
    const RatchetTracker::Law law{tl, w.law.k_t};
    w.energy = {};
    tr.begin_cycle(w.disks, w.contacts, law);
    for (int k = 1; k <= steps; ++k) {
      const double t = k * dt;
      w.disks.y[0] = 0.5 + A * std::sin(2 * M_PI * t / T);
      w.disks.vy[0] = A * 2 * M_PI / T * std::cos(2 * M_PI * t / T);
      w.compute_forces();
      if (k % every == 0) tr.sample(w.disks, w.contacts, law);
    }
    const RatchetStats st = tr.end_cycle(w.disks, 1e-12, 2);
    // Exact: mu f_n times the slid path, 4 A less the spring's loading at
    // each of the two reversals (2 mu f_n / k_t each) and at the start.
    // (The objective law's v_t carries the arm factor (R_i + R_j) / d, §3.4.)
    const double arm = tl == TangentialLaw::objective ? 2 * R / gap : 1.0;
    const double reach = w.law.mu * fn / w.law.k_t;
    const double slid = 4 * arm * A - 5 * reach;
    EXPECT_NEAR(w.energy.friction, w.law.mu * fn * slid, 0.01 * w.law.mu * fn * slid);
    EXPECT_NEAR(st.friction_estimate, w.energy.friction, 0.01 * w.energy.friction);
    // Back and forth: no net displacement, so the net slip undoes the
    // spring's load at the end (sliding forward: xi = -reach... along t).
    ASSERT_EQ(tr.last().size(), 1u);
    EXPECT_NEAR(std::fabs(tr.last()[0].slip), reach, 0.01 * reach);
  }
}

Scene n400(int cycles) {
  Scene s = parse_scene(R"({"particles": {"count": 400, "packing": ")" RATCHET_SOURCE_DIR
                        R"(/assets/packings/n400.xyr"}, "loading": {"t0": 2000}})",
                        "test");
  s.loading.cycles = cycles;
  s.prep.mu = 0.0;
  s.output.series_per_cycle = 10;
  return s;
}

// In a run: the per-contact work estimates sum to about the ledger's
// friction (the estimate integrates the slip between 400 samples, the
// ledger every step), ratchet contacts appear, and a checkpoint taken
// mid-cycle continues to the same records.
TEST(RatchetContacts, RunAgainstLedgerAndThroughCheckpoint) {
  Simulation sim(n400(4));
  sim.skip_preparation();
  for (int n = 0; n < 3; ++n) sim.run_cycle();
  for (long long k = 0; k < sim.scales().steps_per_cycle / 3; ++k) sim.step();
  const std::string path = ::testing::TempDir() + "/ratchet_contacts_mid.ckpt";
  sim.save_checkpoint(path);
  Simulation back = Simulation::load_checkpoint(path);
  std::filesystem::remove(path);
  sim.run_cycle();
  back.run_cycle();
  const CycleRecord &a = sim.cycles().back(), &b = back.cycles().back();
  EXPECT_TRUE(same_record(a, b));
  const Snapshot sa = sim.snapshot(false), sb = back.snapshot(false);
  ASSERT_EQ(sa.ratchet.size(), sb.ratchet.size());
  ASSERT_FALSE(sa.ratchet.empty());
  int ratchet = 0;
  double work = 0.0;
  for (std::size_t k = 0; k < sa.ratchet.size(); ++k) {
    EXPECT_EQ(sa.ratchet[k].slip, sb.ratchet[k].slip);
    EXPECT_EQ(sa.ratchet[k].age, sb.ratchet[k].age);
    EXPECT_GE(sa.ratchet[k].age, 1);
    EXPECT_LE(sa.ratchet[k].age, 4);
    ratchet += sa.ratchet[k].age >= 3;
    work += sa.ratchet[k].dissipation;
  }
  EXPECT_EQ(ratchet, static_cast<int>(a.ratchet_contacts));
  EXPECT_GT(a.friction, 0.0);
  EXPECT_GE(a.ratchet_dissipation, 0.0);
  EXPECT_LE(a.ratchet_dissipation, 1.0);
  // The whole-cycle sliders' work is part of all contacts' work, itself ~ the ledger's.
  EXPECT_LE(work, 1.2 * a.friction);
  std::printf("friction: ledger %.6g J, sliding whole-cycle contacts %.6g J; ratchet %d of %zu, share %.4f\n",
              a.friction, work, ratchet, sa.ratchet.size(), a.ratchet_dissipation);
}

// A checkpoint of format 3 (before the tracker: the image tests' input as it
// was, kept in tests/data) loads with its records; its cycles report no
// ratchet contacts, the next cycle does, and re-saved (today's format) it
// continues identically.
TEST(RatchetContacts, FormatThreeCheckpointLoads) {
  const std::string file = RATCHET_SOURCE_DIR "/tests/data/checkpoint_format3.bin";
  const std::string bytes = test::slurp(file);
  ASSERT_EQ(test::checkpoint_format(bytes), 3u);
  Simulation old = Simulation::load_checkpoint_data(bytes, file);
  ASSERT_EQ(old.cycles().size(), 2u);
  for (const CycleRecord& r : old.cycles()) {
    EXPECT_GT(r.gamma_p, 0.0);
    EXPECT_GT(r.z_nr, 0.0);  // the format-3 columns are there
    EXPECT_EQ(r.ratchet_contacts, 0.0);
    EXPECT_TRUE(std::isnan(r.ratchet_in_cells));
  }
  EXPECT_TRUE(old.snapshot(false).ratchet.empty());
  const std::string path = ::testing::TempDir() + "/ratchet_contacts_resaved.ckpt";
  old.save_checkpoint(path);
  Simulation again = Simulation::load_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(again.state_hash(), old.state_hash());
  for (int n = 0; n < 3; ++n) old.run_cycle(), again.run_cycle();
  EXPECT_EQ(again.state_hash(), old.state_hash());
  ASSERT_EQ(again.cycles().size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
    EXPECT_TRUE(same_record(again.cycles()[k], old.cycles()[k])) << k;
  EXPECT_FALSE(old.snapshot(false).ratchet.empty());  // tracked from the first cycle after loading
}

}  // namespace
}  // namespace ratchet
