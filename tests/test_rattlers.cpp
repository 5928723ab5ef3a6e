// Rattlers and the rattler-free kinematics (docs/model.md#rattlers): the
// backbone on constructed contact graphs, the vortex analysis and the
// persistence correlations on synthetic fields where a few disks move
// freely, and a real run where leaving the rattlers out matters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ratchet/rattlers.h"
#include "ratchet/vortex.h"

using namespace ratchet;

TEST(Rattlers, OneContactIsARattlerAndRemovalCascades) {
  // 0-1-2-3 a chain, 3 also touching a wall; 4 free; 5-6-7 a triangle.
  //   0 has one contact: rattler; then 1 has one left: rattler; then 2 has
  //   one left (3): rattler; 3 keeps only the wall: rattler.
  const std::vector<int> ci = {0, 1, 2, 5, 6, 5}, cj = {1, 2, 3, 6, 7, 7};
  std::vector<int> wall(8, 0);
  wall[3] = 1;
  const auto r = find_rattlers(8, ci, cj, wall, 2);
  EXPECT_EQ(r, (std::vector<std::uint8_t>{1, 1, 1, 1, 1, 0, 0, 0}));
  // With a second wall contact, 3 holds and so does the chain back to 1 (two contacts each), 0 not.
  wall[3] = 2;
  EXPECT_EQ(find_rattlers(8, ci, cj, wall, 2), (std::vector<std::uint8_t>{1, 1, 1, 0, 1, 0, 0, 0}));
}

TEST(Rattlers, FrictionlessThresholdAndWalls) {
  // A triangle: each disk has 2 contacts: backbone with friction (2), all
  // rattlers without (3), unless walls add the third contact.
  const std::vector<int> ci = {0, 1, 0}, cj = {1, 2, 2};
  EXPECT_EQ(find_rattlers(3, ci, cj, {}, 2), (std::vector<std::uint8_t>{0, 0, 0}));
  EXPECT_EQ(find_rattlers(3, ci, cj, {}, 3), (std::vector<std::uint8_t>{1, 1, 1}));
  EXPECT_EQ(find_rattlers(3, ci, cj, {1, 1, 1}, 3), (std::vector<std::uint8_t>{0, 0, 0}));
  // Without disk 2's wall contact, 2 goes and takes 0 and 1 with it.
  EXPECT_EQ(find_rattlers(3, ci, cj, {1, 1, 0}, 3), (std::vector<std::uint8_t>{1, 1, 1}));
}

TEST(Rattlers, BadInputIsRefused) {
  EXPECT_THROW(find_rattlers(2, {0}, {2}, {}, 2), std::invalid_argument);
  EXPECT_THROW(find_rattlers(2, {0}, {}, {}, 2), std::invalid_argument);
  EXPECT_THROW(find_rattlers(2, {0}, {1}, {0}, 2), std::invalid_argument);
}

namespace {

// A Lamb-Oseen vortex pair on a uniform deformation, at the points of a
// jittered lattice (the field of tests/test_vortex_cells.cpp).
struct Field {
  std::vector<double> x, y, dx, dy;
};

Field vortex_field(double L, double a, unsigned seed, double phase = 0.0) {
  Field f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-0.4 * a, 0.4 * a);
  const double aff[6] = {1e-4, -2e-3, 1e-3, -2e-4, 5e-4, 1.5e-3};
  struct V {
    double x, y, g, R;
  };
  const V vs[2] = {{0.2 + phase, 0.3, 2e-5, 0.06}, {0.42, 0.31 - phase, -2e-5, 0.06}};
  for (double yy = 0.5 * a; yy < L; yy += a)
    for (double xx = 0.5 * a; xx < L; xx += a) {
      const double x = xx + jit(rng), y = yy + jit(rng);
      double ux = aff[0] + aff[1] * x + aff[2] * y, uy = aff[3] + aff[4] * x + aff[5] * y;
      for (const V& v : vs) {
        const double X = x - v.x, Y = y - v.y, r2 = X * X + Y * Y;
        const double s = r2 > 0 ? v.g / (2 * M_PI * r2) * (1 - std::exp(-r2 / (v.R * v.R))) : 0.0;
        ux += -s * Y;
        uy += s * X;
      }
      f.x.push_back(x), f.y.push_back(y), f.dx.push_back(ux), f.dy.push_back(uy);
    }
  return f;
}

