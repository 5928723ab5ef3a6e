// The report's figures, drawn with the viewer's plot widgets (ratchet/draw/plots.h)
// and renderer on one OffscreenRenderer, as `ratchet snapshot` draws its views.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ratchet/draw/colormap.h"
#include "ratchet/draw/geometry.h"
#include "ratchet/draw/view.h"
#include "report.h"
#include "snapshot_render.h"

namespace fs = std::filesystem;

namespace ratchet {
namespace {

namespace pl = draw::plot;

ImU32 palette(int k) {
  static const ImU32 c[] = {IM_COL32(31, 90, 180, 255),  IM_COL32(222, 84, 20, 255),  IM_COL32(40, 150, 60, 255),
                            IM_COL32(150, 50, 160, 255), IM_COL32(120, 120, 120, 255), IM_COL32(200, 160, 0, 255),
                            IM_COL32(0, 160, 170, 255),  IM_COL32(170, 30, 60, 255)};
  return c[((k % 8) + 8) % 8];
}

// A legend line per series (its colour; 0: a note without a sample), drawn
// as a line or, for points alone, as their marker.
struct LegendLine {
  std::string text;
  ImU32 color = 0;
  bool line = true;
};

void legend(ImDrawList* dl, const pl::Frame& f, const Figure& fig, const std::vector<LegendLine>& lines) {
  if (lines.empty()) return;
  float w = 0;
  for (const auto& l : lines) w = std::max(w, ImGui::CalcTextSize(l.text.c_str()).x);
  const float lh = ImGui::GetTextLineHeight() + 2;
  const float bw = w + 30, bh = lh * static_cast<float>(lines.size()) + 5;
  const PixelPoint at = legend_place(fig, f.x0, f.y0, f.x1, f.y1, bw, bh, [&](double x, double y) {
    const ImVec2 p = f.to_screen(x, y);
    return PixelPoint{p.x, p.y};
  });
  const ImVec2 p0(static_cast<float>(at.x) + 4, static_cast<float>(at.y) + 3);
  dl->AddRectFilled(ImVec2(p0.x - 4, p0.y - 3), ImVec2(p0.x - 4 + bw, p0.y - 3 + bh), IM_COL32(255, 255, 255, 225));
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const float y = p0.y + lh * static_cast<float>(k);
    const LegendLine& l = lines[k];
    const float ym = y + lh * 0.5f;
    if (l.color != 0 && l.line) dl->AddLine(ImVec2(p0.x, ym), ImVec2(p0.x + 16, ym), l.color, 2.5f);
    else if (l.color != 0) dl->AddRectFilled(ImVec2(p0.x + 6, ym - 2), ImVec2(p0.x + 10, ym + 2), l.color);
    dl->AddText(ImVec2(p0.x + 22, y), IM_COL32(30, 30, 30, 255), l.text.c_str());
  }
}

void draw_figure(const Figure& fig_in, float W, float H, RenderedImage& img) {
  const bool log = fig_in.log_xy && all_positive(fig_in);
  const bool log_x = !log && fig_in.log_x && all_positive(fig_in, false);
  Figure fig = log ? log_axes(fig_in) : log_x ? log_axes(fig_in, false) : fig_in;
  if (fig_in.log_xy && !log) fig.notes.push_back("linear axes: a value is not positive");
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  pl::Axes ax;
  ax.title = fig.title;
  ax.xlabel = fig.xlabel;
  ax.ylabel = fig.ylabel;
  ax.y_include_zero = fig.y_include_zero;
  ax.empty_note = "no finished runs with this quantity";
  // Ranges by hand so that error bars fit inside.
  const FigureRange range = data_range(fig);
  double xlo = range.xlo, xhi = range.xhi, ylo = range.ylo, yhi = range.yhi;
  std::vector<pl::Series> series;
  if (xlo <= xhi) {
    if (fig.y_include_zero) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
    if (fig.legend_room > 0 && fig.legend_room < 1) yhi += (yhi - ylo) * fig.legend_room / (1 - fig.legend_room);
    double first, step;
    nice_ticks(xlo, xhi, 6, first, step, ax.x);
    nice_ticks(ylo, yhi, 6, first, step, ax.y);
    ax.auto_x = ax.auto_y = false;
    for (const auto& s : fig.series) {
      pl::Series p;
      p.name = s.name;
      p.color = palette(s.color);
      p.thickness = s.line ? s.thickness : 0.0f;
      p.markers = s.markers;
      for (std::size_t k = 0; k < s.x.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) p.x.push_back(s.x[k]), p.y.push_back(s.y[k]);
      series.push_back(std::move(p));
    }
  }
  const pl::Frame f = pl::draw_plot(dl, ImVec2(0, 0), ImVec2(W, H), ax, series);
  img.plots.emplace_back(fig.file, f);
  if (!f.valid) return;
  dl->PushClipRect(ImVec2(f.x0, f.y0), ImVec2(f.x1, f.y1), true);
  for (const auto& s : fig.series)
    for (std::size_t k = 0; k < std::max(s.err.size(), s.bar_lo.size()) && k < s.x.size(); ++k) {
      const bool ends = k < s.bar_lo.size();
      if (!std::isfinite(s.y[k]) || (ends ? !(s.bar_hi[k] > s.bar_lo[k]) : !(s.err[k] > 0))) continue;
      const ImVec2 a = f.to_screen(s.x[k], ends ? s.bar_lo[k] : s.y[k] - s.err[k]),
                   b = f.to_screen(s.x[k], ends ? s.bar_hi[k] : s.y[k] + s.err[k]);
      dl->AddLine(a, b, palette(s.color), 1.2f);
      dl->AddLine(ImVec2(a.x - 3, a.y), ImVec2(a.x + 3, a.y), palette(s.color), 1.2f);
      dl->AddLine(ImVec2(b.x - 3, b.y), ImVec2(b.x + 3, b.y), palette(s.color), 1.2f);
    }
  dl->PopClipRect();
  std::vector<LegendLine> lines;
  for (const auto& s : fig.series)
    if (!s.name.empty()) lines.push_back({s.name, palette(s.color), s.line});
  for (const auto& n : fig.notes) lines.push_back({n, 0, true});
  legend(dl, f, fig, lines);
}

// Left: the disks with the per-cycle displacement arrows (affine part
// removed) and the cells as circles; right: the coarse-grained vorticity with
// the cells' nodes outlined. Red: counter-clockwise, blue: clockwise.
void draw_vortex(draw::Renderer& renderer, const VortexFigure& v, int w, int h, RenderedImage& img) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const float W = static_cast<float>(w), H = static_cast<float>(h), split = std::floor(0.5f * W), top = 28;
  dl->AddText(ImVec2(8, 6), IM_COL32(30, 30, 30, 255), v.title.c_str());
  draw::DrawParams p;
  p.vortex = true;
  p.color = draw::ColorField::uniform;
  p.clear = false;
  const draw::ViewTransform view =
      draw::ViewTransform::fit(v.snapshot.box_w, v.snapshot.box_h, 0, top, split, H - top, 10.0);
  img.scene_view = view;
  img.has_scene = true;
  img.result = renderer.draw(v.snapshot, p, view, w, h);
  const ImU32 ccw = IM_COL32(210, 30, 30, 255), cw = IM_COL32(20, 60, 210, 255);
  for (const auto& c : v.cells.cells) {
    const draw::Vec2d q = view.to_pixel(c.cx, c.cy);
    dl->AddCircle(ImVec2(static_cast<float>(q.x), static_cast<float>(q.y)),
                  static_cast<float>(c.radius * view.scale), c.sense > 0 ? ccw : cw, 48, 2.5f);
    if (c.id < 0) continue;  // untracked
    char id[16];
    std::snprintf(id, sizeof id, "%d", c.id);
    dl->AddText(ImVec2(static_cast<float>(q.x) - 4, static_cast<float>(q.y) - 7), c.sense > 0 ? ccw : cw, id);
  }
  // The vorticity map, symmetric colour range at the 98 % quantile of |omega|.
  const VortexCells& g = v.cells;
  const draw::ViewTransform right =
      draw::ViewTransform::fit(v.snapshot.box_w, v.snapshot.box_h, split, top, W - split, H - top - 22, 10.0);
  std::vector<double> mag;
  for (std::size_t k = 0; k < g.omega.size(); ++k)
    if (g.valid[k]) mag.push_back(std::abs(g.omega[k]));
  std::sort(mag.begin(), mag.end());
  const double range = mag.empty() ? 1.0 : std::max(mag[static_cast<std::size_t>(0.98 * static_cast<double>(mag.size() - 1))], 1e-300);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * g.nx + i;
      const draw::Vec2d a = right.to_pixel(i * g.hx, (j + 1) * g.hy), b = right.to_pixel((i + 1) * g.hx, j * g.hy);
      const ImVec2 pa(static_cast<float>(a.x), static_cast<float>(a.y)), pb(static_cast<float>(b.x), static_cast<float>(b.y));
      if (!g.valid[k]) {
        dl->AddRectFilled(pa, pb, IM_COL32(200, 200, 200, 255));
        continue;
      }
      dl->AddRectFilled(pa, pb, draw::to_imgui(draw::colormap(draw::ColorMap::diverging, 0.5 + 0.5 * g.omega[k] / range)));
      if (g.label[k] >= 0) dl->AddRect(pa, pb, g.cells[g.label[k]].sense > 0 ? ccw : cw, 0, 0, 1.5f);
    }
  char cap[160];
  std::snprintf(cap, sizeof cap, "vorticity per cycle, colours +-%.2g", range);
  dl->AddText(ImVec2(split + 8, H - 20), IM_COL32(30, 30, 30, 255), cap);
}

