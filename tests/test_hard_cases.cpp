// Hard cases (issue 5): parameters and states at the edges of what the model
// and the integrators take. Each one either runs within a stated bound or
// stops with a RunError naming the disk (or wall), the step and the quantity.
// The bounds are documented in docs/accuracy.md, "Hard cases"; where a bound
// is a measured value, the comment gives the measurement and the margin.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "run_checks.h"
#include "world_fixture.h"

using namespace ratchet;
using namespace ratchet::testing;

namespace {

// A small sample and a short cycle: every run here is one preparation and
// one or a few cycles of ~60 disks (a few seconds in Release).
Scene hard_scene(int n = 60) {
  Scene s;
  s.name = "hard";
  s.particles.count = n;
  s.loading.t0 = 400;
  s.loading.cycles = 1;
  s.analysis.samples_per_cycle = 100;
  s.output.series_per_cycle = 20;
  s.output.energy = true;
  return s;
}

struct Outcome {
  CycleRecord rec;
  double max_overlap = 0.0;  // largest disk-disk overlap / smaller radius at the end
  double kinetic = 0.0;      // J at the end
  double ke_limit = 0.0;     // N P0 R_mean^2 (the blow-up limit of run_checks.h)
};

double max_relative_overlap(const Snapshot& s) {
  double m = 0.0;
  for (const auto& c : s.contacts) {
    if (c.j < 0) continue;
    const double d = std::hypot(s.x[c.i] - s.x[c.j], s.y[c.i] - s.y[c.j]);
    m = std::max(m, (s.r[c.i] + s.r[c.j] - d) / std::min(s.r[c.i], s.r[c.j]));
  }
  return m;
}

Outcome run(const Scene& scene) {
  Simulation sim(scene);
  sim.prepare();
  sim.run_cycle();
  Outcome o;
  o.rec = sim.cycles().back();
  const Snapshot snap = sim.snapshot(true);
  o.max_overlap = max_relative_overlap(snap);
  o.kinetic = sim.sample().kinetic;
  double rm = 0.0;
  for (double r : snap.r) rm += r;
  rm /= static_cast<double>(snap.r.size());
  o.ke_limit = static_cast<double>(snap.r.size()) * scene.loading.p0 * scene.contact.k_n * rm * rm;
  return o;
}

// The energy ledger over the cycle: work = dK + dU + friction + viscous.
double ledger_error(const CycleRecord& r) {
  const double scale = std::max({std::fabs(r.work), r.friction + r.viscous, 1e-300});
  return std::fabs(r.imbalance) / scale;
}

void expect_finite(const CycleRecord& r) {
  for (double v : {r.gamma_p, r.gamma_r, r.m_r, r.zeta, r.a_h, r.phi, r.z, r.work, r.imbalance})
    EXPECT_TRUE(std::isfinite(v)) << "cycle " << r.cycle;
}

// The shipped scenes close the ledger to 6e-5 of the dissipation per cycle
// (docs/model.md). Here, with 60 disks and a 400 t_s cycle, the cases below
// measured 1e-5 to 1.2e-3 (zero damping; each test prints its value); 5e-3
// is the documented bound: a scheme that went unstable or lost energy would
// miss it by orders.
constexpr double kLedgerBound = 5e-3;

}  // namespace

TEST(HardCases, ConfiningStressOnePercentOfKn) {
  Scene s = hard_scene();
  s.loading.p0 = 1e-2;
  const Outcome o = run(s);
  expect_finite(o.rec);
  EXPECT_LT(ledger_error(o.rec), kLedgerBound);
  // The largest overlap at P0 = 1e-2 k_n is a quarter of the smaller radius
  // (measured 0.28: a small disk wedged between large ones), well inside the
  // area law's range and below the diagnostic (overlap > smaller radius).
  EXPECT_GT(o.max_overlap, 1e-2);
  EXPECT_LT(o.max_overlap, 0.5);
  EXPECT_GT(o.rec.m_r, 0.0);
  std::printf("P0 = 1e-2 k_n: max overlap %.4f R_min, ledger %.2e, M_R %.1f\n", o.max_overlap, ledger_error(o.rec),
              o.rec.m_r);
}

