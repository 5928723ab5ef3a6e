#include "ratchet/draw/plots.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

namespace ratchet::draw::plot {

ImVec2 Frame::to_screen(double vx, double vy) const {
  const double fx = x.hi > x.lo ? (vx - x.lo) / (x.hi - x.lo) : 0.5;
  const double fy = y.hi > y.lo ? (vy - y.lo) / (y.hi - y.lo) : 0.5;
  return {static_cast<float>(x0 + fx * (x1 - x0)), static_cast<float>(y1 - fy * (y1 - y0))};
}

void nice_ticks(double lo, double hi, int target_ticks, double& first, double& step, Range& range) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo <= std::max(std::abs(lo), std::abs(hi)) * 1e-12) {  // a flat line: open a window around it
    const double d = std::max(std::abs(lo) * 0.1, 1e-12);
    lo -= d;
    hi += d;
  }
  // The data plus 4 % on each side (curves do not run along the frame), and
  // ticks at the multiples of a 1-2-5 step inside.
  const double pad = 0.04 * (hi - lo);
  range.lo = lo - pad;
  range.hi = hi + pad;
  const double raw = (range.hi - range.lo) / std::max(target_ticks, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  step = (norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0) * mag;
  first = std::ceil(range.lo / step - 1e-9) * step;
}

std::vector<ImVec2> decimate(const std::vector<ImVec2>& pts, bool monotonic_x) {
  std::vector<ImVec2> out;
  if (pts.size() < 3) return pts;
  out.reserve(std::min<std::size_t>(pts.size(), 4096));
  if (monotonic_x) {
    // Per pixel column keep the first point, the extremes in their order and
    // the last: the drawn envelope is exact, the point count ~ 2-4 per column.
    std::size_t k = 0;
    while (k < pts.size()) {
      const float col = std::floor(pts[k].x);
      std::size_t e = k, lo = k, hi = k;
      while (e < pts.size() && std::floor(pts[e].x) == col) {
        if (pts[e].y < pts[lo].y) lo = e;
        if (pts[e].y > pts[hi].y) hi = e;
        ++e;
      }
      std::size_t keep[4] = {k, std::min(lo, hi), std::max(lo, hi), e - 1};
      for (std::size_t q = 0; q < 4; ++q)
        if (q == 0 || keep[q] != keep[q - 1]) out.push_back(pts[keep[q]]);
      k = e;
    }
  } else {
    // Any curve (a loop doubles back): drop points closer than half a pixel
    // to the last kept one.
    out.push_back(pts.front());
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
      const float dx = pts[k].x - out.back().x, dy = pts[k].y - out.back().y;
      if (dx * dx + dy * dy >= 0.25f) out.push_back(pts[k]);
    }
    out.push_back(pts.back());
  }
  return out;
}

