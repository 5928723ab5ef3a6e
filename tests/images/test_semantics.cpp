// What the pictures mean, checked pixel by pixel against the data: a disk is
// drawn where it is, the gaps between disks are background, a sliding contact
// is red, the loop plot passes where its samples put it, vortex arrows sit on
// the disk centres. Independent of the goldens: they hold after a restyle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixture.h"
#include "ratchet/draw/geometry.h"

namespace ratchet::test {
namespace {

struct Px {
  int r, g, b;
};
Px pixel(const Image& im, double px, double py) {
  const int x = static_cast<int>(std::floor(px)), y = static_cast<int>(std::floor(py));
  if (x < 0 || y < 0 || x >= im.w || y >= im.h) return {-1, -1, -1};
  const auto* p = im.at(x, y);
  return {p[0], p[1], p[2]};
}
int dist(Px a, Px b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }
Px px_of(draw::Rgba8 c) { return {c.r, c.g, c.b}; }
std::string str(Px p) {
  char b[48];
  std::snprintf(b, sizeof b, "(%d,%d,%d)", p.r, p.g, p.b);
  return b;
}

TEST(Semantics, DiskCentreHasTheDiskColour) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::disks, 480, 480);
  const Image im = to_image(r);
  const auto disks = draw::disk_instances(d.snapshot, r.params, r.result.scale);
  int checked = 0;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    if (disks[i].r * r.scene_view.scale < 4) continue;  // too small for a clean centre pixel
    const draw::Vec2d c = r.scene_view.to_pixel(d.snapshot.x[i], d.snapshot.y[i]);
    const Px got = pixel(im, c.x, c.y), want = px_of(disks[i].color);
    EXPECT_LE(dist(got, want), 2) << "disk " << i << " at pixel (" << c.x << ", " << c.y << "): " << str(got)
                                  << " instead of its colour " << str(want);
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // The colours differ between disks (radius field), so the check has teeth.
  EXPECT_NE(disks.front().color, disks[disks.size() / 2].color);
}

TEST(Semantics, GapBetweenDisksIsBackground) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::disks, 480, 480);
  const Image im = to_image(r);
  const Snapshot& s = d.snapshot;
  const draw::ViewTransform& v = r.scene_view;
  const double margin_m = 4.0 / v.scale;  // clear of every disk rim and wall by 4 px
  int gaps = 0;
  for (int py = 0; py < im.h; py += 3)
    for (int px = 0; px < im.w; px += 3) {
      const draw::Vec2d w = v.to_world(px + 0.5, py + 0.5);
      if (w.x < margin_m || w.y < margin_m || w.x > s.box_w - margin_m || w.y > s.box_h - margin_m) continue;
      bool clear = true;
      for (std::size_t i = 0; i < s.x.size() && clear; ++i)
        clear = std::hypot(w.x - s.x[i], w.y - s.y[i]) > s.r[i] + margin_m;
      if (!clear) continue;
      ++gaps;
      const Px got = pixel(im, px + 0.5, py + 0.5);
      EXPECT_EQ(dist(got, {255, 255, 255}), 0) << "gap pixel (" << px << ", " << py << ") is " << str(got);
    }
  EXPECT_GT(gaps, 20) << "the packing should leave gaps to check";
}

TEST(Semantics, SlidingContactIsRedAndOthersGrey) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::contacts, 480, 480);
  const Image im = to_image(r);
  const Snapshot& s = d.snapshot;
  const double fref = draw::force_reference(s, r.params);
  int sliding = 0, holding = 0;
  for (const auto& c : s.contacts) {
    if (c.j < 0) continue;
    if (draw::contact_width_px(c.fn, fref, r.params) < 2.5f) continue;  // thin lines blend with the disks
    const draw::Vec2d m = r.scene_view.to_pixel(0.5 * (s.x[c.i] + s.x[c.j]), 0.5 * (s.y[c.i] + s.y[c.j]));
    const Px got = pixel(im, m.x, m.y);
    if (c.sliding) {
      ++sliding;
      EXPECT_TRUE(got.r >= 180 && got.g <= 90 && got.b <= 90)
          << "sliding contact " << c.i << "-" << c.j << " midpoint " << str(got) << " is not red";
    } else {
      ++holding;
      EXPECT_TRUE(got.r <= 110 && got.g <= 110 && got.b <= 110 && std::abs(got.r - got.b) <= 30)
          << "contact " << c.i << "-" << c.j << " midpoint " << str(got) << " is not dark grey";
    }
  }
  EXPECT_GE(sliding, 1) << "the input should have a visible sliding contact";
  EXPECT_GE(holding, 10);
}