TEST(HardCases, ZeroDamping) {
  Scene s = hard_scene();
  s.contact.inv_gamma_n = s.contact.inv_gamma_t = s.contact.inv_gamma_b = 0.0;
  s.walls.damping_ratio = 0.0;
  const Outcome o = run(s);
  expect_finite(o.rec);
  // Nothing viscous is left once the preparation drag is removed.
  EXPECT_EQ(o.rec.viscous, 0.0);
  EXPECT_LT(ledger_error(o.rec), kLedgerBound);
  // Without damping the packing rings, but it stays a quasi-static packing:
  // the kinetic energy is far below the blow-up limit.
  EXPECT_LT(o.kinetic, 1e-3 * o.ke_limit);
  std::printf("zero damping: ledger %.2e, kinetic %.2e of the limit\n", ledger_error(o.rec), o.kinetic / o.ke_limit);
}

TEST(HardCases, FrictionlessAndMuOne) {
  Scene s0 = hard_scene();
  s0.contact.mu = 0.0;
  Simulation sim(s0);
  sim.prepare();
  sim.run_cycle();
  const CycleRecord r0 = sim.cycles().back();
  expect_finite(r0);
  EXPECT_EQ(r0.friction, 0.0);  // no tangential force at all
  EXPECT_EQ(r0.sliding_mean, 0.0);
  EXPECT_LT(ledger_error(r0), kLedgerBound);
  const Snapshot snap = sim.snapshot(true);
  for (std::size_t i = 0; i < snap.phi.size(); ++i) ASSERT_EQ(snap.phi[i], 0.0) << "disk " << i << " rotated";
  for (const auto& c : snap.contacts) ASSERT_EQ(c.ft, 0.0);

  Scene s1 = hard_scene();
  s1.contact.mu = 1.0;
  const Outcome o1 = run(s1);
  expect_finite(o1.rec);
  EXPECT_LT(ledger_error(o1.rec), kLedgerBound);
  // mu = 1: the contacts almost never slide (measured mean 0.0..1e-2).
  EXPECT_LT(o1.rec.sliding_mean, 0.05);
  std::printf("mu = 0: ledger %.2e; mu = 1: ledger %.2e, sliding %.4f\n", ledger_error(r0), ledger_error(o1.rec),
              o1.rec.sliding_mean);
}

TEST(HardCases, TangentialStiffnessEqualsNormal) {
  Scene s = hard_scene();
  s.contact.kt_over_kn = 1.0;
  const TimeScales ts = Simulation::time_scales(s);
  // The bound now comes from the tangential rim mode sqrt(6 k_t / m_min).
  Simulation probe(s);
  const Snapshot snap = probe.snapshot(false);
  const double rmin = *std::min_element(snap.r.begin(), snap.r.end());
  const double m_min = s.particles.density * M_PI * rmin * rmin;
  EXPECT_NEAR(ts.omega_max, std::sqrt(6.0 * s.contact.k_n / m_min), 1e-9 * ts.omega_max);
  const Outcome o = run(s);
  expect_finite(o.rec);
  EXPECT_LT(ledger_error(o.rec), kLedgerBound);
}

TEST(HardCases, SizeRatioTen) {
  // 49 disks on a loose grid: every 4th disk 1 mm, the others 1 cm (ratio 10).
  const std::string path = ::testing::TempDir() + "/ratchet_ratio10.xyr";
  {
    std::ofstream f(path);
    const int side = 7;
    const double spacing = 0.03;
    f << "box " << side * spacing << " " << side * spacing << "\n";
    for (int k = 0; k < side * side; ++k)
      f << (k % side + 0.5) * spacing << " " << (k / side + 0.5) * spacing << " " << (k % 4 == 0 ? 0.001 : 0.01)
        << "\n";
  }
  Scene s = hard_scene(49);
  s.particles.packing = path;
  const Outcome o = run(s);
  expect_finite(o.rec);
  EXPECT_LT(ledger_error(o.rec), kLedgerBound);
  EXPECT_LT(o.max_overlap, 0.2);
  std::printf("size ratio 10: max overlap %.4f R_min, ledger %.2e\n", o.max_overlap, ledger_error(o.rec));
}

