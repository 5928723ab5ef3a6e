// The vortex view's shading and cells, and the vorticity colour field: on a
// synthetic field with one known vortex, and pixel by pixel on the goldens' input.
#include <gtest/gtest.h>

#include <cmath>

#include "fixture.h"
#include "ratchet/draw/geometry.h"

namespace ratchet::test {
namespace {

// Disks on a square lattice in a unit box, displaced by a counter-clockwise
// Gaussian vortex centred at (0.5, 0.5): u = w(r) (-(y - 0.5), x - 0.5).
Snapshot lattice_with_vortex(int n = 24, double strength = 1e-3, double width = 0.12) {
  Snapshot s;
  s.box_w = s.box_h = 1.0;
  const double h = 1.0 / n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      const double rx = x - 0.5, ry = y - 0.5, w = strength * std::exp(-(rx * rx + ry * ry) / (2 * width * width));
      s.x.push_back(x);
      s.y.push_back(y);
      s.r.push_back(0.45 * h);
      s.phi.push_back(0.0);
      s.z.push_back(4);
      s.dx.push_back(-w * ry);
      s.dy.push_back(w * rx);
    }
  return s;
}

TEST(VortexView, OneCounterClockwiseCellWhereTheVortexIs) {
  const Snapshot s = lattice_with_vortex();
  const auto cells = draw::vortex_cells_of(s);
  ASSERT_TRUE(cells);
  ASSERT_GE(cells->cells.size(), 1u);
  const VortexCell& c = cells->cells.front();  // by decreasing |circulation|
  EXPECT_EQ(c.sense, 1);
  EXPECT_NEAR(c.cx, 0.5, 0.05);
  EXPECT_NEAR(c.cy, 0.5, 0.05);

  // The colour field: vorticity at the disks, largest at the centre. The
  // analytic vorticity there is 2 * strength (the field turns rigidly by
  // `strength` near r = 0); coarse-graining over ~one spacing lowers it a little.
  const std::vector<double> w = draw::disk_vorticity(s, *cells);
  std::size_t centre = 0, corner = 0;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    if (std::hypot(s.x[k] - 0.5, s.y[k] - 0.5) < std::hypot(s.x[centre] - 0.5, s.y[centre] - 0.5)) centre = k;
    if (std::hypot(s.x[k], s.y[k]) < std::hypot(s.x[corner], s.y[corner])) corner = k;
  }
  EXPECT_GT(w[centre], 0.5 * 2e-3);
  EXPECT_LT(w[centre], 1.1 * 2e-3);
  EXPECT_LT(std::abs(w[corner]), 0.1 * w[centre]);

  draw::DrawParams p;
  p.color = draw::ColorField::vorticity;
  const draw::ColorScale sc = draw::color_scale(s, p, cells.get());
  ASSERT_TRUE(sc.valid);
  EXPECT_DOUBLE_EQ(sc.lo, -sc.hi);
  const auto disks = draw::disk_instances(s, p, sc, cells.get());
  EXPECT_GT(disks[centre].color.r, disks[centre].color.b + 60) << "counter-clockwise is red";

  // Outlines: a ring of the cell's radius at its centroid, in the ccw colour.
  const auto rings = draw::cell_outlines(*cells, p);
  ASSERT_EQ(rings.size(), 40 * cells->cells.size());
  for (int k = 0; k < 40; ++k) {
    EXPECT_NEAR(std::hypot(rings[k].x0 - c.cx, rings[k].y0 - c.cy), c.radius, 1e-6);
    EXPECT_EQ(rings[k].color, draw::to_rgba8(p.cell_ccw_color));
  }
  // Shading: one rectangle per valid node, tiling the node rows.
  const auto shade = draw::vorticity_shading(*cells, p, 500.0, draw::vorticity_range(*cells, 0.98));
  std::size_t valid = 0;
  for (auto v : cells->valid) valid += v != 0;
  EXPECT_EQ(shade.size(), valid);
}

TEST(VortexView, NoFieldNoCells) {
  Snapshot s = lattice_with_vortex();
  s.dx.clear();
  s.dy.clear();
  EXPECT_FALSE(draw::vortex_cells_of(s));
  draw::DrawParams p;
  p.color = draw::ColorField::vorticity;
  EXPECT_FALSE(draw::color_scale(s, p).valid);
}

TEST(VortexView, CellRingsAreDrawnWhereTheCellsAre) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::vortex, 480, 480);
  ASSERT_TRUE(r.result.cells);
  ASSERT_FALSE(r.result.cells->cells.empty()) << "the input should have vortex cells";
  const Image im = to_image(r);
  int on = 0, total = 0;
  for (const VortexCell& c : r.result.cells->cells) {
    const draw::Rgba8 want = draw::to_rgba8(c.sense > 0 ? r.params.cell_ccw_color : r.params.cell_cw_color);
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * (k + 0.5) / 16;
      const draw::Vec2d p = r.scene_view.to_pixel(c.cx + c.radius * std::cos(a), c.cy + c.radius * std::sin(a));
      if (p.x < 0 || p.y < 0 || p.x >= im.w || p.y >= im.h) continue;
      ++total;
      bool hit = false;
      for (int dy = -1; dy <= 1 && !hit; ++dy)
        for (int dx = -1; dx <= 1 && !hit; ++dx) {
          const auto* px = im.at(static_cast<int>(p.x) + dx, static_cast<int>(p.y) + dy);
          hit = std::abs(px[0] - want.r) <= 45 && std::abs(px[1] - want.g) <= 45 && std::abs(px[2] - want.b) <= 45;
        }
      on += hit;
    }
  }
  ASSERT_GT(total, 16);
  // Arrows cross the rings here and there.
  EXPECT_GE(on, static_cast<int>(0.8 * total)) << on << " of " << total;
}

}  // namespace
}  // namespace ratchet::test
