// Vortex cells on analytic displacement fields: two counter-rotating
// Lamb-Oseen vortices plus a uniform deformation, sampled at scattered
// points as disk centres would be.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ratchet/vortex.h"

using namespace ratchet;

namespace {

struct Vortex {
  double x, y, gamma, R;  // centre, circulation (m^2), core radius (m)
};

// Lamb-Oseen: u_theta = Gamma / (2 pi r) (1 - exp(-r^2/R^2)), vorticity
// Gamma / (pi R^2) exp(-r^2/R^2).
void add_vortex(const Vortex& v, double x, double y, double& ux, double& uy) {
  const double X = x - v.x, Y = y - v.y, r2 = X * X + Y * Y;
  const double f = r2 > 0 ? v.gamma / (2 * M_PI * r2) * (1 - std::exp(-r2 / (v.R * v.R))) : 0.0;
  ux += -f * Y;
  uy += f * X;
}

struct Field {
  std::vector<double> x, y, dx, dy;
};

// Points on a jittered square lattice of spacing a in [0, L1] x [0, L2].
Field sample(double L1, double L2, double a, const std::vector<Vortex>& vs, const double aff[6], unsigned seed) {
  Field f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-0.4 * a, 0.4 * a);
  for (double yy = 0.5 * a; yy < L2; yy += a)
    for (double xx = 0.5 * a; xx < L1; xx += a) {
      const double x = xx + jit(rng), y = yy + jit(rng);
      double ux = aff[0] + aff[1] * x + aff[2] * y, uy = aff[3] + aff[4] * x + aff[5] * y;
      for (const auto& v : vs) add_vortex(v, x, y, ux, uy);
      f.x.push_back(x), f.y.push_back(y), f.dx.push_back(ux), f.dy.push_back(uy);
    }
  return f;
}

}  // namespace

TEST(VortexCells, FindsTwoCounterRotatingVorticesWithSenseSizeAndStrength) {
  const double L = 0.6, a = 0.01, R = 0.06, G = 2e-5;  // ~3600 "disks"
  const std::vector<Vortex> vs = {{0.2, 0.3, G, R}, {0.42, 0.31, -G, R}};
  // A uniform deformation 30x larger than the vortices' peak displacement
  // (|u|max = 0.064 G / R ~ 2e-5 m): compression, shear and a rigid rotation.
  const double aff[6] = {1e-4, -2e-3, 1e-3, -2e-4, 5e-4, 1.5e-3};
  const Field f = sample(L, L, a, vs, aff, 7);
  VortexParams p;
  p.spacing = 0.01;
  p.kernel = 0.01;
  const VortexCells c = find_vortex_cells(f.x, f.y, f.dx, f.dy, L, L, p);
  ASSERT_EQ(c.nx, 60);
  ASSERT_EQ(c.ny, 60);
  // The affine part is found (the vortex pair contributes a little gradient
  // of its own: the dipole's far field).
  EXPECT_NEAR(c.affine[1], aff[1], 2e-5);
  EXPECT_NEAR(c.affine[5], aff[5], 2e-5);
  ASSERT_EQ(c.cells.size(), 2u);
  // Smoothing a Gaussian vorticity of width R with a Gaussian kernel of sd s
  // gives one of width R' = sqrt(R^2 + 2 s^2).
  const double Rs = std::sqrt(R * R + 2 * p.kernel * p.kernel);
  for (const VortexCell& cell : c.cells) {
    const Vortex& v = cell.sense > 0 ? vs[0] : vs[1];
    EXPECT_EQ(cell.sense, v.gamma > 0 ? 1 : -1);
    EXPECT_NEAR(cell.cx, v.x, 0.5 * p.spacing);
    EXPECT_NEAR(cell.cy, v.y, 0.5 * p.spacing);
    // Okubo-Weiss W = 0 for Lamb-Oseen at r = 1.12 R (rotation dominates
    // inside); the threshold -0.2 sd(W) shrinks the cell a little.
    EXPECT_GT(cell.radius, 0.7 * Rs);
    EXPECT_LT(cell.radius, 1.15 * Rs);
    // Circulation inside a disc of radius a: Gamma (1 - exp(-a^2 / R'^2)).
    const double expect = v.gamma * (1 - std::exp(-cell.radius * cell.radius / (Rs * Rs)));
    EXPECT_NEAR(cell.circulation / expect, 1.0, 0.1);
    // Peak vorticity Gamma / (pi R'^2).
    EXPECT_NEAR(cell.peak / (std::abs(v.gamma) / (M_PI * Rs * Rs)), 1.0, 0.1);
    EXPECT_EQ(cell.rotation > 0, v.gamma > 0);
  }
  // The labels mark the cells' nodes, and the centre node is in its cell.
  const int ic = static_cast<int>(vs[0].x / c.hx), jc = static_cast<int>(vs[0].y / c.hy);
  const int l = c.label[static_cast<std::size_t>(jc) * c.nx + ic];
  ASSERT_GE(l, 0);
  EXPECT_EQ(c.cells[static_cast<std::size_t>(l)].sense, 1);
}

