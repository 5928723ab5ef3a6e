// The report's plot figures as SVG: vector copies of the PNGs for use in a
// paper, from the same Figure data (axes, log scales, error bars, legend),
// with no renderer, so they are written by every build.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report.h"

namespace fs = std::filesystem;

namespace ratchet {
namespace {

const char* const kPalette[] = {"#1f5ab4", "#de5414", "#28963c", "#9632a0",
                                "#787878", "#c8a000", "#00a0aa", "#aa1e3c"};
const char* colour(int k) { return kPalette[((k % 8) + 8) % 8]; }

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// Ticks at multiples of a 1, 2, 5 x 10^k step over [lo, hi], with 4 % padding.
struct Ticks {
  double lo = 0, hi = 1;
  std::vector<double> at;
};
Ticks ticks(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double d = lo != 0 ? std::fabs(lo) * 0.1 : 1.0;
    lo -= d, hi += d;
  }
  const double pad = 0.04 * (hi - lo);
  Ticks t;
  t.lo = lo - pad, t.hi = hi + pad;
  const double raw = (t.hi - t.lo) / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
  for (double v = std::ceil(t.lo / step) * step; v <= t.hi + 1e-9 * step; v += step)
    t.at.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

// The figure on log10 axes: values and bar ends transformed; a bar whose
// lower end is not positive is cut at a hundredth of its value.
Figure log_axes(const Figure& fig, bool y_too) {
  Figure g = fig;
  g.xlabel = "log10 " + fig.xlabel;
  if (!y_too) {
    for (auto& s : g.series)
      for (double& x : s.x) x = std::log10(x);
    return g;
  }
  g.ylabel = "log10 " + fig.ylabel;
  g.y_include_zero = false;
  for (auto& s : g.series) {
    s.bar_lo.clear();
    s.bar_hi.clear();
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double y = s.y[k], e = k < s.err.size() && std::isfinite(s.err[k]) ? s.err[k] : 0.0;
      if (!s.err.empty()) {
        s.bar_lo.push_back(std::log10(y - e > 0 ? y - e : y / 100));
        s.bar_hi.push_back(std::log10(y + e));
      }
      s.x[k] = std::log10(s.x[k]);
      s.y[k] = std::log10(y);
    }
    s.err.clear();
  }
  return g;
}

bool all_positive(const Figure& fig, bool y_too) {
  for (const auto& s : fig.series)
    for (std::size_t k = 0; k < s.x.size(); ++k)
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]) && !(s.x[k] > 0 && (!y_too || s.y[k] > 0))) return false;
  return true;
}

FigureRange data_range(const Figure& fig) {
  FigureRange r;
  for (const auto& s : fig.series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      const double e = k < s.err.size() && std::isfinite(s.err[k]) ? s.err[k] : 0.0;
      r.xlo = std::min(r.xlo, s.x[k]), r.xhi = std::max(r.xhi, s.x[k]);
      r.ylo = std::min(r.ylo, s.y[k] - e), r.yhi = std::max(r.yhi, s.y[k] + e);
      if (k < s.bar_lo.size()) r.ylo = std::min(r.ylo, s.bar_lo[k]), r.yhi = std::max(r.yhi, s.bar_hi[k]);
    }
  return r;
}

PixelPoint legend_place(const Figure& fig, double x0, double y0, double x1, double y1, double w, double h,
                        const std::function<PixelPoint(double, double)>& to_px) {
  const double m = 6;  // margin from the frame
  const PixelPoint corners[] = {{x1 - m - w, y0 + m}, {x0 + m, y0 + m}, {x1 - m - w, y1 - m - h}, {x0 + m, y1 - m - h}};
  int best = 0;
  double best_hidden = INFINITY;
  for (int c = 0; c < 4; ++c) {
    double hidden = 0;
    for (const auto& s : fig.series)
      for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
        const PixelPoint p = to_px(s.x[k], s.y[k]);
        if (p.x >= corners[c].x && p.x <= corners[c].x + w && p.y >= corners[c].y && p.y <= corners[c].y + h)
          hidden += s.markers ? 10.0 : 1.0;
      }
    if (hidden < best_hidden) best_hidden = hidden, best = c;
  }
  return corners[best];
}

