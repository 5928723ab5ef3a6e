// The contact picture, the energy plot, the wall labels and the hover
// tooltip: checked against the data, independent of the goldens.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixture.h"
#include "ratchet/draw/geometry.h"
#include "ratchet/draw/overlay.h"

namespace ratchet::test {
namespace {

int max_channel_diff(const std::uint8_t* p, draw::Rgba8 c) {
  return std::max({std::abs(p[0] - c.r), std::abs(p[1] - c.g), std::abs(p[2] - c.b)});
}

// True when a pixel within `rad` of (px, py) has colour c (to within 40 per channel).
bool colour_near(const Image& im, double px, double py, draw::Rgba8 c, int rad = 1) {
  for (int dy = -rad; dy <= rad; ++dy)
    for (int dx = -rad; dx <= rad; ++dx) {
      const int x = static_cast<int>(std::floor(px)) + dx, y = static_cast<int>(std::floor(py)) + dy;
      if (x < 0 || y < 0 || x >= im.w || y >= im.h) continue;
      if (max_channel_diff(im.at(x, y), c) <= 40) return true;
    }
  return false;
}

TEST(Semantics, EmbeddedArrowsLeaveTheirContactPointsInTheirColours) {
  const ViewData& d = golden_input();
  ASSERT_FALSE(d.snapshot.embedded.empty()) << "the input records the contact picture";
  const RenderedImage r = render_offscreen(d, SnapshotView::embedded, 480, 480);
  const Image im = to_image(r);
  ASSERT_TRUE(r.result.embedded.valid);
  const double mag = r.result.embedded.magnification, clip = r.result.embedded.clip_length;
  const draw::Rgba8 ci = draw::to_rgba8(r.params.embedded_i_color), cj = draw::to_rgba8(r.params.embedded_j_color);
  int checked = 0, found = 0;
  auto check = [&](const EmbeddedContactDisplacement& e, double ux, double uy, draw::Rgba8 c) {
    // At 60 % of the drawn length: past the contact point, before the head strokes.
    const draw::Vec2d p = r.scene_view.to_pixel(e.cx + 0.6 * ux * mag, e.cy + 0.6 * uy * mag);
    ++checked;
    found += colour_near(im, p.x, p.y, c);
  };
  for (const auto& e : d.snapshot.embedded) {
    const double li = std::hypot(e.six, e.siy), lj = std::hypot(e.sjx, e.sjy);
    if (li > clip || lj > clip) continue;  // clipped: drawn shorter than the data
    const double pxi = li * mag * r.scene_view.scale, pxj = lj * mag * r.scene_view.scale;
    // j's arrow is drawn after i's: it shows wherever it is long enough to sample.
    if (pxj >= 8) check(e, e.sjx, e.sjy, cj);
    // i's shows where j's does not cover it: j's points elsewhere or ends before.
    const double cosang = (e.six * e.sjx + e.siy * e.sjy) / std::max(li * lj, 1e-300);
    if (pxi >= 8 && (cosang < 0.5 || lj < 0.4 * li)) check(e, e.six, e.siy, ci);
  }
  ASSERT_GE(checked, 20) << "the input should have visible arrows of both kinds";
  // Arrows of other contacts can cross a sample point; nearly all must show.
  EXPECT_GE(found, static_cast<int>(0.9 * checked)) << found << " of " << checked;
}

TEST(Semantics, EmbeddedViewWithoutTheRecordSaysHowToGetIt) {
  ViewData d = golden_input();
  d.snapshot.embedded.clear();
  const RenderedImage r = render_offscreen(d, SnapshotView::embedded, 480, 480);
  EXPECT_FALSE(r.result.embedded.valid);
}

TEST(Semantics, EnergyPlotPutsTheLedgerWhereTheRecordsSay) {
  const ViewData& d = golden_input();
  const RenderedImage r = render_offscreen(d, SnapshotView::energy, 480, 360);
  const Image im = to_image(r);
  const draw::plot::Frame* f = r.plot("energy");
  ASSERT_TRUE(f && f->valid);
  const auto series = draw::plot::energy_series(d.cycles);
  ASSERT_EQ(series.size(), 5u);
  EXPECT_EQ(series[0].y.back(), d.cycles.back().work);
  EXPECT_EQ(series[1].y.back(), d.cycles.back().friction);
  // Each cycle's marker sits at its value, in the series' colour.
  int hits = 0, total = 0;
  for (const auto& s : series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const ImVec2 p = f->to_screen(s.x[k], s.y[k]);
      const draw::Rgba8 c{static_cast<std::uint8_t>(s.color & 255), static_cast<std::uint8_t>((s.color >> 8) & 255),
                          static_cast<std::uint8_t>((s.color >> 16) & 255), 255};
      ++total;
      hits += colour_near(im, p.x, p.y, c, 1);
    }
  // Markers of close values (imbalance ~ 0 next to the stored energy) may cover each other.
  EXPECT_GE(hits, total - 2) << hits << " of " << total;
}

TEST(Semantics, EnergyPlotWithoutALedgerIsEmpty) {
  std::vector<CycleRecord> c(3);
  for (int k = 0; k < 3; ++k) c[k].cycle = k + 1;
  EXPECT_TRUE(draw::plot::energy_series(c).empty());
}

TEST(Overlay, WallLabelsAreTheMeasuredStressesInP0) {
  const ViewData& d = golden_input();
  const Snapshot& s = d.snapshot;
  ASSERT_GT(s.p0, 0);
  char want[96];
  std::snprintf(want, sizeof want, "top wall: sigma2 = %.3f P0 (applied %.3f)", s.sigma2_wall / s.p0, s.sigma2 / s.p0);
  EXPECT_EQ(draw::wall_label(s, 1), want);
  // The measured stress is what the disks push with: the wall contacts' normal forces / wall length.
  double top = 0;
  for (const auto& c : s.contacts)
    if (c.j == -4) top += c.fn;
  EXPECT_NEAR(s.sigma2_wall, top / s.box_w, 1e-9 * std::abs(top / s.box_w));
}

TEST(Overlay, PickAndTooltipNameTheDiskAndItsContacts) {
  const ViewData& d = golden_input();
  const Snapshot& s = d.snapshot;
  // The disk with the most contacts.
  int k = 0;
  for (int i = 0; i < static_cast<int>(s.z.size()); ++i)
    if (s.z[i] > s.z[k]) k = i;
  EXPECT_EQ(draw::pick_disk(s, s.x[k], s.y[k]), k);
  EXPECT_EQ(draw::pick_disk(s, s.x[k] + 0.999 * s.r[k], s.y[k]), k);
  EXPECT_EQ(draw::pick_disk(s, -1.0, -1.0), -1);
  const std::string t = draw::disk_tooltip(s, k);
  EXPECT_NE(t.find("disk " + std::to_string(k) + " "), std::string::npos) << t;
  int lines = 0;
  for (const auto& c : s.contacts)
    if (c.i == k || c.j == k) {
      ++lines;
      const int other = c.i == k ? c.j : c.i;
      if (other >= 0) {
        EXPECT_NE(t.find("disk " + std::to_string(other) + " "), std::string::npos) << t;
      }
    }
  EXPECT_GE(lines, s.z[k]);  // z counts disk-disk contacts; walls add lines
  EXPECT_EQ(static_cast<int>(std::count(t.begin(), t.end(), '\n')), 2 + lines) << t;
}

}  // namespace
}  // namespace ratchet::test
