// The serial force loop (scatter as it goes) and the parallel one (per-pair
// records gathered per disk) must give bit-identical states and energy
// ledgers: results may not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "pair_force.h"
#include "world_fixture.h"

namespace ratchet::testing {
namespace {

// A jostling, overlapping cluster with friction, damping and the ledger on,
// touching all four walls, so every branch of the force loop runs.
World cluster(TangentialLaw law, int side = 12) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<DiskSpec> spec;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b)
      spec.push_back({0.0095 + 0.019 * a + 0.002 * (u(rng) - 0.5), 0.0095 + 0.019 * b + 0.002 * (u(rng) - 0.5),
                      0.0095 + 0.002 * u(rng), 0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 5.0 * (u(rng) - 0.5)});
  World w = make_world(spec, 0.019 * side, 0.019 * side);
  w.walls.mass[0] = w.walls.mass[1] = 1.0;
  w.walls.sigma[0] = w.walls.sigma[1] = 1000.0;
  w.law.mu = 0.3;
  w.law.mu_wall = 0.2;
  w.law.gamma_n = 50.0;
  w.law.gamma_t = 20.0;
  w.law.gamma_b = 30.0;
  w.law.law = law;
  w.ledger = true;
  return w;
}

void expect_same(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double))) << what;
}

// Every per-disk state and force array, bit for bit.
void expect_same_disks(const World& a, const World& b) {
  expect_same(a.disks.x, b.disks.x, "x");
  expect_same(a.disks.y, b.disks.y, "y");
  expect_same(a.disks.phi, b.disks.phi, "phi");
  expect_same(a.disks.vx, b.disks.vx, "vx");
  expect_same(a.disks.vy, b.disks.vy, "vy");
  expect_same(a.disks.w, b.disks.w, "w");
  expect_same(a.disks.fx, b.disks.fx, "fx");
  expect_same(a.disks.fy, b.disks.fy, "fy");
  expect_same(a.disks.tq, b.disks.tq, "tq");
}

// The cluster's disks numbered at random (as in packings), so that the
// parallel loop's shares have disks shared between threads; 24 x 24 disks
// make ~600 pairs, several of the ledger's blocks (kLedgerBlock).
World shuffled_cluster(TangentialLaw law) {
  World w = cluster(law, 18);
  std::vector<int> perm(w.disks.size());
  for (std::size_t a = 0; a < perm.size(); ++a) perm[a] = static_cast<int>(a);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
  for (auto m : {&Disks::r, &Disks::inv_m, &Disks::inv_I, &Disks::x, &Disks::y, &Disks::phi, &Disks::vx, &Disks::vy,
                 &Disks::w}) {
    const std::vector<double> old = w.disks.*m;
    for (std::size_t a = 0; a < perm.size(); ++a) (w.disks.*m)[perm[a]] = old[a];
  }
  return w;
}

TEST(ForcePaths, SerialAndParallelLoopsAgreeBitForBit) {
  for (TangentialLaw law : {TangentialLaw::classic, TangentialLaw::objective}) {
    for (Integrator kind : {Integrator::gear5, Integrator::verlet})
      for (int threads : {2, 3})
        for (bool simd : {false, true}) {
      SCOPED_TRACE(::testing::Message() << to_string(law) << " " << to_string(kind) << " threads " << threads
                                        << " simd " << simd);
      if (simd && !cpu_has_avx2()) continue;
      World s = shuffled_cluster(law), p = shuffled_cluster(law);
      s.simd = p.simd = simd;
      p.threads = threads;
      p.parallel_min_pairs = 0;
      s.start(kind, 2e-6);
      p.start(kind, 2e-6);
      int touching = 0;
      std::size_t shared = 0;
      for (int k = 0; k < 400; ++k) {
        s.step();
        p.step();
        shared = std::max(shared, p.shared_disks());
      }
      // Both kinds of disk occurred: shared between shares, and exclusive
      // (numbered at random, about half the disks are shared).
      EXPECT_GT(shared, 0u);
      EXPECT_LT(shared, p.disks.size());
      for (const Pair& q : s.contacts.pairs) touching += q.touching;
      // The list was rebuilt inside the parallel step, not only at the start.
      EXPECT_GE(p.contacts.builds, 3) << "rebuilds";
      EXPECT_EQ(s.contacts.builds, p.contacts.builds);
      EXPECT_GT(touching, 100);  // the cluster is in contact: the loops did work
      EXPECT_GT(s.contacts.pairs.size(), 1u * kLedgerBlock);  // two ledger blocks or more
      expect_same_disks(s, p);
      EXPECT_EQ(0, std::memcmp(&s.energy, &p.energy, sizeof s.energy));
      EXPECT_GT(s.energy.friction, 0.0);
      EXPECT_GT(s.energy.viscous, 0.0);
    }
  }
}

// Numbered in spatial order (here the lattice's columns, as the engine's
// integration.disk_order = spatial numbers a packing), each thread's share
// of the disks is a compact region and only disks along the cut are shared:
// a pair (i, j) with i < j links a column to itself or to the next, so at
// most the two columns beside each cut (2 x 18 disks per cut) can be shared.
TEST(ForcePaths, SpatiallyNumberedDisksAreSharedOnlyAlongTheCuts) {
  for (int threads : {2, 3}) {
    World w = cluster(TangentialLaw::classic, 18);
    w.threads = threads;
    w.parallel_min_pairs = 0;
    w.start(Integrator::verlet, 2e-6);
    w.step();
    SCOPED_TRACE(::testing::Message() << threads << " threads, " << w.shared_disks() << " shared");
    EXPECT_GT(w.shared_disks(), 0u);
    EXPECT_LE(w.shared_disks(), 2u * 18u * static_cast<unsigned>(threads - 1));
  }
}