std::string figure_svg(const Figure& fig_in, int W, int H) {
  const bool log = fig_in.log_xy && all_positive(fig_in);
  const bool log_x = !log && fig_in.log_x && all_positive(fig_in, false);
  Figure fig = log ? log_axes(fig_in) : log_x ? log_axes(fig_in, false) : fig_in;
  if (fig_in.log_xy && !log) fig.notes.push_back("linear axes: a value is not positive");
  const double L = 70, R = 16, T = 40, B = 48;
  const double x0 = L, x1 = W - R, y0 = T, y1 = H - B;
  const FigureRange range = data_range(fig);
  double xlo = range.xlo, xhi = range.xhi, ylo = range.ylo, yhi = range.yhi;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"13\">" << escape(fig.title) << "</text>\n";
  o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0 << "\" height=\"" << y1 - y0
    << "\" fill=\"none\" stroke=\"#787878\"/>\n";
  o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << H - 10 << "\" text-anchor=\"middle\">" << escape(fig.xlabel)
    << "</text>\n";
  o << "<text transform=\"translate(16," << (y0 + y1) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(fig.ylabel) << "</text>\n";
  if (!(xlo <= xhi)) {
    o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << (y0 + y1) / 2
      << "\" text-anchor=\"middle\">no finished runs with this quantity</text>\n</svg>\n";
    return o.str();
  }
  if (fig.y_include_zero) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
  if (fig.legend_room > 0 && fig.legend_room < 1) yhi += (yhi - ylo) * fig.legend_room / (1 - fig.legend_room);
  const Ticks tx = ticks(xlo, xhi, 6), ty = ticks(ylo, yhi, 6);
  auto X = [&](double v) { return x0 + (v - tx.lo) / (tx.hi - tx.lo) * (x1 - x0); };
  auto Y = [&](double v) { return y1 - (v - ty.lo) / (ty.hi - ty.lo) * (y1 - y0); };
  // On log axes the ticks are powers of ten where they fall on integers.
  auto label = [&](double v, bool on_log) {
    return on_log && std::fabs(v - std::round(v)) < 1e-9 ? "1e" + num(v) : num(v);
  };
  for (double v : tx.at)
    o << "<line x1=\"" << X(v) << "\" y1=\"" << y0 << "\" x2=\"" << X(v) << "\" y2=\"" << y1
      << "\" stroke=\"#e1e1e1\"/><text x=\"" << X(v) << "\" y=\"" << y1 + 16 << "\" text-anchor=\"middle\">"
      << label(v, log || log_x) << "</text>\n";
  for (double v : ty.at)
    o << "<line x1=\"" << x0 << "\" y1=\"" << Y(v) << "\" x2=\"" << x1 << "\" y2=\"" << Y(v)
      << "\" stroke=\"#e1e1e1\"/><text x=\"" << x0 - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">"
      << label(v, log) << "</text>\n";
  o << "<defs><clipPath id=\"data\"><rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0
    << "\" height=\"" << y1 - y0 << "\"/></clipPath></defs>\n<g clip-path=\"url(#data)\">\n";
  for (const auto& s : fig.series) {
    const char* c = colour(s.color);
    if (s.line) {
      o << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"" << s.thickness << "\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
      for (std::size_t k = 0; k < s.x.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) o << X(s.x[k]) << "," << Y(s.y[k]) << " ";
      o << "\"/>\n";
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      if (s.markers) o << "<circle cx=\"" << X(s.x[k]) << "\" cy=\"" << Y(s.y[k]) << "\" r=\"3\" fill=\"" << c << "\"/>\n";
      const bool ends = k < s.bar_lo.size();
      if (!ends && !(k < s.err.size() && s.err[k] > 0)) continue;
      const double lo = ends ? s.bar_lo[k] : s.y[k] - s.err[k], hi = ends ? s.bar_hi[k] : s.y[k] + s.err[k];
      if (!(hi > lo)) continue;
      const double xs = X(s.x[k]);
      o << "<path d=\"M" << xs << "," << Y(lo) << "V" << Y(hi) << "M" << xs - 3 << "," << Y(lo) << "h6M" << xs - 3
        << "," << Y(hi) << "h6\" stroke=\"" << c << "\" stroke-width=\"1.2\"/>\n";
    }
  }
  o << "</g>\n";
  // Legend: named series, then the notes.
  std::vector<std::pair<std::string, const FigSeries*>> lines;
  for (const auto& s : fig.series)
    if (!s.name.empty()) lines.emplace_back(s.name, &s);
  for (const auto& n : fig.notes) lines.emplace_back(n, nullptr);
  if (!lines.empty()) {
    std::size_t w = 0;
    for (const auto& l : lines) w = std::max(w, l.first.size());
    const double lw = 30 + 6.6 * static_cast<double>(w), lh = 16.0 * static_cast<double>(lines.size()) + 6;
    const PixelPoint at = legend_place(fig, x0, y0, x1, y1, lw + 4, lh, [&](double x, double y) {
      return PixelPoint{X(x), Y(y)};
    });
    const double lx = at.x + 4, ly = at.y + 3;
    o << "<rect x=\"" << lx - 4 << "\" y=\"" << ly - 3 << "\" width=\"" << lw + 4 << "\" height=\"" << lh
      << "\" fill=\"white\" fill-opacity=\"0.88\"/>\n";
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const double y = ly + 16 * static_cast<double>(k) + 8;
      if (const FigSeries* s = lines[k].second; s && s->line)
        o << "<line x1=\"" << lx << "\" y1=\"" << y << "\" x2=\"" << lx + 16 << "\" y2=\"" << y << "\" stroke=\""
          << colour(s->color) << "\" stroke-width=\"2.5\"" << (s->dashed ? " stroke-dasharray=\"5 3\"" : "")
          << "/>\n";
      else if (s)
        o << "<circle cx=\"" << lx + 8 << "\" cy=\"" << y << "\" r=\"3\" fill=\"" << colour(s->color) << "\"/>\n";
      o << "<text x=\"" << lx + 22 << "\" y=\"" << y + 4 << "\">" << escape(lines[k].first) << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

std::vector<std::string> write_report_svgs(const std::string& out_dir, int width, int height,
                                           const std::vector<Figure>& figures) {
  std::vector<std::string> written;
  for (const auto& f : figures) {
    const fs::path p = fs::path(out_dir) / fs::path(f.file).replace_extension(".svg");
    const fs::path tmp = p.string() + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      out << figure_svg(f, width, height);
      if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
    fs::rename(tmp, p);
    written.push_back(p.string());
  }
  return written;
}

}  // namespace ratchet