// A disk pushed deep into another, or wholly inside it, or concentric: the
// area law pushes them apart and, without damping, the kinetic energy after
// separation is the elastic energy U(d0) = (k_n/L_c) int_d0^Lc A(s) ds stored
// at the start (normal_elastic_energy, by quadrature: independent of the
// integrators). Bound 1e-3 at 1/20 of each bound: the force's kinks (at
// release, and where the small disk leaves the large one) cost Verlet 2.8e-3
// at 1/5 of its bound and 1.7e-4 at 1/20 (measured).
TEST(HardCases, DiskPushedInsideAnother) {
  struct Case {
    const char* name;
    double r1, r2, d;
  } cases[] = {{"deep (d = 0.3 R)", 0.01, 0.01, 0.003},
               {"concentric", 0.01, 0.01, 0.0},
               {"small one inside", 0.01, 0.003, 0.004}};
  for (const Case& c : cases) {
    for (Integrator kind : {Integrator::verlet, Integrator::gear5}) {
      World w = make_world({{0.1, 0.1, c.r1}, {0.1 + c.d, 0.1, c.r2}}, 0.2, 0.2);
      const double u0 = normal_elastic_energy(c.r1, c.r2, c.d, w.law.k_n);
      const double m_min = 25.0 * M_PI * c.r2 * c.r2;
      const double dt = 0.05 * TimeIntegrator::stability_limit(kind) / std::sqrt(2 * w.law.k_n / m_min);
      w.start(kind, dt);
      // A Simulation would stop here (run_checks.h: overlap beyond the
      // smaller radius); the World itself handles the state.
      EXPECT_THROW(check_world(w, "test", RunLimits{}), RunError) << c.name;
      bool apart = false;
      for (int s = 0; s < 200000 && !apart; ++s) {
        w.step();
        ASSERT_TRUE(std::isfinite(w.disks.x[0] + w.disks.x[1] + w.disks.vx[0] + w.disks.vx[1] + w.disks.fx[0]))
            << c.name << " step " << s;
        apart = std::hypot(w.disks.x[1] - w.disks.x[0], w.disks.y[1] - w.disks.y[0]) > c.r1 + c.r2;
      }
      for (int s = 0; s < 10; ++s) w.step();
      ASSERT_TRUE(apart) << c.name;
      EXPECT_NEAR(w.kinetic_energy() / u0, 1.0, 1e-3) << c.name << " " << to_string(kind);
      // Momentum is conserved: equal and opposite impulses.
      const double px = w.disks.vx[0] / w.disks.inv_m[0] + w.disks.vx[1] / w.disks.inv_m[1];
      const double p1 = std::fabs(w.disks.vx[1] / w.disks.inv_m[1]);
      EXPECT_LT(std::fabs(px), 1e-9 * p1) << c.name;
    }
  }
}

TEST(HardCases, PackingWithADiskInsideAnotherIsRefused) {
  const std::string path = ::testing::TempDir() + "/ratchet_inside.xyr";
  {
    std::ofstream f(path);
    f << "box 0.1 0.1\n0.03 0.03 0.01\n0.03 0.03 0.01\n0.07 0.07 0.01\n";
  }
  Scene s = hard_scene(3);
  s.particles.packing = path;
  try {
    Simulation sim(s);
    FAIL() << "a packing with concentric disks was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("disks 0 and 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("smaller radius"), std::string::npos) << msg;
  }
}

TEST(HardCases, TimeStepAtNineTenthsOfTheBound) {
  for (Integrator kind : {Integrator::gear5, Integrator::verlet}) {
    Scene s = hard_scene();
    s.integration.integrator = kind;
    s.integration.dt_fraction = 0.9;
    const Outcome o = run(s);
    expect_finite(o.rec);
    EXPECT_LT(ledger_error(o.rec), kLedgerBound) << to_string(kind);
    std::printf("%s at 0.9 of its bound: ledger %.2e\n", to_string(kind), ledger_error(o.rec));
  }
}

