// XY plots of our own on ImGui's ImDrawList (ImGui 1.86 only plots y against
// the index, docs/building.md §13): frame, grid, nice ticks, clipped polylines,
// decimated to about two points per pixel column (docs/building.md §9: one AddPolyline of
// ~50k points silently breaks), and a hover readout in the widget form.
// The plots of the run (stress-strain loop, gamma_P(N), sliding fraction,
// M_R and zeta) are built from SeriesSample / CycleRecord vectors.
#pragma once

#include <imgui.h>

#include <string>
#include <vector>

#include "ratchet/records.h"

namespace ratchet::draw::plot {

struct Range {
  double lo = 0.0, hi = 1.0;
};

// Where a drawn plot put its data: the screen rectangle of the data area and
// the ranges it spans. Lets a caller (or a test) find the pixel of a datum.
struct Frame {
  bool valid = false;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // data area, screen pixels (y down)
  Range x, y;
  ImVec2 to_screen(double vx, double vy) const;
  bool contains(ImVec2 p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

struct Series {
  std::vector<double> x, y;
  ImU32 color = IM_COL32(30, 90, 180, 255);
  float thickness = 1.5f;      // 0: no line, the markers alone
  bool markers = false;        // small squares at the points (few points, e.g. per cycle)
  bool monotonic_x = false;    // x never decreases: decimate by pixel column (min and max)
  std::string name;            // for the hover readout
};

struct Axes {
  std::string title, xlabel, ylabel;
  bool auto_x = true, auto_y = true;
  Range x, y;                  // used when not auto
  bool y_include_zero = false; // auto y range reaches down (or up) to 0
  std::string empty_note = "no data yet";
  bool legend = false;         // the series' names and colours in the data area's top-right corner
};

struct Style {
  ImU32 background = IM_COL32(255, 255, 255, 255);
  ImU32 border = IM_COL32(120, 120, 120, 255);
  ImU32 grid = IM_COL32(225, 225, 225, 255);
  ImU32 text = IM_COL32(30, 30, 30, 255);
  float pad_left = 58, pad_right = 14, pad_top = 38, pad_bottom = 36;  // pixels around the data area
};

// The range shown for data in [lo, hi] (4 % padding) and its ticks: multiples
// of a 1, 2, 5 x 10^k step from `first`.
void nice_ticks(double lo, double hi, int target_ticks, double& first, double& step, Range& range);

// Decimates a polyline already in screen coordinates (see Series::monotonic_x).
std::vector<ImVec2> decimate(const std::vector<ImVec2>& pts, bool monotonic_x);

// Draws a plot filling [p0, p1] (outer rectangle, labels included).
Frame draw_plot(ImDrawList* dl, ImVec2 p0, ImVec2 p1, const Axes& axes, const std::vector<Series>& series,
                const Style& style = {});

// The same as an ImGui widget at the cursor: reserves `size` with an
// InvisibleButton and shows the nearest point's values on hover.
Frame plot_widget(const char* id, ImVec2 size, const Axes& axes, const std::vector<Series>& series,
                  const Style& style = {});

// ---- The run's plots --------------------------------------------------------

// Cycle k (0-based) of each sample: by the loading period T (> 0) when known,
// else by the end times of the finished cycles. A sample at a cycle's end
// closes that cycle.
std::vector<int> cycle_of_samples(const std::vector<SeriesSample>& s, const std::vector<CycleRecord>& c,
                                  double period);

struct LoopStyle {
  ImU32 current = IM_COL32(222, 84, 20, 255);  // the cycle in progress (or the last one)
  ImU32 older = IM_COL32(31, 90, 180, 255);    // earlier cycles, fading with age
  float current_thickness = 2.2f, older_thickness = 1.3f;
  int max_cycles = 40;                         // older ones are not drawn
};
// q against gamma, one polyline per cycle; the newest cycle with two or more
// samples is highlighted, older ones fade (alpha 0.85 * 0.75^age, at least 0.12).
std::vector<Series> loop_series(const std::vector<SeriesSample>& s, const std::vector<CycleRecord>& c, double period,
                                const LoopStyle& style = {});
Axes loop_axes();
std::vector<Series> gamma_p_series(const std::vector<CycleRecord>& c);
Axes gamma_p_axes();
// x in cycles (t / period) when period > 0, else in seconds.
std::vector<Series> sliding_series(const std::vector<SeriesSample>& s, double period);
Axes sliding_axes(double period);
std::vector<Series> m_r_series(const std::vector<CycleRecord>& c);
Axes m_r_axes();
std::vector<Series> zeta_series(const std::vector<CycleRecord>& c);
Axes zeta_axes();
// The energy ledger per cycle (output.energy): "work" of the wall loads,
// "friction" and "viscous" dissipation, the change of "stored" (elastic +
// kinetic) energy, and the "imbalance" left over, which should be ~0.
std::vector<Series> energy_series(const std::vector<CycleRecord>& c);
Axes energy_axes();

}  // namespace ratchet::draw::plot