TEST(VortexCells, AffineFieldAloneHasNoCells) {
  const double aff[6] = {1e-4, -2e-3, 1e-3, -2e-4, 5e-4, 1.5e-3};
  const Field f = sample(0.4, 0.3, 0.01, {}, aff, 3);
  const VortexCells c = find_vortex_cells(f.x, f.y, f.dx, f.dy, 0.4, 0.3);
  EXPECT_TRUE(c.cells.empty());
  for (std::size_t q = 0; q < c.omega.size(); ++q)
    if (c.valid[q]) {
      EXPECT_NEAR(c.omega[q], 0.0, 1e-12);
    }
  // Without the affine removal the uniform rotation (a4 - a2 = -5e-4) is the field's vorticity.
  VortexParams keep;
  keep.remove_affine = false;
  const VortexCells k = find_vortex_cells(f.x, f.y, f.dx, f.dy, 0.4, 0.3, keep);
  for (std::size_t q = 0; q < k.omega.size(); ++q)
    if (k.valid[q]) {
      EXPECT_NEAR(k.omega[q], aff[4] - aff[2], 1e-10);
    }
}

TEST(VortexCells, RejectsMismatchedInput) {
  EXPECT_THROW(find_vortex_cells({0, 1}, {0}, {0, 0}, {0, 0}, 1, 1), std::invalid_argument);
  EXPECT_THROW(find_vortex_cells({0}, {0}, {0}, {0}, 0, 1), std::invalid_argument);
}

TEST(VortexTracker, TranslatedCellKeepsItsIdAndNewOnesStartFresh) {
  const double L = 0.5, R = 0.05, G = 2e-5;
  const double none[6] = {0, 0, 0, 0, 0, 0};
  VortexTracker tr;
  int id_a = -1, id_b = -1;
  // Cycle 1-6: vortex A drifts to the right by 0.4 R per cycle; vortex B
  // (opposite sense) lives during cycles 1-3 only; from cycle 5 a vortex C of
  // A's sense appears far away.
  for (int cycle = 1; cycle <= 6; ++cycle) {
    std::vector<Vortex> vs = {{0.12 + 0.02 * (cycle - 1), 0.15, G, R}};
    if (cycle <= 3) vs.push_back({0.35, 0.35, -G, R});
    if (cycle >= 5) vs.push_back({0.38, 0.38, G, R});
    const Field f = sample(L, L, 0.01, vs, none, static_cast<unsigned>(cycle));
    VortexCells c = find_vortex_cells(f.x, f.y, f.dx, f.dy, L, L);
    tr.update(cycle, c);
    ASSERT_EQ(c.cells.size(), vs.size()) << "cycle " << cycle;
    for (const VortexCell& cell : c.cells) {
      if (cell.sense > 0 && cell.cx < 0.3) {
        if (id_a < 0) id_a = cell.id;
        EXPECT_EQ(cell.id, id_a) << "cycle " << cycle;
        EXPECT_EQ(cell.born, 1);
        EXPECT_EQ(cell.age, cycle);
      } else if (cell.sense < 0) {
        if (id_b < 0) id_b = cell.id;
        EXPECT_EQ(cell.id, id_b);
      } else {
        EXPECT_NE(cell.id, id_a);
        EXPECT_NE(cell.id, id_b);
        EXPECT_EQ(cell.born, 5);
      }
    }
  }
  ASSERT_EQ(tr.ended().size(), 1u);
  EXPECT_EQ(tr.ended()[0].id, id_b);
  EXPECT_EQ(tr.ended()[0].lifetime(), 3);
  EXPECT_EQ(tr.ended()[0].sense, -1);
  const auto open = tr.open_lives();
  ASSERT_EQ(open.size(), 2u);
  EXPECT_EQ(tr.next_id(), 3);
  // A gap in the cycles ends everything alive.
  VortexCells empty;
  tr.update(8, empty);
  EXPECT_EQ(tr.ended().size(), 3u);
  EXPECT_TRUE(tr.live().empty());
}