TEST(HardCases, TimeStepAboveTheBoundIsRefused) {
  for (Integrator kind : {Integrator::gear5, Integrator::verlet}) {
    Scene s = hard_scene();
    s.integration.integrator = kind;
    const TimeScales ts = Simulation::time_scales(s);
    s.integration.dt = 1.1 * ts.dt_bound;
    try {
      Simulation sim(s);
      FAIL() << "dt = 1.1 x bound accepted for " << to_string(kind);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("stability bound"), std::string::npos) << e.what();
    }
  }
}

// Forced past the refusal (World directly): a disk squeezed between the
// bottom wall and a fixed top wall is a linear oscillator of stiffness 2 k_n,
// exactly the bound's normal mode sqrt(2 k_n / m). At 1.1 x its bound Verlet
// (omega dt = 2.2) amplifies it by 2.4 per step: the checks stop it within a
// few steps, naming the disk and the step.
TEST(HardCases, VerletForcedAboveTheBoundStopsWithADiagnostic) {
  const double r = 0.01, squeeze = 1e-4;
  World w = make_world({{0.05, r - 0.5 * squeeze + 1e-6, r}}, 0.1, 2 * r - squeeze);
  const double m = 1.0 / w.disks.inv_m[0];
  const double omega = std::sqrt(2 * w.law.k_n / m);
  w.start(Integrator::verlet, 1.1 * TimeIntegrator::stability_limit(Integrator::verlet) / omega);
  RunLimits lim;
  lim.kinetic_max = 100 * 0.5 * w.law.k_n * 1e-12;  // 100 x the energy of the 1 um offset
  int failed_at = -1;
  std::string msg;
  for (int s = 0; s < 200 && failed_at < 0; ++s) {
    w.step();
    try {
      check_world(w, "forced", lim);
    } catch (const RunError& e) {
      failed_at = s;
      msg = e.what();
    }
  }
  ASSERT_GE(failed_at, 0) << "no diagnostic within 200 steps";
  EXPECT_LT(failed_at, 40);
  EXPECT_NE(msg.find("disk 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at step"), std::string::npos) << msg;
  // And at 0.9 of the bound the same oscillator stays bounded for 1e5 steps.
  World ok = make_world({{0.05, r - 0.5 * squeeze + 1e-6, r}}, 0.1, 2 * r - squeeze);
  ok.start(Integrator::verlet, 0.9 * TimeIntegrator::stability_limit(Integrator::verlet) / omega);
  for (int s = 0; s < 100000; ++s) ok.step();
  EXPECT_NO_THROW(check_world(ok, "forced", lim));
}

// 1e6 steps of a static packing: 40 disks at rest, constant load
// (delta_sigma = 0), 4 "cycles" of 250,000 Gear-5 steps at half the bound.
// Bounds (docs/accuracy.md): box strain creep < 1e-7 over the last 3/4 of the
// run (measured 1.2e-8), every load-bearing disk (>= 2 contacts) within
// 1e-5 R of where it was after the first quarter (measured 3e-7 R). Rattlers
// (measured: 5 of 40, up to 0.07 R) are free and not bounded.
TEST(HardCases, StaticPackingMillionSteps) {
  Scene s = hard_scene(40);
  s.loading.delta_sigma = 0.0;
  s.output.energy = false;
  const TimeScales probe = Simulation::time_scales(s);
  const double dt_nominal = s.integration.dt_fraction * probe.dt_bound;
  s.loading.t0 = 249999.5 * dt_nominal / probe.t_s;
  s.loading.cycles = 4;
  Simulation sim(s);
  ASSERT_EQ(sim.scales().steps_per_cycle, 250000);
  sim.prepare();
  sim.run_cycle();
  const Snapshot a = sim.snapshot(false);
  const SeriesSample sa = sim.sample();
  for (int c = 0; c < 3; ++c) sim.run_cycle();
  const Snapshot b = sim.snapshot(false);
  const SeriesSample sb = sim.sample();
  // Disks that carry load (>= 2 contacts) against rattlers (0 or 1), which
  // move freely in their cages with the residual kinetic energy the rest
  // criterion allows.
  double max_move = 0.0, max_rattler = 0.0;
  int rattlers = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    const double mv = std::hypot(b.x[i] - a.x[i], b.y[i] - a.y[i]) / a.r[i];
    if (a.z[i] >= 2) max_move = std::max(max_move, mv);
    else max_rattler = std::max(max_rattler, mv), ++rattlers;
  }
  std::printf("%d rattlers moved up to %.2e R\n", rattlers, max_rattler);
  const double creep1 = std::fabs(sb.eps1 - sa.eps1), creep2 = std::fabs(sb.eps2 - sa.eps2);
  std::printf("static packing, 750k steps after the first 250k: creep eps1 %.2e eps2 %.2e, max move %.2e R\n", creep1,
              creep2, max_move);
  EXPECT_LT(creep1, 1e-7);
  EXPECT_LT(creep2, 1e-7);
  EXPECT_LT(max_move, 1e-5);
}