void expect_same_pairs(const World& a, const World& b) {
  ASSERT_EQ(a.contacts.pairs.size(), b.contacts.pairs.size());
  for (std::size_t k = 0; k < a.contacts.pairs.size(); ++k) {
    const Pair &p = a.contacts.pairs[k], &q = b.contacts.pairs[k];
    const double pa[5] = {p.xi, p.nx, p.ny, p.fn, p.ft}, qa[5] = {q.xi, q.nx, q.ny, q.fn, q.ft};
    EXPECT_EQ(0, std::memcmp(pa, qa, sizeof pa)) << "pair " << k;
    EXPECT_EQ(p.touching, q.touching) << "pair " << k;
    EXPECT_EQ(p.sliding, q.sliding) << "pair " << k;
  }
}

// The cluster plus the cases the AVX2 loop hands to the scalar code: a disk
// wholly inside another, two with coincident centres, and overlaps deep
// enough for the lens's angle formula (u = h/R >= 0.4), placed so that they
// share groups of four pairs with ordinary ones.
World cluster_with_hard_pairs(TangentialLaw law) {
  World w = cluster(law);
  const int n = static_cast<int>(w.disks.size());
  auto put = [&](int a, int b, double dx) {  // disk b at dx from disk a
    w.disks.x[b] = w.disks.x[a] + dx;
    w.disks.y[b] = w.disks.y[a];
  };
  put(20, 21, 0.6 * w.disks.r[20]);        // deep: u > 0.4 on both sides
  put(40, 41, 0.0);                        // coincident centres (inside, d = 0)
  w.disks.r[61] = 0.3 * w.disks.r[60];     // small disk inside a large one
  w.disks.inv_m[61] = 1.0 / (25.0 * M_PI * w.disks.r[61] * w.disks.r[61]);
  w.disks.inv_I[61] = 2.0 / (w.disks.r[61] * w.disks.r[61]) * w.disks.inv_m[61];
  put(60, 61, 0.2 * w.disks.r[60]);
  put(80, 81, 1.7 * w.disks.r[80]);        // u between 0.15 and 0.4 (the 19-term series)
  EXPECT_LT(81, n);
  return w;
}

// The AVX2 pair loop against the scalar one: same states, forces, contact
// histories and ledgers bit for bit, for both tangential laws, with and
// without the ledger and friction, over steps that make pairs touch, part,
// stick and slide.
TEST(ForcePaths, VectorAndScalarPairLoopsAgreeBitForBit) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU: only the scalar loop runs";
  for (TangentialLaw law : {TangentialLaw::classic, TangentialLaw::objective}) {
    for (int variant = 0; variant < 3; ++variant) {  // 0: ledger + friction, 1: no ledger, 2: frictionless
      SCOPED_TRACE(::testing::Message() << to_string(law) << " variant " << variant);
      World v = cluster_with_hard_pairs(law), s = cluster_with_hard_pairs(law);
      for (World* w : {&v, &s}) {
        w->ledger = variant == 0;
        if (variant == 2) w->law.mu = w->law.mu_wall = 0.0;
      }
      v.simd = true;
      s.simd = false;
      // One evaluation on the hard configuration, then a run.
      v.start(Integrator::verlet, 2e-6);
      s.start(Integrator::verlet, 2e-6);
      v.compute_forces();
      s.compute_forces();
      expect_same(s.disks.fx, v.disks.fx, "fx (first evaluation)");
      expect_same(s.disks.tq, v.disks.tq, "tq (first evaluation)");
      expect_same_pairs(s, v);
      int touching = 0, sliding = 0, sticking = 0, apart = 0, inside = 0, deep = 0;
      for (int k = 0; k < 300; ++k) {
        s.step();
        v.step();
        for (const Pair& q : s.contacts.pairs) {
          touching += q.touching;
          sliding += q.touching && q.sliding;
          sticking += q.touching && !q.sliding;
          apart += !q.touching;
          const double dx = s.disks.x[q.i] - s.disks.x[q.j], dy = s.disks.y[q.i] - s.disks.y[q.j];
          const double d = std::sqrt(dx * dx + dy * dy), ri = s.disks.r[q.i], rj = s.disks.r[q.j];
          if (d < ri + rj) {
            if (d <= std::fabs(ri - rj)) ++inside;
            else if (ri + rj - d > 0.3 * std::min(ri, rj)) ++deep;
          }
        }
      }
      EXPECT_GT(touching, 10000);
      EXPECT_GT(apart, 1000);
      if (variant < 2) {
        EXPECT_GT(sliding, 100);
        EXPECT_GT(sticking, 1000);
      }
      EXPECT_GT(inside, 0);
      EXPECT_GT(deep, 0);
      expect_same_disks(s, v);
      expect_same_pairs(s, v);
      EXPECT_EQ(0, std::memcmp(&s.energy, &v.energy, sizeof s.energy));
      if (variant == 0) {
        EXPECT_GT(s.energy.friction, 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace ratchet::testing
