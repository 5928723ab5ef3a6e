// The serial force loop (scatter as it goes) and the parallel one (per-pair
// records gathered per disk) must give bit-identical states and energy
// ledgers: results may not depend on the thread count.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "world_fixture.h"

namespace ratchet::testing {
namespace {

// A jostling, overlapping cluster with friction, damping and the ledger on,
// touching all four walls, so every branch of the force loop runs.
World cluster(TangentialLaw law) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<DiskSpec> spec;
  const int side = 12;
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

TEST(ForcePaths, SerialAndParallelLoopsAgreeBitForBit) {
  for (TangentialLaw law : {TangentialLaw::classic, TangentialLaw::objective}) {
    for (Integrator kind : {Integrator::gear5, Integrator::verlet}) {
      World s = cluster(law), p = cluster(law);
      p.threads = 2;
      p.parallel_min_pairs = 0;
      s.start(kind, 2e-6);
      p.start(kind, 2e-6);
      int touching = 0;
      for (int k = 0; k < 400; ++k) {
        s.step();
        p.step();
      }
      for (const Pair& q : s.contacts.pairs) touching += q.touching;
      EXPECT_GT(touching, 100);  // the cluster is in contact: the loops did work
      expect_same(s.disks.x, p.disks.x, "x");
      expect_same(s.disks.y, p.disks.y, "y");
      expect_same(s.disks.phi, p.disks.phi, "phi");
      expect_same(s.disks.vx, p.disks.vx, "vx");
      expect_same(s.disks.w, p.disks.w, "w");
      expect_same(s.disks.fx, p.disks.fx, "fx");
      expect_same(s.disks.tq, p.disks.tq, "tq");
      EXPECT_EQ(0, std::memcmp(&s.energy, &p.energy, sizeof s.energy));
      EXPECT_GT(s.energy.friction, 0.0);
      EXPECT_GT(s.energy.viscous, 0.0);
    }
  }
}

}  // namespace
}  // namespace ratchet::testing