namespace {

// Tick labels: plain "%g" for ordinary magnitudes; for tiny or huge ones a
// common power of ten goes into the axis label ("gamma  [x1e-4]").
int label_exponent(const Range& r) {
  const double m = std::max(std::abs(r.lo), std::abs(r.hi));
  if (m <= 0 || !std::isfinite(m)) return 0;
  const int e = static_cast<int>(std::floor(std::log10(m)));
  return (e <= -3 || e >= 4) ? e : 0;
}

std::string with_exponent(const std::string& label, int e) {
  if (e == 0) return label;
  char b[32];
  std::snprintf(b, sizeof b, "  [x1e%d]", e);
  return label + b;
}

void tick_label(char* buf, std::size_t n, double v, double step, int e) {
  const double s = std::pow(10.0, -e);
  double x = v * s;
  if (std::abs(x) < step * s * 1e-6) x = 0.0;  // no "-1.2e-17" at zero
  std::snprintf(buf, n, "%.4g", x);
}

bool data_range(const std::vector<Series>& series, bool use_x, double& lo, double& hi) {
  lo = DBL_MAX, hi = -DBL_MAX;
  for (const auto& s : series)
    for (double v : use_x ? s.x : s.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  return lo <= hi;
}

void polyline_chunked(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, float thickness) {
  // Chunks of 2000 points (~12k vertices with antialiasing) stay far from the
  // 16-bit index limit of one draw command; consecutive chunks share a point.
  constexpr std::size_t kChunk = 2000;
  for (std::size_t a = 0; a + 1 < pts.size(); a += kChunk - 1) {
    const std::size_t n = std::min(kChunk, pts.size() - a);
    dl->AddPolyline(pts.data() + a, static_cast<int>(n), col, ImDrawFlags_None, thickness);
  }
}

}  // namespace

Frame draw_plot(ImDrawList* dl, ImVec2 p0, ImVec2 p1, const Axes& axes, const std::vector<Series>& series,
                const Style& st) {
  Frame f;
  dl->AddRectFilled(p0, p1, st.background);
  f.x0 = std::floor(p0.x + st.pad_left);
  f.x1 = std::floor(p1.x - st.pad_right);
  f.y0 = std::floor(p0.y + st.pad_top);
  f.y1 = std::floor(p1.y - st.pad_bottom);
  const float fs = ImGui::GetFontSize();
  // Row 1: the title, centred; row 2: the y label over the y axis.
  if (!axes.title.empty()) {
    const ImVec2 ts = ImGui::CalcTextSize(axes.title.c_str());
    // Centred over the plot area, but inside the widget when that is narrow.
    const float tx = std::max(p0.x + 4, std::min(0.5f * (f.x0 + f.x1 - ts.x), p1.x - 4 - ts.x));
    dl->AddText(ImVec2(std::floor(tx), p0.y + 3), st.text, axes.title.c_str());
  }
  if (f.x1 - f.x0 < 20 || f.y1 - f.y0 < 20) return f;  // too small to say anything

  double xlo, xhi, ylo, yhi;
  const bool have_x = data_range(series, true, xlo, xhi), have_y = data_range(series, false, ylo, yhi);
  const bool have = have_x && have_y;
  if (!axes.auto_x) xlo = axes.x.lo, xhi = axes.x.hi;
  if (!axes.auto_y) ylo = axes.y.lo, yhi = axes.y.hi;
  if (!have && axes.auto_x) xlo = 0, xhi = 1;
  if (!have && axes.auto_y) ylo = 0, yhi = 1;
  if (axes.y_include_zero && axes.auto_y) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
  double xfirst, xstep, yfirst, ystep;
  nice_ticks(xlo, xhi, std::max(2, static_cast<int>((f.x1 - f.x0) / 100)), xfirst, xstep, f.x);
  nice_ticks(ylo, yhi, std::max(2, static_cast<int>((f.y1 - f.y0) / 60)), yfirst, ystep, f.y);
  if (!axes.auto_x) f.x = axes.x;
  if (!axes.auto_y) f.y = axes.y;
  // A quantity that starts at zero sits on the axis, no padding below it.
  if (axes.y_include_zero && axes.auto_y && ylo == 0.0) {
    f.y.lo = 0.0;
    yfirst = 0.0;
  }
  f.valid = have;

  // Grid and ticks.
  const int ex = label_exponent(f.x), ey = label_exponent(f.y);
  char buf[64];
  for (int k = 0; k < 200; ++k) {
    const double v = xfirst + k * xstep;
    if (v > f.x.hi + 1e-9 * xstep) break;
    if (v < f.x.lo - 1e-9 * xstep) continue;
    const float px = std::floor(f.to_screen(v, 0).x) + 0.5f;
    dl->AddLine(ImVec2(px, f.y0), ImVec2(px, f.y1), st.grid);
    tick_label(buf, sizeof buf, v, xstep, ex);
    const float w = ImGui::CalcTextSize(buf).x;
    dl->AddText(ImVec2(std::floor(px - 0.5f * w), f.y1 + 3), st.text, buf);
  }
  for (int k = 0; k < 200; ++k) {
    const double v = yfirst + k * ystep;
    if (v > f.y.hi + 1e-9 * ystep) break;
    if (v < f.y.lo - 1e-9 * ystep) continue;
    const float py = std::floor(f.to_screen(0, v).y) + 0.5f;
    dl->AddLine(ImVec2(f.x0, py), ImVec2(f.x1, py), st.grid);
    tick_label(buf, sizeof buf, v, ystep, ey);
    const float w = ImGui::CalcTextSize(buf).x;
    dl->AddText(ImVec2(f.x0 - 4 - w, std::floor(py - 0.5f * fs)), st.text, buf);
  }
  const std::string xl = with_exponent(axes.xlabel, ex), yl = with_exponent(axes.ylabel, ey);
  const ImVec2 xs = ImGui::CalcTextSize(xl.c_str());
  dl->AddText(ImVec2(std::floor(0.5f * (f.x0 + f.x1 - xs.x)), f.y1 + 4 + fs), st.text, xl.c_str());
  dl->AddText(ImVec2(p0.x + 4, f.y0 - fs - 3), st.text, yl.c_str());

  // Curves, clipped to the data area.
  dl->PushClipRect(ImVec2(f.x0, f.y0), ImVec2(f.x1 + 1, f.y1 + 1), true);
  std::vector<ImVec2> pts;
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    pts.clear();
    pts.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) pts.push_back(f.to_screen(s.x[k], s.y[k]));
    const std::vector<ImVec2> d = decimate(pts, s.monotonic_x);
    if (d.size() >= 2 && s.thickness > 0) polyline_chunked(dl, d, s.color, s.thickness);  // 0: markers alone
    if (s.markers || d.size() == 1)
      for (const ImVec2& q : d) dl->AddRectFilled(ImVec2(q.x - 2, q.y - 2), ImVec2(q.x + 2, q.y + 2), s.color);
  }
  if (axes.legend && have) {
    float ly = f.y0 + 4, lw = 0;
    for (const auto& s : series) lw = std::max(lw, ImGui::CalcTextSize(s.name.c_str()).x);
    const float lh = static_cast<float>(series.size()) * (fs + 2) + 4;
    const float lx = std::floor(f.x1 - 34 - lw);  // top right: the per-cycle curves start on the left
    dl->AddRectFilled(ImVec2(lx, ly - 2), ImVec2(f.x1 - 4, ly + lh - 2), IM_COL32(255, 255, 255, 220));
    for (const auto& s : series) {
      dl->AddLine(ImVec2(lx + 4, ly + 0.5f * fs), ImVec2(lx + 22, ly + 0.5f * fs), s.color, 2.5f);
      dl->AddText(ImVec2(lx + 26, ly), st.text, s.name.c_str());
      ly += fs + 2;
    }
  }
  dl->PopClipRect();
  dl->AddRect(ImVec2(f.x0, f.y0), ImVec2(f.x1 + 1, f.y1 + 1), st.border);
  if (!have && !axes.empty_note.empty()) {
    const ImVec2 ns = ImGui::CalcTextSize(axes.empty_note.c_str());
    dl->AddText(ImVec2(std::floor(0.5f * (f.x0 + f.x1 - ns.x)), std::floor(0.5f * (f.y0 + f.y1 - ns.y))), st.border,
                axes.empty_note.c_str());
  }
  return f;
}

