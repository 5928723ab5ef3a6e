// The CPU half of the renderer and the plots, without GL.
#include <gtest/gtest.h>

#include <cmath>

#include "ratchet/draw/geometry.h"
#include "ratchet/draw/plots.h"
#include "ratchet/draw/view.h"

namespace ratchet::draw {
namespace {

Snapshot grid_snapshot(int n) {
  Snapshot s;
  s.box_w = s.box_h = 1.0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      s.x.push_back((a + 0.5) / n);
      s.y.push_back((b + 0.5) / n);
      s.r.push_back(0.4 / n);
      s.phi.push_back(0.0);
      s.z.push_back(4);
    }
  return s;
}

TEST(Vortex, AffineFieldIsRemovedExactly) {
  Snapshot s = grid_snapshot(12);
  // Box deformation x dL1/L1, y dL2/L2, a shear and a rigid shift.
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    s.dx.push_back(2e-5 + 3e-4 * s.x[i] + 1e-5 * s.y[i]);
    s.dy.push_back(-1e-5 - 5e-4 * s.y[i]);
  }
  const VortexField f = vortex_field(s, DrawParams{});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.affine[1], 3e-4, 1e-12);
  EXPECT_NEAR(f.affine[5], -5e-4, 1e-12);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    EXPECT_NEAR(f.ux[i], 0.0, 1e-15);
    EXPECT_NEAR(f.uy[i], 0.0, 1e-15);
  }
}

TEST(Vortex, RotationalPartSurvivesTheFit) {
  Snapshot s = grid_snapshot(16);
  // A vortex (zero mean, no affine part on a symmetric grid) on top of a compression.
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double X = s.x[i] - 0.5, Y = s.y[i] - 0.5;
    const double g = std::exp(-(X * X + Y * Y) / 0.02);
    s.dx.push_back(-1e-4 * s.x[i] - 1e-3 * Y * g);
    s.dy.push_back(2e-4 * s.y[i] + 1e-3 * X * g);
  }
  DrawParams p;
  p.vortex_clip = 1.0;
  const VortexField f = vortex_field(s, p);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.affine[1], -1e-4, 1e-6);
  EXPECT_NEAR(f.affine[5], 2e-4, 1e-6);
  // Curl of the remainder around the centre is positive (counter-clockwise).
  double curl = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) curl += (s.x[i] - 0.5) * f.uy[i] - (s.y[i] - 0.5) * f.ux[i];
  EXPECT_GT(curl, 0);
  EXPECT_EQ(f.clipped, 0);
}

TEST(Vortex, OutliersAreClippedAndMagnificationIsAutomatic) {
  Snapshot s = grid_snapshot(10);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    s.dx.push_back(1e-6 * std::sin(37.0 * static_cast<double>(i)));
    s.dy.push_back(1e-6 * std::cos(11.0 * static_cast<double>(i)));
  }
  s.dx[17] = 1e-3;  // one runaway disk
  DrawParams p;
  const VortexField f = vortex_field(s, p);
  EXPECT_GE(f.clipped, 1);
  EXPECT_LT(f.clip_length, 1e-4);
  EXPECT_NEAR(f.magnification * f.clip_length, 2.0 * 0.04, 1e-12);  // one mean diameter
  const auto arrows = vortex_arrows(s, f, p, 500.0);
  for (const auto& a : arrows) EXPECT_LE(std::hypot(a.x1 - a.x0, a.y1 - a.y0), 2.0 * 0.04 * 1.0001);
  p.vortex_magnification = 10.0;
  EXPECT_EQ(vortex_field(s, p).magnification, 10.0);
}

TEST(Vortex, NoFieldNoArrows) {
  const Snapshot s = grid_snapshot(4);
  const VortexField f = vortex_field(s, DrawParams{});
  EXPECT_FALSE(f.valid);
  EXPECT_TRUE(vortex_arrows(s, f, DrawParams{}, 100).empty());
}

TEST(Contacts, WidthFollowsNormalForceAndSlidingComesLast) {
  Snapshot s = grid_snapshot(3);
  s.contacts.push_back({0, 1, 10.0, 0, 1, 0, 0, 0, true});
  s.contacts.push_back({1, 2, 40.0, 0, 1, 0, 0, 0, false});
  s.contacts.push_back({2, -1, 20.0, 0, 1, 0, 0.0, 0.1, false});
  DrawParams p;
  const auto segs = contact_segments(s, p);
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_FLOAT_EQ(segs[0].width_px, p.force_width_max_px);  // the largest f_n
  EXPECT_EQ(segs.back().color, to_rgba8(p.sliding_color));
  EXPECT_LT(segs.back().width_px, segs[0].width_px);
  EXPECT_FLOAT_EQ(segs[1].x1, 0.0f);  // wall contact ends at the contact point
  p.wall_contacts = false;
  EXPECT_EQ(contact_segments(s, p).size(), 2u);
}

