// `ratchet report DIR`: the figures and fits of a sweep directory (docs/reproduction.md).
// report.cpp reads the table and the runs, fits (ratchet/fits.h) and writes
// DIR/report/report.md and fits.csv; the figures are described as plain data
// here and drawn by report_figures.cpp with the viewer's plot widgets and
// renderer on OSMesa (the same path as `ratchet snapshot`).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ratchet/fits.h"
#include "ratchet/snapshot.h"
#include "ratchet/vortex.h"

namespace CLI {
class App;
}

namespace ratchet {

struct ReportOptions {
  std::string dir;            // sweep directory (table.json) or one run directory
  std::string out;            // default DIR/report
  int run = -1;               // the run shown in the single-run figures; -1: the first finished
  std::string size = "900x640";
  std::string window = "as_run";  // as_run | steady (docs/model.md §8.11)
  bool no_figures = false;
  bool quiet = false;
};

CLI::App* add_report_command(CLI::App& app, ReportOptions& opts);
int run_report(const ReportOptions& opts);

// ---- figures as data --------------------------------------------------------

struct FigSeries {
  std::string name;
  std::vector<double> x, y, err;  // err: symmetric error bars (empty: none)
  std::vector<double> bar_lo, bar_hi;  // error bars by their ends instead (log axes); empty: err
  int color = 0;                  // palette index
  bool line = true, markers = false;
  bool dashed = false;            // the paper's laws (SVG; the PNGs draw them thinner)
  float thickness = 1.5f;
};

struct Figure {
  std::string file;               // PNG name in the report directory
  std::string title, xlabel, ylabel;
  std::vector<FigSeries> series;
  std::vector<std::string> notes; // legend lines (fit results)
  bool y_include_zero = false;
  // Power laws: drawn on log10 axes when every value is positive (else
  // linear, with a note saying why).
  bool log_xy = false;
  // x alone on a log10 axis (positive x): a quantity with no power law of its
  // own against an axis the rate and M_R are drawn on log-log (zeta against
  // P0, mu, k_t/k_n), so that its figure reads beside theirs.
  bool log_x = false;
  // The top fraction of the plot kept free of data, for the legend: curves
  // that run the plot's whole width (M_R against N) leave no corner free.
  double legend_room = 0.0;
};

struct VortexFigure {
  std::string file, title;
  Snapshot snapshot;              // with dx, dy
  VortexCells cells;
};

struct RegimeFigure {
  std::string file, title;
  RegimeMap map;
};

// Power-law figures are drawn on log10 axes: the figure with every value and
// error-bar end transformed (a bar whose lower end is not positive is cut at
// a hundredth of its value), when all_positive allows it; with y_too false
// (Figure::log_x), x alone.
Figure log_axes(const Figure& fig, bool y_too = true);
bool all_positive(const Figure& fig, bool y_too = true);
// The extent of the finite points and their error bars (lo > hi: none).
struct FigureRange {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
};
FigureRange data_range(const Figure& fig);

// Where the legend goes: the top-left pixel of the w x h box, at the corner
// of the plot area [x0, x1] x [y0, y1] (pixels, y down) that hides the
// fewest points, a data point (markers) counting as ten samples of a line;
// ties keep the earlier of top right, top left, bottom right, bottom left.
// to_px maps a point of the figure to pixels.
struct PixelPoint {
  double x = 0.0, y = 0.0;
};
PixelPoint legend_place(const Figure& fig, double x0, double y0, double x1, double y1, double w, double h,
                        const std::function<PixelPoint(double, double)>& to_px);

// The plot figures as SVG (report_svg.cpp): no renderer needed. Returns the files written.
std::string figure_svg(const Figure& fig, int width, int height);
std::vector<std::string> write_report_svgs(const std::string& out_dir, int width, int height,
                                           const std::vector<Figure>& figures);

// Draws them (OSMesa); throws when there is no OSMesa. Returns the files written.
std::vector<std::string> render_report_figures(const std::string& out_dir, int width, int height,
                                               const std::vector<Figure>& figures,
                                               const std::vector<VortexFigure>& vortex,
                                               const std::vector<RegimeFigure>& regimes);

}  // namespace ratchet