Frame plot_widget(const char* id, ImVec2 size, const Axes& axes, const std::vector<Series>& series, const Style& st) {
  if (size.x <= 0) size.x = ImGui::GetContentRegionAvail().x;
  if (size.y <= 0) size.y = ImGui::GetContentRegionAvail().y;
  size.x = std::max(size.x, 40.0f);
  size.y = std::max(size.y, 40.0f);
  ImGui::InvisibleButton(id, size);
  const ImVec2 p0 = ImGui::GetItemRectMin(), p1 = ImGui::GetItemRectMax();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Frame f = draw_plot(dl, p0, p1, axes, series, st);
  if (f.valid && ImGui::IsItemHovered()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (f.contains(m)) {
      float best = FLT_MAX;
      const Series* bs = nullptr;
      std::size_t bk = 0;
      for (const auto& s : series)
        for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
          const ImVec2 q = f.to_screen(s.x[k], s.y[k]);
          const float d = (q.x - m.x) * (q.x - m.x) + (q.y - m.y) * (q.y - m.y);
          if (d < best) best = d, bs = &s, bk = k;
        }
      if (bs && best < 400.0f) {  // within 20 px
        dl->AddCircle(f.to_screen(bs->x[bk], bs->y[bk]), 4.0f, bs->color, 12, 2.0f);
        ImGui::BeginTooltip();
        if (!bs->name.empty()) ImGui::TextUnformatted(bs->name.c_str());
        ImGui::Text("%s = %.6g", axes.xlabel.c_str(), bs->x[bk]);
        ImGui::Text("%s = %.6g", axes.ylabel.c_str(), bs->y[bk]);
        ImGui::EndTooltip();
      }
    }
  }
  return f;
}