TEST(View, FitPanZoom) {
  ViewTransform v = ViewTransform::fit(2.0, 1.0, 10, 20, 400, 300, 10);
  EXPECT_DOUBLE_EQ(v.scale, 190.0);  // (400 - 20) / 2
  const Vec2d c = v.to_pixel(1.0, 0.5);
  EXPECT_DOUBLE_EQ(c.x, 210.0);
  EXPECT_DOUBLE_EQ(c.y, 170.0);
  const Vec2d top_left = v.to_pixel(0.0, 1.0);
  EXPECT_LT(top_left.y, c.y);  // y up in the world, down on screen
  const Vec2d w = v.to_world(123, 77);
  v.zoom_at(123, 77, 3.0);
  const Vec2d w2 = v.to_world(123, 77);
  EXPECT_NEAR(w.x, w2.x, 1e-12);
  EXPECT_NEAR(w.y, w2.y, 1e-12);
  const Vec2d before = v.to_pixel(0.3, 0.3);
  v.pan_pixels(5, -7);
  const Vec2d after = v.to_pixel(0.3, 0.3);
  EXPECT_NEAR(after.x - before.x, 5, 1e-9);
  EXPECT_NEAR(after.y - before.y, -7, 1e-9);
}

TEST(Colour, ScalesOfTheFields) {
  Snapshot s = grid_snapshot(5);
  s.r[3] = 0.2;
  DrawParams p;
  p.color = ColorField::radius;
  ColorScale c = color_scale(s, p);
  EXPECT_DOUBLE_EQ(c.hi, 200.0);  // mm
  p.color = ColorField::displacement;
  EXPECT_FALSE(color_scale(s, p).valid);  // no field: said so, not made up
  p.color = ColorField::coordination;
  c = color_scale(s, p);
  EXPECT_EQ(c.map, ColorMap::discrete);
  EXPECT_FALSE(to_rgba8(c.color_of(0)) == to_rgba8(c.color_of(4)));
  ColorField f;
  EXPECT_TRUE(parse_color_field("rotation", f));
  EXPECT_EQ(f, ColorField::rotation);
  EXPECT_FALSE(parse_color_field("bogus", f));
}

TEST(Plot, NiceTicks) {
  double first, step;
  plot::Range r;
  plot::nice_ticks(0.0, 0.2, 5, first, step, r);
  EXPECT_NEAR(step, 0.05, 1e-15);
  EXPECT_LT(r.lo, 0.0);
  EXPECT_GT(r.hi, 0.2);
  EXPECT_NEAR(first, 0.0, 1e-15);
  plot::nice_ticks(3.0, 3.0, 5, first, step, r);  // flat data still get a window
  EXPECT_LT(r.lo, 3.0);
  EXPECT_GT(r.hi, 3.0);
}

TEST(Plot, DecimationKeepsTheEnvelopeWithFewPoints) {
  // 50,000 points over 500 columns (docs/building.md §9).
  std::vector<ImVec2> pts;
  for (int k = 0; k < 50000; ++k)
    pts.push_back(ImVec2(static_cast<float>(k) * 0.01f, 100.0f + 50.0f * std::sin(static_cast<float>(k) * 0.37f)));
  const auto d = plot::decimate(pts, true);
  EXPECT_LE(d.size(), 4u * 500u + 4u);
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : d) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  EXPECT_NEAR(lo, 50.0f, 0.01f);
  EXPECT_NEAR(hi, 150.0f, 0.01f);
  for (std::size_t k = 1; k < d.size(); ++k) EXPECT_GE(d[k].x, d[k - 1].x);
  // A loop (x goes back): distance decimation.
  std::vector<ImVec2> loop;
  for (int k = 0; k <= 20000; ++k) {
    const float a = static_cast<float>(k) * 3.14159265f / 10000;
    loop.push_back(ImVec2(100 + 50 * std::cos(a), 100 + 50 * std::sin(a)));
  }
  const auto dl = plot::decimate(loop, false);
  EXPECT_LT(dl.size(), 700u);  // ~ perimeter / 0.5 px
  EXPECT_GT(dl.size(), 300u);
}

TEST(Plot, SamplesAreSplitIntoCycles) {
  std::vector<SeriesSample> s(9);
  for (int k = 0; k < 9; ++k) s[k].t = 0.25 * k;  // period 1: 0, .25, ... 2
  const auto k = plot::cycle_of_samples(s, {}, 1.0);
  EXPECT_EQ(k[0], 0);
  EXPECT_EQ(k[4], 0);  // t = 1 closes cycle 1
  EXPECT_EQ(k[5], 1);
  EXPECT_EQ(k[8], 1);
  std::vector<CycleRecord> c(2);
  c[0].t = 1.0, c[1].t = 2.0;
  EXPECT_EQ(plot::cycle_of_samples(s, c, 0.0), k);
  const auto loops = plot::loop_series(s, c, 1.0);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[1].x.size(), 5u);  // joined to the sample that closed cycle 1
}

}  // namespace
}  // namespace ratchet::draw