// The top wall driven down at constant speed (a body of infinite mass)
// through a column of disks, far past where the packing can follow: the run
// stops with a diagnostic naming a disk and the step, never a NaN.
TEST(HardCases, WallDrivenFarPastThePacking) {
  std::vector<DiskSpec> spec;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) spec.push_back({0.01 + 0.02 * a, 0.01 + 0.02 * b, 0.0099});
  World w = make_world(spec, 0.06, 0.06);
  w.walls.v[1] = -0.5;  // m/s inward: 1 mm per ~30 t_s
  w.law.gamma_n = 0.0;
  const double m = 25.0 * M_PI * 0.0099 * 0.0099;
  const double dt = 0.5 * TimeIntegrator::stability_limit(Integrator::gear5) / std::sqrt(2 * w.law.k_n / m);
  w.start(Integrator::gear5, dt);
  RunLimits lim;  // no energy limit: the geometric checks must catch it
  std::string msg;
  long long at = -1;
  for (long long s = 0; s < 2000000 && at < 0; ++s) {
    w.step();
    try {
      check_world(w, "driven wall", lim);
    } catch (const RunError& e) {
      msg = e.what();
      at = s;
    }
    for (std::size_t i = 0; i < w.disks.size(); ++i)
      ASSERT_TRUE(std::isfinite(w.disks.x[i]) && std::isfinite(w.disks.y[i])) << "silent NaN at step " << s;
  }
  ASSERT_GE(at, 0) << "the wall reached y = " << w.walls.L[1] << " without a diagnostic";
  std::printf("driven wall: stopped at step %lld, wall at %.4f m: %s\n", at, w.walls.L[1], msg.c_str());
  EXPECT_NE(msg.find("step"), std::string::npos);
  EXPECT_TRUE(msg.find("disks ") != std::string::npos || msg.find("disk ") != std::string::npos) << msg;
  // It stopped before the wall came within one diameter of the bottom
  // (measured: at 0.0276 m of 0.06, three rows squeezed into 1.4 diameters).
  EXPECT_GT(w.walls.L[1], 0.02);
}

TEST(HardCases, NonFiniteValuesAreNamed) {
  World w = make_world({{0.03, 0.03, 0.01}, {0.07, 0.03, 0.01}}, 0.1, 0.1);
  w.start(Integrator::gear5, 1e-6);
  w.step();
  RunLimits lim;
  EXPECT_NO_THROW(check_world(w, "t", lim));
  w.disks.fy[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    check_world(w, "t", lim);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("disk 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-finite force"), std::string::npos) << e.what();
  }
  w.disks.fy[1] = 0.0;
  w.walls.f_disks[1] = std::numeric_limits<double>::infinity();
  try {
    check_world(w, "t", lim);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("top wall"), std::string::npos) << e.what();
  }
  w.walls.f_disks[1] = 0.0;
  lim.kinetic_max = 1e-30;
  w.disks.vx[0] = 1.0;
  try {
    check_world(w, "t", lim);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("kinetic energy blew up"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fastest is disk 0"), std::string::npos) << e.what();
  }
}