// ---- The run's plots --------------------------------------------------------

std::vector<int> cycle_of_samples(const std::vector<SeriesSample>& s, const std::vector<CycleRecord>& c,
                                  double period) {
  std::vector<int> k(s.size(), 0);
  for (std::size_t a = 0; a < s.size(); ++a) {
    if (period > 0) {
      k[a] = std::max(0, static_cast<int>(std::ceil(s[a].t / period - 1e-6)) - 1);
    } else {
      // The first finished cycle whose end is not before the sample.
      const double tol = c.empty() ? 0.0 : 1e-9 * std::abs(c.back().t);
      const auto it = std::lower_bound(c.begin(), c.end(), s[a].t - tol,
                                       [](const CycleRecord& r, double t) { return r.t < t; });
      k[a] = static_cast<int>(it - c.begin());
    }
  }
  return k;
}

namespace {
// Built by moving strings in: assigning literals to the members trips a false
// -Wrestrict of GCC 12 at -O3.
Axes make_axes(std::string title, std::string x, std::string y) {
  Axes a;
  a.title = std::move(title);
  a.xlabel = std::move(x);
  a.ylabel = std::move(y);
  return a;
}
ImU32 with_alpha(ImU32 col, double a) {
  const auto alpha = static_cast<ImU32>(std::lround(std::clamp(a, 0.0, 1.0) * 255.0));
  return (col & 0x00FFFFFFu) | (alpha << IM_COL32_A_SHIFT);
}
}  // namespace

std::vector<Series> loop_series(const std::vector<SeriesSample>& s, const std::vector<CycleRecord>& c, double period,
                                const LoopStyle& style) {
  std::vector<Series> out;
  if (s.empty()) return out;
  const std::vector<int> k = cycle_of_samples(s, c, period);
  const int last = *std::max_element(k.begin(), k.end());
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(last) + 1);
  for (std::size_t a = 0; a < s.size(); ++a) {
    // Each cycle also starts at the sample that closed the previous one, so
    // consecutive loops join.
    if (members[static_cast<std::size_t>(k[a])].empty() && a > 0) members[static_cast<std::size_t>(k[a])].push_back(a - 1);
    members[static_cast<std::size_t>(k[a])].push_back(a);
  }
  int current = last;
  while (current > 0 && members[static_cast<std::size_t>(current)].size() < 2) --current;
  const int first = std::max(0, current - style.max_cycles + 1);
  for (int cyc = first; cyc <= current; ++cyc) {
    const auto& m = members[static_cast<std::size_t>(cyc)];
    if (m.empty()) continue;
    Series ser;
    ser.x.reserve(m.size());
    ser.y.reserve(m.size());
    for (std::size_t a : m) {
      ser.x.push_back(s[a].gamma);
      ser.y.push_back(s[a].q);
    }
    const int age = current - cyc;
    if (age == 0) {
      ser.color = style.current;
      ser.thickness = style.current_thickness;
    } else {
      ser.color = with_alpha(style.older, std::max(0.12, 0.85 * std::pow(0.75, age - 1)));
      ser.thickness = style.older_thickness;
    }
    ser.name = "cycle " + std::to_string(cyc + 1);
    out.push_back(std::move(ser));
  }
  // The highlighted cycle last: on top of the older ones.
  return out;
}

Axes loop_axes() {
  Axes a = make_axes("stress-strain loop", "gamma", "q / P0");
  return a;
}