void draw_regimes(const RegimeFigure& r, float W, float H) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  dl->AddText(ImVec2(8, 6), IM_COL32(30, 30, 30, 255), r.title.c_str());
  const auto& m = r.map;
  if (m.delta_sigma.empty() || m.mu.empty()) return;
  const float x0 = 80, y0 = 40, x1 = W - 20, y1 = H - 60;
  const float cw = (x1 - x0) / static_cast<float>(m.delta_sigma.size()), ch = (y1 - y0) / static_cast<float>(m.mu.size());
  auto color = [](const std::string& name) {
    if (name == "shakedown") return IM_COL32(120, 190, 120, 255);
    if (name == "ratcheting") return IM_COL32(240, 190, 80, 255);
    if (name == "collapse") return IM_COL32(220, 90, 80, 255);
    if (name == "relaxing") return IM_COL32(130, 170, 220, 255);
    if (name == "none") return IM_COL32(245, 245, 245, 255);
    return IM_COL32(190, 190, 190, 255);
  };
  for (std::size_t j = 0; j < m.mu.size(); ++j)
    for (std::size_t i = 0; i < m.delta_sigma.size(); ++i) {
      const RegimeCell& c = m.at(i, j);
      const float fi = static_cast<float>(i), fj = static_cast<float>(j);
      const ImVec2 a(x0 + cw * fi, y1 - ch * (fj + 1)), b(x0 + cw * (fi + 1), y1 - ch * fj);
      dl->AddRectFilled(a, b, color(c.majority));
      dl->AddRect(a, b, IM_COL32(255, 255, 255, 255), 0, 0, 2);
      char t[96];
      std::snprintf(t, sizeof t, "%s\n%d/%d/%d/%d/%d", c.majority.c_str(), c.shakedown, c.ratcheting, c.collapse,
                    c.relaxing, c.undetermined);
      dl->AddText(ImVec2(a.x + 6, a.y + 6), IM_COL32(20, 20, 20, 255), t);
    }
  char t[64];
  for (std::size_t i = 0; i < m.delta_sigma.size(); ++i) {
    std::snprintf(t, sizeof t, "%g", m.delta_sigma[i]);
    dl->AddText(ImVec2(x0 + cw * (static_cast<float>(i) + 0.5f) - 10, y1 + 6), IM_COL32(30, 30, 30, 255), t);
  }
  for (std::size_t j = 0; j < m.mu.size(); ++j) {
    std::snprintf(t, sizeof t, "%g", m.mu[j]);
    dl->AddText(ImVec2(x0 - 40, y1 - ch * (static_cast<float>(j) + 0.5f) - 7), IM_COL32(30, 30, 30, 255), t);
  }
  dl->AddText(ImVec2(0.5f * (x0 + x1) - 60, y1 + 26), IM_COL32(30, 30, 30, 255),
              "delta sigma / P0   (runs: shakedown/ratcheting/collapse/relaxing/undetermined)");
  dl->AddText(ImVec2(8, 0.5f * (y0 + y1)), IM_COL32(30, 30, 30, 255), "mu");
}

}  // namespace

std::vector<std::string> render_report_figures(const std::string& out_dir, int width, int height,
                                               const std::vector<Figure>& figures,
                                               const std::vector<VortexFigure>& vortex,
                                               const std::vector<RegimeFigure>& regimes) {
  std::vector<std::string> written;
  OffscreenRenderer r(width, height);
  const float W = static_cast<float>(width), H = static_cast<float>(height);
  auto save = [&](const std::string& name, const RenderedImage& img) {
    const std::string path = (fs::path(out_dir) / name).string();
    write_png(path, img.width, img.height, img.rgb);
    written.push_back(path);
  };
  for (const auto& f : figures)
    save(f.file, r.render_custom([&](draw::Renderer&, RenderedImage& img) { draw_figure(f, W, H, img); }));
  for (const auto& v : vortex)
    save(v.file, r.render_custom([&](draw::Renderer& rr, RenderedImage& img) { draw_vortex(rr, v, width, height, img); }));
  for (const auto& g : regimes)
    save(g.file, r.render_custom([&](draw::Renderer&, RenderedImage&) { draw_regimes(g, W, H); }));
  return written;
}

}  // namespace ratchet