// The 30 x 30 lattice of the run-check tests below (1 cm disks overlapping
// 0.5 mm, >1000 pairs), started with Verlet on `threads` threads, the
// parallel loops used at any size.
static World lattice_world(const std::vector<DiskSpec>& spec, int threads) {
  World w = make_world(spec, 0.0195 * 30 + 0.001, 0.0195 * 30 + 0.001);
  w.threads = threads;
  w.parallel_min_pairs = 0;
  w.start(Integrator::verlet, 1e-6);
  return w;
}

// check_world's cheap first verdict (on one thread, or on the step's two)
// may only let through what the scans that name failures pass: for each
// failure, the same message as those scans alone, and the kinetic-energy
// limit decided by the serial sum at the edge.
TEST(HardCases, CheapVerdictGivesTheSerialVerdicts) {
  std::vector<DiskSpec> spec;
  for (int a = 0; a < 30; ++a)
    for (int b = 0; b < 30; ++b) spec.push_back({0.01 + 0.0195 * a, 0.01 + 0.0195 * b, 0.01, 0.01 * (a - b), 0.0, 0.0});
  auto make = [&] {
    World w = make_world(spec, 0.0195 * 30 + 0.001, 0.0195 * 30 + 0.001);
    w.start(Integrator::verlet, 1e-6);
    w.step();
    return w;
  };
  World base = make();
  ASSERT_GT(base.contacts.pairs.size(), 1000u);
  auto message = [](World& w, int threads, const RunLimits& lim, bool verdict_first = true) {
    w.threads = threads;
    w.parallel_min_pairs = 0;
    try {
      check_world(w, "t", lim, verdict_first);
    } catch (const RunError& e) {
      return std::string(e.what());
    }
    return std::string("pass");
  };
  const double ke = base.kinetic_energy();
  ASSERT_GT(ke, 0.0);
  struct Case {
    const char* name;
    std::function<void(World&)> spoil;
    double kinetic_max;
  } cases[] = {
      {"intact", [](World&) {}, 0.0},
      {"NaN torque on disk 517", [](World& w) { w.disks.tq[517] = std::nan(""); }, 0.0},
      {"disks 300 and 800 through walls", [](World& w) { w.disks.x[800] = -0.001, w.disks.y[300] = 1.0; }, 0.0},
      {"disk 451 inside 450", [](World& w) { w.disks.x[451] = w.disks.x[450] + 0.002, w.disks.y[451] = w.disks.y[450]; }, 0.0},
      {"energy at the limit", [](World&) {}, ke},
      {"energy just above the limit", [](World&) {}, ke * (1.0 - 1e-12)},
      {"energy well below the limit", [](World&) {}, 2.0 * ke},
      // Finite, but their sum overflows: the cheap flag's false alarm, which
      // the scans must clear.
      {"huge finite forces on disk 10", [](World& w) { w.disks.fx[10] = w.disks.fy[10] = 1e308; }, 0.0},
  };
  for (const Case& c : cases) {
    World w = make();
    c.spoil(w);
    RunLimits lim;
    lim.kinetic_max = c.kinetic_max;
    // The scans that name the failure, alone; then the cheap verdict first,
    // on one thread and on two.
    const std::string serial = message(w, 1, lim, false), one = message(w, 1, lim), parallel = message(w, 2, lim);
    EXPECT_EQ(serial, one) << c.name;
    EXPECT_EQ(serial, parallel) << c.name;
    const bool should_pass = std::string(c.name) == "intact" || std::string(c.name).starts_with("huge") ||
                             c.kinetic_max == ke || c.kinetic_max == 2.0 * ke;
    EXPECT_EQ(should_pass, serial == "pass") << c.name << ": " << serial;
  }
}