std::vector<Series> gamma_p_series(const std::vector<CycleRecord>& c) {
  Series s;
  s.x.push_back(0.0);
  s.y.push_back(0.0);
  for (const auto& r : c) {
    s.x.push_back(r.cycle);
    s.y.push_back(r.gamma_p);
  }
  s.markers = c.size() <= 60;
  s.monotonic_x = true;
  s.name = "gamma_P";
  if (c.empty()) return {};
  return {s};
}

Axes gamma_p_axes() {
  Axes a = make_axes("permanent strain", "N", "gamma_P");
  a.y_include_zero = true;
  return a;
}

std::vector<Series> sliding_series(const std::vector<SeriesSample>& s, double period) {
  if (s.empty()) return {};
  Series r;
  r.x.reserve(s.size());
  r.y.reserve(s.size());
  for (const auto& v : s) {
    r.x.push_back(period > 0 ? v.t / period : v.t);
    r.y.push_back(v.sliding);
  }
  r.monotonic_x = true;
  r.color = IM_COL32(200, 30, 30, 255);
  r.thickness = 1.3f;
  r.name = "sliding fraction";
  return {r};
}

Axes sliding_axes(double period) {
  Axes a = make_axes("sliding contacts", period > 0 ? "t / T0" : "t / s", "sliding fraction");
  a.y_include_zero = true;
  return a;
}

namespace {
std::vector<Series> per_cycle(const std::vector<CycleRecord>& c, double CycleRecord::*field, ImU32 col,
                              const char* name) {
  if (c.empty()) return {};
  Series s;
  for (const auto& r : c) {
    s.x.push_back(r.cycle);
    s.y.push_back(r.*field);
  }
  s.markers = c.size() <= 60;
  s.monotonic_x = true;
  s.color = col;
  s.name = name;
  return {s};
}
}  // namespace

std::vector<Series> m_r_series(const std::vector<CycleRecord>& c) {
  return per_cycle(c, &CycleRecord::m_r, IM_COL32(20, 130, 70, 255), "M_R");
}
Axes m_r_axes() {
  Axes a = make_axes("resilient modulus", "N", "M_R / P0");
  return a;
}
std::vector<Series> zeta_series(const std::vector<CycleRecord>& c) {
  return per_cycle(c, &CycleRecord::zeta, IM_COL32(130, 60, 160, 255), "zeta");
}
Axes zeta_axes() {
  Axes a = make_axes("resilient strain ratio", "N", "zeta = -eps1_R / eps2_R");
  return a;
}

std::vector<Series> energy_series(const std::vector<CycleRecord>& c) {
  // A run without the ledger has all zeros: nothing to plot (the note says why).
  bool any = false;
  for (const auto& r : c) any |= r.work != 0.0 || r.friction != 0.0 || r.viscous != 0.0;
  if (!any) return {};
  std::vector<Series> out;
  auto add = [&](ImU32 col, const char* name, auto value) {
    Series s;
    for (const auto& r : c) {
      s.x.push_back(r.cycle);
      s.y.push_back(value(r));
    }
    s.markers = c.size() <= 60;
    s.monotonic_x = true;
    s.color = col;
    s.name = name;
    out.push_back(std::move(s));
  };
  add(IM_COL32(30, 30, 30, 255), "work", [](const CycleRecord& r) { return r.work; });
  add(IM_COL32(214, 39, 40, 255), "friction", [](const CycleRecord& r) { return r.friction; });
  add(IM_COL32(31, 119, 180, 255), "viscous", [](const CycleRecord& r) { return r.viscous; });
  add(IM_COL32(44, 160, 44, 255), "stored",
      [](const CycleRecord& r) { return r.d_elastic + r.d_kinetic; });
  add(IM_COL32(148, 103, 189, 255), "imbalance", [](const CycleRecord& r) { return r.imbalance; });
  return out;
}
Axes energy_axes() {
  Axes a = make_axes("energy ledger per cycle", "N", "energy / J");
  a.legend = true;
  a.empty_note = "no ledger: run with output.energy = true";
  return a;
}

}  // namespace ratchet::draw::plot