// Every 97th point becomes a rattler: its displacement replaced by a random
// one 30 times the field's largest (the measured ratio in a 1000-disk run is
// 15-80).
std::vector<std::uint8_t> rattle(Field& f, unsigned seed) {
  double umax = 0;
  for (std::size_t i = 0; i < f.x.size(); ++i) umax = std::max(umax, std::hypot(f.dx[i], f.dy[i]));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-30 * umax, 30 * umax);
  std::vector<std::uint8_t> r(f.x.size(), 0);
  for (std::size_t i = 13; i < f.x.size(); i += 97) r[i] = 1, f.dx[i] = u(rng), f.dy[i] = u(rng);
  return r;
}

VortexParams grid() {
  VortexParams p;
  p.spacing = 0.01;  // fixed, so that the runs compared use the same grid
  p.kernel = 0.02;
  return p;
}

}  // namespace

TEST(RattlerFreeKinematics, FreeDisksLeaveFitCellsAndFieldUnchanged) {
  const double L = 0.6;
  const Field clean = vortex_field(L, 0.01, 7);
  Field noisy = clean;
  const std::vector<std::uint8_t> rat = rattle(noisy, 3);
  const VortexCells a = find_vortex_cells(clean.x, clean.y, clean.dx, clean.dy, L, L, grid(), rat);
  const VortexCells b = find_vortex_cells(noisy.x, noisy.y, noisy.dx, noisy.dy, L, L, grid(), rat);
  // Left out, the rattlers' motion does not enter any sum: bit-identical.
  for (int k = 0; k < 6; ++k) EXPECT_EQ(a.affine[k], b.affine[k]) << k;
  EXPECT_EQ(a.omega, b.omega);
  ASSERT_EQ(a.cells.size(), 2u);
  ASSERT_EQ(b.cells.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(a.cells[c].cx, b.cells[c].cx);
    EXPECT_EQ(a.cells[c].cy, b.cells[c].cy);
  }
  // And the fit over the backbone is the field's own affine part (the
  // vortices add nearly nothing to a least-squares gradient over the box).
  const double aff[6] = {1e-4, -2e-3, 1e-3, -2e-4, 5e-4, 1.5e-3};
  for (int k : {1, 2, 4, 5}) EXPECT_NEAR(b.affine[k], aff[k], 2e-5) << k;
  // Kept in, the same rattlers ruin it: the check above can fail.
  const VortexCells blind = find_vortex_cells(noisy.x, noisy.y, noisy.dx, noisy.dy, L, L, grid());
  double worst = 0;
  for (int k : {1, 2, 4, 5}) worst = std::max(worst, std::fabs(blind.affine[k] - aff[k]));
  EXPECT_GT(worst, 1e-4);
  EXPECT_NE(blind.cells.size(), 2u);
}