// The parallel step's own scan of the disks (World::scan_with_step), which
// check_world uses in place of a separate pass: for states the step itself
// leaves spoiled, the same verdicts and messages as the serial checks, and a
// scan of an earlier step is never taken for the current one.
TEST(HardCases, ScanTakenWithTheStepGivesTheSerialVerdicts) {
  std::vector<DiskSpec> spec;
  for (int a = 0; a < 30; ++a)
    for (int b = 0; b < 30; ++b) spec.push_back({0.01 + 0.0195 * a, 0.01 + 0.0195 * b, 0.01, 0.01 * (a - b), 0.0, 0.0});
  struct Case {
    const char* name;
    std::function<void(World&)> spoil;  // before the step
    double kinetic_max_factor;          // of the stepped state's kinetic energy; 0: no limit
  } cases[] = {
      {"intact", [](World&) {}, 0.0},
      {"NaN velocity of disk 517", [](World& w) { w.disks.vx[517] = std::nan(""); }, 0.0},
      {"disk 800 through the left wall", [](World& w) { w.disks.x[800] = -0.003; }, 0.0},
      {"disk 300 through the top wall", [](World& w) { w.disks.y[300] = w.walls.L[1] + 0.003; }, 0.0},
      {"energy at the limit", [](World&) {}, 1.0},
      {"energy just above the limit", [](World&) {}, 1.0 - 1e-12},
  };
  for (const Case& c : cases) {
    std::string verdict[2];
    for (int threads : {1, 2}) {
      World w = lattice_world(spec, threads);
      w.step();
      c.spoil(w);
      w.scan_with_step = true;
      w.step();
      EXPECT_FALSE(w.scan_with_step) << "the step clears it";
      if (threads == 2) {
        EXPECT_EQ(w.disk_scan_step, w.steps) << c.name;
        EXPECT_EQ(w.disk_scan.size(), 2u) << c.name;
      }
      RunLimits lim;
      lim.kinetic_max = c.kinetic_max_factor * w.kinetic_energy();
      try {
        check_world(w, "t", lim, threads == 2);  // one thread: the scans that name failures, alone
        verdict[threads - 1] = "pass";
      } catch (const RunError& e) {
        verdict[threads - 1] = e.what();
      }
    }
    EXPECT_EQ(verdict[0], verdict[1]) << c.name;
    const bool should_pass = std::string(c.name) == "intact" || c.kinetic_max_factor == 1.0;
    EXPECT_EQ(should_pass, verdict[0] == "pass") << c.name << ": " << verdict[0];
  }
  // A scan from an earlier step: a disk spoiled after the step that took it,
  // then a step without a scan, is still caught on two threads.
  World w = lattice_world(spec, 2);
  w.scan_with_step = true;
  w.step();
  w.disks.vx[517] = std::nan("");
  w.step();
  EXPECT_NE(w.disk_scan_step, w.steps);
  EXPECT_THROW(check_world(w, "t", RunLimits{}), RunError);
}

// check_world skips the pair scan while no pair can have gone deeper than
// r_max since its last full scan (World::pair_clearance): a disk pushed into
// another after a passing check is still caught, on 1 and 2 threads, and the
// record is that of the current list.
TEST(HardCases, PairScanSkipStillCatchesADiskPushedIntoAnother) {
  std::vector<DiskSpec> spec;
  for (int a = 0; a < 30; ++a)
    for (int b = 0; b < 30; ++b) spec.push_back({0.01 + 0.0195 * a, 0.01 + 0.0195 * b, 0.01});
  for (int threads : {1, 2}) {
    World w = lattice_world(spec, threads);
    w.step();
    check_world(w, "t", RunLimits{});
    EXPECT_EQ(w.pair_clearance.build, w.contacts.builds);
    // Overlap 0.0005 m on the lattice: d - r_max = 0.0095 m.
    EXPECT_NEAR(w.pair_clearance.clearance, 0.0095, 1e-6);
    w.step();
    EXPECT_NO_THROW(check_world(w, "t", RunLimits{}));  // moved far less than the clearance
    w.disks.x[451] = w.disks.x[450] + 0.004;  // input order is the lattice's: ids = indices
    w.disks.y[451] = w.disks.y[450];
    try {
      check_world(w, "t", RunLimits{});
      ADD_FAILURE() << threads << " threads: not caught";
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("overlap by"), std::string::npos) << e.what();
    }
  }
}