TEST(Semantics, LoopPlotPassesThroughItsSamples) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::loop, 480, 360);
  const Image im = to_image(r);
  const draw::plot::Frame* f = r.plot("loop");
  ASSERT_TRUE(f && f->valid);
  const auto series = draw::plot::loop_series(d.series, d.cycles, d.period);
  ASSERT_GE(series.size(), 2u);  // an older cycle and the highlighted one
  auto near_colour = [&](ImVec2 p, ImU32 col) {
    const Px want{int(col & 255), int((col >> 8) & 255), int((col >> 16) & 255)};
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dist(pixel(im, p.x + static_cast<float>(dx), p.y + static_cast<float>(dy)), want) <= 60) return true;
    return false;
  };
  // The highlighted (current) cycle, drawn on top: nearly every sample is on it.
  const auto& cur = series.back();
  EXPECT_NE(cur.color & 0xFFFFFFu, series.front().color & 0xFFFFFFu) << "the current cycle is not highlighted";
  // The frame's mapping, recomputed here: linear, y up, the data inside.
  for (std::size_t k = 0; k < cur.x.size(); k += 17) {
    const ImVec2 p = f->to_screen(cur.x[k], cur.y[k]);
    EXPECT_NEAR(p.x, f->x0 + (cur.x[k] - f->x.lo) / (f->x.hi - f->x.lo) * (f->x1 - f->x0), 1e-3);
    EXPECT_NEAR(p.y, f->y1 - (cur.y[k] - f->y.lo) / (f->y.hi - f->y.lo) * (f->y1 - f->y0), 1e-3);
    EXPECT_TRUE(f->contains(p));
  }
  int hit = 0;
  for (std::size_t k = 0; k < cur.x.size(); ++k) hit += near_colour(f->to_screen(cur.x[k], cur.y[k]), cur.color);
  EXPECT_GE(hit, static_cast<int>(0.95 * static_cast<double>(cur.x.size()))) << hit << " of " << cur.x.size();
  // An older cycle (faded blue), possibly crossed by the current one.
  const auto& old = series.front();
  int blue = 0;
  for (std::size_t k = 0; k < old.x.size(); ++k) {
    const ImVec2 p = f->to_screen(old.x[k], old.y[k]);
    bool b = false;
    for (int dy = -1; dy <= 1 && !b; ++dy)
      for (int dx = -1; dx <= 1 && !b; ++dx) {
        const Px q = pixel(im, p.x + static_cast<float>(dx), p.y + static_cast<float>(dy));
        b = q.b - q.r >= 40 || dist(q, {222, 84, 20}) <= 60;
      }
    blue += b;
  }
  EXPECT_GE(blue, static_cast<int>(0.9 * static_cast<double>(old.x.size()))) << blue << " of " << old.x.size();
  // Far from every sample the data area shows no curve.
  int empty = 0;
  for (int py = static_cast<int>(f->y0) + 3; py < static_cast<int>(f->y1) - 3; py += 7)
    for (int px = static_cast<int>(f->x0) + 3; px < static_cast<int>(f->x1) - 3; px += 7) {
      bool far = true;
      for (const auto& s : series)
        for (std::size_t k = 0; k < s.x.size() && far; ++k) {
          const ImVec2 q = f->to_screen(s.x[k], s.y[k]);
          far = std::hypot(q.x - static_cast<float>(px), q.y - static_cast<float>(py)) > 8;
        }
      if (!far) continue;
      ++empty;
      const Px got = pixel(im, px + 0.5, py + 0.5);
      EXPECT_TRUE(got.r >= 200 && std::abs(got.r - got.b) <= 10) << "(" << px << ", " << py << ") " << str(got);
    }
  EXPECT_GT(empty, 100);
}

TEST(Semantics, VortexArrowsSitOnDiskCentres) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::vortex, 480, 480);
  const Image im = to_image(r);
  const draw::VortexField f = draw::vortex_field(d.snapshot, r.params);
  ASSERT_TRUE(f.valid);
  int checked = 0;
  for (std::size_t i = 0; i < f.ux.size(); ++i) {
    const double len_px = std::min(std::hypot(f.ux[i], f.uy[i]), f.clip_length) * f.magnification * r.scene_view.scale;
    if (len_px < 10) continue;
    const draw::Vec2d c = r.scene_view.to_pixel(d.snapshot.x[i], d.snapshot.y[i]);
    const Px got = pixel(im, c.x, c.y);
    EXPECT_GE(got.b - got.r, 40) << "no arrow at the centre of disk " << i << ": " << str(got);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Semantics, RattlersAreHollowGreyRingsWithoutArrows) {
  // The vortex view leaves the cycle's rattlers out of its field: no arrow at
  // their centre (the background shows through the ring), grey on the ring.
  const ViewData& d = golden_input();
  const Snapshot& s = d.snapshot;
  ASSERT_EQ(s.rattler.size(), s.x.size()) << "the golden input has no rattler record: regen_goldens.sh --input";
  const RenderedImage r = render_offscreen(d, SnapshotView::vortex, 480, 480);
  const Image im = to_image(r);
  const draw::VortexField f = draw::vortex_field(s, r.params);
  int rings = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!s.rattler[i]) continue;
    EXPECT_EQ(f.ux[i], 0.0);
    EXPECT_EQ(f.uy[i], 0.0);
    const double rpx = s.r[i] * r.scene_view.scale;
    if (rpx < 6) continue;
    const draw::Vec2d c = r.scene_view.to_pixel(s.x[i], s.y[i]);
    const Px centre = pixel(im, c.x, c.y), ring = pixel(im, c.x + 0.85 * rpx, c.y);
    // Under the vorticity shading (translucent) the centre is the shaded
    // background and the ring the shaded grey: far darker (the grey is 140
    // of 255 a channel before shading). An arrow's dark blue at the centre
    // would fail both checks.
    EXPECT_GE(centre.r + centre.g + centre.b - ring.r - ring.g - ring.b, 150)
        << "disk " << i << " centre " << str(centre) << " ring " << str(ring);
    EXPECT_LT(centre.b - centre.r, 40) << "an arrow at rattler " << i << ": " << str(centre);
    ++rings;
  }
  EXPECT_GT(rings, 2);
  EXPECT_EQ(f.rattlers, std::count(s.rattler.begin(), s.rattler.end(), 1));
}

}  // namespace
}  // namespace ratchet::test