TEST(RattlerFreeKinematics, CorrelationsIgnoreFreeDisksAndSeeTheBackbone) {
  const double L = 0.6;
  // Two cycles with the same backbone field; their rattlers (different
  // disks each cycle) move at random.
  Field f1 = vortex_field(L, 0.01, 7), f2 = f1;
  std::vector<std::uint8_t> r1 = rattle(f1, 1), r2(f2.x.size(), 0);
  {
    std::mt19937 rng(5);
    double umax = 0;
    for (std::size_t i = 0; i < f2.x.size(); ++i) umax = std::max(umax, std::hypot(f2.dx[i], f2.dy[i]));
    std::uniform_real_distribution<double> u(-30 * umax, 30 * umax);
    for (std::size_t i = 40; i < f2.x.size(); i += 89) r2[i] = 1, f2.dx[i] = u(rng), f2.dy[i] = u(rng);
  }
  const VortexCells c1 = find_vortex_cells(f1.x, f1.y, f1.dx, f1.dy, L, L, grid(), r1);
  const VortexCells c2 = find_vortex_cells(f2.x, f2.y, f2.dx, f2.dy, L, L, grid(), r2);
  const CycleField a = make_cycle_field(1, f1.x, f1.y, f1.dx, f1.dy, r1, c1);
  const CycleField b = make_cycle_field(2, f2.x, f2.y, f2.dx, f2.dy, r2, c2);
  const FieldCorrelation c = correlate_fields(b, a);
  EXPECT_EQ(c.lag, 1);
  // On the disks that are no rattler in either cycle both non-affine fields
  // are the same field minus fits over two backbones that differ by 2 x 37
  // of 3600 points; the vortex part's projection on the affine functions
  // differs between them by ~2 % of itself, so 1 - C ~ (2 % x 2 %) / 2 of
  // the non-affine energy: a few 1e-6 (measured 3.2e-6).
  EXPECT_GT(c.nonaffine, 1.0 - 1e-4);
  EXPECT_LE(c.nonaffine, 1.0 + 1e-12);
  int both = 0;
  for (std::size_t i = 0; i < r1.size(); ++i) both += !r1[i] && !r2[i];
  EXPECT_EQ(c.disks, both);
  // With the same rattlers in both cycles (moving differently) the fits are
  // the same numbers: C = 1 to rounding.
  Field f3 = vortex_field(L, 0.01, 7);
  const std::vector<std::uint8_t> r3 = rattle(f3, 9);
  ASSERT_EQ(r3, r1);
  const VortexCells c3 = find_vortex_cells(f3.x, f3.y, f3.dx, f3.dy, L, L, grid(), r3);
  const FieldCorrelation same = correlate_fields(make_cycle_field(2, f3.x, f3.y, f3.dx, f3.dy, r3, c3), a);
  EXPECT_NEAR(same.nonaffine, 1.0, 1e-12);
  EXPECT_NEAR(same.vorticity, 1.0, 1e-12);
  // The vorticity: each cycle's coarse field lacks a different few disks, so
  // its nodes differ slightly; still nearly 1.
  EXPECT_GT(c.vorticity, 0.98);
  EXPECT_GT(c.vorticity_disks, 3000);
  // A rattler-blind analysis sees mostly the rattlers: uncorrelated noise.
  EXPECT_LT(std::fabs(c.nonaffine_all), 0.2);
}

TEST(RattlerFreeKinematics, PersistenceKeepsLagsInOrderAndRestartsAfterAGap) {
  const double L = 0.3;
  FieldPersistence p(3);
  std::vector<std::vector<FieldCorrelation>> rows;
  for (int cycle : {1, 2, 3, 4, 5, 7, 8}) {
    const Field f = vortex_field(L, 0.01, 7, 0.002 * cycle);
    const VortexCells c = find_vortex_cells(f.x, f.y, f.dx, f.dy, L, L, grid());
    rows.push_back(p.update(make_cycle_field(cycle, f.x, f.y, f.dx, f.dy, {}, c)));
  }
  ASSERT_EQ(rows[0].size(), 0u);
  ASSERT_EQ(rows[1].size(), 1u);
  ASSERT_EQ(rows[4].size(), 3u);  // cycle 5: lags 1, 2, 3 (no more than kept)
  for (int k = 0; k < 3; ++k) EXPECT_EQ(rows[4][static_cast<std::size_t>(k)].lag, k + 1);
  // A vortex pair drifting slowly: correlation falls with the lag.
  EXPECT_GT(rows[4][0].nonaffine, rows[4][2].nonaffine);
  EXPECT_EQ(rows[5].size(), 0u);  // cycle 7 after a gap: no cycle 6 to compare with
  ASSERT_EQ(rows[6].size(), 1u);
  EXPECT_EQ(rows[6][0].lag, 1);
}
