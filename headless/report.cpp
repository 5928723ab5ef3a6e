#include "report.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "exit_codes.h"
#include "ratchet/regime.h"
#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "ratchet/steady_window.h"

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace ratchet {
namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read '" + p.string() + "'");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

using run_dir::Columns;

struct Run {
  ojson row;
  fs::path dir;
  Columns cycles;
  Scene scene;            // its scene.json
  double p0 = 0, delta_sigma = 0, mu = 0, kt = 0;
  std::string curve;      // the non-x, non-seed parameters (set per figure)
};


const std::set<std::string> kSampleKeys = {"particles.seed", "particles.packing"};

double num(const ojson& row, const char* key) {
  return row.contains(key) && row[key].is_number() ? row[key].get<double>() : NAN;
}

std::string value_text(const ojson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v.get<double>());
    return b;
  }
  return v.dump();
}

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "–";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
std::string pm(double v, double e, int prec = 3) {
  if (!std::isfinite(v)) return "–";
  return e > 0 ? fmt(v, prec) + " ± " + fmt(e, 2) : fmt(v, prec);
}

struct Quantity {
  const char* column;   // in table rows
  const char* label;
  const char* file;
};
const Quantity kRate{"rate", "d gamma_P / dN", "rate"};
const Quantity kMR{"m_r", "M_R / P0", "m_r"};
const Quantity kZeta{"zeta", "zeta", "zeta"};
const Quantity kAH{"a_h", "A_H", "a_h"};

struct Axis {
  std::string key;     // table key
  std::string short_name;
  std::string label;
};

// Paper values for the fits table (docs/model.md §10).
std::string paper_value(const std::string& q, const std::string& x) {
  if (q == "rate" && x == "loading.delta_sigma") return "exponent 3 (polygons 2.7-2.9)";
  if (q == "rate" && x == "loading.p0") return "exponent 1";
  if (q == "rate" && x == "contact.mu") return "exponent -2.0 ± 0.05";
  if (q == "rate" && x == "contact.kt_over_kn") return "exponent -0.3";
  if (q == "a_h" && x == "loading.delta_sigma") return "exponent 3";
  if (q == "m_r" && x == "loading.p0") return "k-theta n = 0.34 ± 0.02";
  if (q == "m_r" && x == "loading.delta_sigma") return "335.7 - 316.8 x + 229.1 x^2";
  if (q == "zeta" && x == "loading.delta_sigma") return "0.336 - 0.208 x + 3.061 x^2";
  if (q == "m_r" && x == "contact.kt_over_kn") return "exponent -0.28 (M_R ∝ (k_n/k_t)^0.28)";
  if (q == "m_r" && x == "contact.mu") return "grows, saturates near mu = 0.4";
  return "";
}

// The paper's law drawn beside ours (docs/model.md §10): the whole law where
// the paper gives one, else its exponent as a line through the geometric mean
// of our points (the paper gives no prefactor).
struct PaperLaw {
  enum Kind { none, polynomial, slope } kind = none;
  std::vector<double> coef;   // polynomial: c0, c1, c2
  double exponent = 0.0;
  std::string label;
};
PaperLaw paper_law(const std::string& q, const std::string& x) {
  auto slope = [](double b, std::string l) { return PaperLaw{PaperLaw::slope, {}, b, std::move(l)}; };
  if (q == "rate" && x == "loading.delta_sigma") return slope(3.0, "paper: slope 3 (through our mean)");
  if (q == "rate" && x == "loading.p0") return slope(1.0, "paper: slope 1 (through our mean)");
  if (q == "rate" && x == "contact.mu") return slope(-2.0, "paper: slope -2 (through our mean)");
  if (q == "rate" && x == "contact.kt_over_kn") return slope(-0.3, "paper: slope -0.3 (through our mean)");
  if (q == "a_h" && x == "loading.delta_sigma") return slope(3.0, "paper: slope 3 (through our mean)");
  // k-theta, M_R / k_n = k (theta / k_n)^n with theta ~ P0: M_R / P0 ~ (P0 / k_n)^(n - 1).
  if (q == "m_r" && x == "loading.p0") return slope(0.34 - 1.0, "paper: k-theta n = 0.34, slope -0.66 (through our mean)");
  if (q == "m_r" && x == "contact.kt_over_kn") return slope(-0.28, "paper: slope -0.28 (through our mean)");
  if (q == "m_r" && x == "loading.delta_sigma")
    return {PaperLaw::polynomial, {335.7, -316.8, 229.1}, 0.0, "paper, Fig. 13 at its conditions: 335.7 - 316.8 x + 229.1 x^2"};
  if (q == "zeta" && x == "loading.delta_sigma")
    return {PaperLaw::polynomial, {0.336, -0.208, 3.061}, 0.0, "paper, Fig. 13 at its conditions: 0.336 - 0.208 x + 3.061 x^2"};
  // Its Fig. 15 marks the value its zeta keeps below k_t/k_n = 0.001 and falls under above.
  if (q == "zeta" && x == "contact.kt_over_kn")
    return {PaperLaw::polynomial, {0.35, 0.0, 0.0}, 0.0, "paper: zeta = 0.35 (its value below k_t/k_n = 0.001)"};
  return {};
}

// A run's cycle records read back from its cycles.csv: what the window, the
// regime rule and the means need.
std::vector<CycleRecord> records_of(const Columns& c) {
  std::vector<CycleRecord> r;
  if (!c.count("cycle")) return r;
  const std::size_t n = c.at("cycle").size();
  auto at = [&](const char* name, std::size_t k) {
    auto it = c.find(name);
    return it != c.end() && k < it->second.size() ? it->second[k] : 0.0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    CycleRecord x;
    x.cycle = static_cast<int>(at("cycle", k));
    x.gamma_p = at("gamma_p", k), x.rate = at("rate", k), x.gamma_r = at("gamma_r", k);
    x.m_r = at("m_r", k), x.zeta = at("zeta", k), x.a_h = at("a_h", k), x.b_l = at("b_l", k), x.b_u = at("b_u", k);
    x.sliding_mean = at("sliding_mean", k), x.phi = at("phi", k), x.z = at("z", k);
    x.friction = at("friction", k), x.viscous = at("viscous", k);
    r.push_back(x);
  }
  return r;
}

// --window steady: the run's regime, rate and means over the steady window
// (docs/model.md §8.11) found from its cycles.csv, in place of its summary's.
void use_steady_window(Run& r, const AnalysisParams& analysis) {
  const std::vector<CycleRecord> rec = records_of(r.cycles);
  AnalysisParams a = analysis;
  a.window = WindowRule::steady;
  const Regime g = classify(rec, a);
  r.row["regime"] = g.name;
  r.row["rate"] = g.rate;
  r.row["rate_error"] = g.rate_error;
  r.row["gamma_r"] = g.gamma_r;
  r.row["window_first"] = g.window_first;
  r.row["window_steady"] = g.window_steady;
  const std::size_t first = rec.empty() ? 0 : static_cast<std::size_t>(std::max(0, g.window_first - rec.front().cycle));
  auto mean = [&](double CycleRecord::*f) {
    double s = 0;
    for (std::size_t k = first; k < rec.size(); ++k) s += rec[k].*f;
    return first < rec.size() ? s / static_cast<double>(rec.size() - first) : NAN;
  };
  r.row["m_r"] = mean(&CycleRecord::m_r), r.row["zeta"] = mean(&CycleRecord::zeta), r.row["a_h"] = mean(&CycleRecord::a_h);
  r.row["b_l"] = mean(&CycleRecord::b_l), r.row["b_u"] = mean(&CycleRecord::b_u);
  r.row["sliding_mean"] = mean(&CycleRecord::sliding_mean), r.row["phi"] = mean(&CycleRecord::phi);
  r.row["z"] = mean(&CycleRecord::z);
}

struct FitRow {
  std::string quantity, x, curve, model, result, range, paper;
  int n = 0;
};

// The sweep as the report reads it: its table, and its finished runs with
// their cycles.csv and scene.json.
struct Sweep {
  fs::path dir, out;
  int width = 900, height = 640;
  ojson table;
  std::vector<std::string> keys;
  std::vector<Run> runs;  // the finished ones
  int unfinished = 0;
};

// What the report collects on its way: the figures, the fits and the
// sections of report.md, in the order they are written.
struct Report {
  std::vector<Figure> figures;
  std::vector<VortexFigure> vortex_figs;
  std::vector<RegimeFigure> regime_figs;
  std::vector<FitRow> fits;
  std::string md_tables, resilience_md, resilience_csv, bl_md, regime_md, loop_md, vortex_md;
};

Sweep read_sweep(const ReportOptions& o) {
  Sweep sw;
  sw.dir = o.dir;
  if (!fs::exists(sw.dir / "table.json"))
    throw std::invalid_argument("'" + sw.dir.string() + "' has no table.json: make it with `ratchet sweep SWEEP --out " +
                                sw.dir.string() + "` (or `--collect`)");
  sw.out = o.out.empty() ? sw.dir / "report" : fs::path(o.out);
  fs::create_directories(sw.out);
  if (std::sscanf(o.size.c_str(), "%dx%d", &sw.width, &sw.height) != 2 || sw.width < 200 || sw.height < 150 ||
      sw.width > 8192 || sw.height > 8192)
    throw std::invalid_argument("--size '" + o.size + "': expected WxH, e.g. 900x640 (200..8192)");
  sw.table = ojson::parse(slurp(sw.dir / "table.json"));
  for (const auto& k : sw.table["keys"]) sw.keys.push_back(k.get<std::string>());
  for (const auto& row : sw.table["runs"]) {
    if (row.value("status", "") != "finished") {
      ++sw.unfinished;
      continue;
    }
    Run r;
    r.row = row;
    r.dir = sw.dir / row["dir"].get<std::string>();
    r.cycles = run_dir::read_columns_lenient((r.dir / run_dir::kCycles).string());
    r.scene = run_dir::read_scene(r.dir.string());
    r.p0 = r.scene.loading.p0;
    r.delta_sigma = r.scene.loading.delta_sigma;
    r.mu = r.scene.contact.mu;
    r.kt = r.scene.contact.kt_over_kn;
    if (o.window == "steady") use_steady_window(r, r.scene.analysis);
    sw.runs.push_back(std::move(r));
  }
  if (sw.runs.empty()) throw std::invalid_argument("no finished runs in '" + sw.dir.string() + "' yet");
  return sw;
}

double axis_value(const Run& r, const std::string& key) {
  return key == "loading.delta_sigma" ? r.delta_sigma
         : key == "loading.p0"        ? r.p0
         : key == "contact.mu"        ? r.mu
                                      : r.kt;
}

// The swept numeric axes with at least two values among the finished runs.
std::vector<Axis> swept_axes(const std::vector<Run>& runs) {
  const std::vector<Axis> known = {{"loading.delta_sigma", "delta_sigma", "delta sigma / P0"},
                                   {"loading.p0", "p0", "P0 / k_n"},
                                   {"contact.mu", "mu", "mu"},
                                   {"contact.kt_over_kn", "kt_over_kn", "k_t / k_n"}};
  std::vector<Axis> axes;
  for (const auto& a : known) {
    std::set<double> v;
    for (const auto& r : runs) v.insert(axis_value(r, a.key));
    if (v.size() >= 2) axes.push_back(a);
  }
  return axes;
}

// A run's curve: the tangential law, the run's values of the swept axes but
// `except`, and any other key the run sets (t0, dt checks: their own curve);
// not the sample's seed and packing.
std::string curve_name(const Run& r, const std::vector<Axis>& axes, const std::vector<std::string>& keys,
                       const std::string& except) {
  std::string c = r.row.value("tangential", "");
  for (const auto& other : axes)
    if (other.key != except) c += ", " + other.short_name + "=" + fmt(axis_value(r, other.key));
  for (const auto& k : keys) {
    if (k == except || kSampleKeys.count(k) || k == "contact.tangential") continue;
    if (std::any_of(axes.begin(), axes.end(), [&](const Axis& a) { return a.key == k; })) continue;
    if (!r.row.contains(k) || r.row[k].is_null()) continue;
    // The key's last part names it unless another key or an axis has the
    // same last part (prep.mu beside contact.mu): then the whole key.
    const std::string tail = k.substr(k.find('.') + 1);
    const bool clash = std::any_of(axes.begin(), axes.end(), [&](const Axis& a) { return a.short_name == tail; }) ||
                       std::any_of(keys.begin(), keys.end(), [&](const std::string& o) {
                         return o != k && o.substr(o.find('.') + 1) == tail;
                       });
    c += ", " + (clash ? k : tail) + "=" + value_text(r.row[k]);
  }
  return c;
}

using Curves = std::map<std::string, std::vector<const Run*>>;

// The curves along axis ax; those with a single value of x are left out
// (they are only in the tables of their axis).
Curves curves_along(const Sweep& sw, const std::vector<Axis>& axes, const Axis& ax) {
  Curves curves;
  for (const auto& r : sw.runs) curves[curve_name(r, axes, sw.keys, ax.key)].push_back(&r);
  for (auto it = curves.begin(); it != curves.end();) {
    std::set<double> xs;
    for (const Run* r : it->second) xs.insert(axis_value(*r, ax.key));
    it = xs.size() < 2 ? curves.erase(it) : std::next(it);
  }
  return curves;
}

// A curve's point at one x: means over its samples.
struct Point {
  double x;
  MeanError rate, m_r, zeta, a_h, b_l, b_u, sliding;
  // The fabric (docs/model.md §8.12): each run's mean over the cycles of its
  // window that have it (runs of an earlier version have it only from a
  // resume on), then over the runs that have any; the cycles it came from.
  MeanError a_c_peak, a_n_peak, a_c_end, a_n_end;
  int fabric_first = 0, fabric_last = 0;
  std::string regimes, window;
};
using Points = std::map<std::string, std::vector<Point>>;

Point point_of(double x, const std::vector<const Run*>& g) {
  Point p;
  p.x = x;
  auto col = [&](const char* c) {
    std::vector<double> v;
    for (const Run* r : g) v.push_back(num(r->row, c));
    return mean_error(v);
  };
  p.rate = col("rate"), p.m_r = col("m_r"), p.zeta = col("zeta"), p.a_h = col("a_h");
  p.b_l = col("b_l"), p.b_u = col("b_u"), p.sliding = col("sliding_mean");
  auto fabric = [&](const char* c) {
    std::vector<double> v;
    for (const Run* r : g) {
      const auto it = r->cycles.find(c);
      const auto n = r->cycles.find("cycle");
      if (it == r->cycles.end() || n == r->cycles.end()) continue;
      const int from = r->row.contains("window_first") && r->row["window_first"].is_number()
                           ? r->row["window_first"].get<int>() : 1;
      double sum = 0.0;
      int k = 0;
      for (std::size_t i = 0; i < it->second.size() && i < n->second.size(); ++i) {
        const int cycle = static_cast<int>(n->second[i]);
        if (cycle < from || !std::isfinite(it->second[i])) continue;
        sum += it->second[i], ++k;
        p.fabric_first = p.fabric_first ? std::min(p.fabric_first, cycle) : cycle;
        p.fabric_last = std::max(p.fabric_last, cycle);
      }
      if (k > 0) v.push_back(sum / k);
    }
    return mean_error(v);
  };
  p.a_c_peak = fabric("a_c_peak"), p.a_n_peak = fabric("a_n_peak");
  p.a_c_end = fabric("a_c_end"), p.a_n_end = fabric("a_n_end");
  std::map<std::string, int> reg;
  for (const Run* r : g) reg[r->row.value("regime", "?")]++;
  for (const auto& [n, k] : reg) p.regimes += (p.regimes.empty() ? "" : ", ") + n + " " + std::to_string(k);
  // The windows' first cycles (min-max over the samples), their
  // last, and how many were steady (docs/model.md §8.11).
  int wlo = 1 << 30, whi = 0, last = 0, steady = 0, windows = 0;
  for (const Run* r : g) {
    if (!r->row.contains("window_first") || !r->row["window_first"].is_number()) continue;
    const int w = r->row["window_first"].get<int>();
    wlo = std::min(wlo, w), whi = std::max(whi, w), ++windows;
    last = std::max(last, r->row.value("cycles", 0));
    steady += r->row.value("window_steady", false);
  }
  if (windows > 0)
    p.window = (wlo == whi ? std::to_string(wlo) : std::to_string(wlo) + "-" + std::to_string(whi)) + " .. " +
               std::to_string(last) + " (" + std::to_string(steady) + "/" + std::to_string(windows) + " steady)";
  return p;
}

Points points_along(const Curves& curves, const Axis& ax) {
  Points pts;
  for (const auto& [cname, rs] : curves) {
    std::map<double, std::vector<const Run*>> byx;
    for (const Run* r : rs) byx[axis_value(*r, ax.key)].push_back(r);
    for (const auto& [x, g] : byx) pts[cname].push_back(point_of(x, g));
  }
  return pts;
}

// A point's cells of the ensemble tables, from its run count to its sliding
// fraction, and the end of the row.
std::string point_cells(const Point& p) {
  return " | " + std::to_string(p.rate.n) + " | " + p.regimes + " | " + (p.window.empty() ? "–" : p.window) + " | " +
         pm(p.rate.mean, p.rate.error) + " | " + pm(p.m_r.mean, p.m_r.error) + " | " + pm(p.zeta.mean, p.zeta.error) +
         " | " + pm(p.a_h.mean, p.a_h.error) + " | " + pm(p.b_l.mean, p.b_l.error) + " | " +
         pm(p.b_u.mean, p.b_u.error) + " | " + pm(p.sliding.mean, p.sliding.error) + " |\n";
}

std::string ensemble_table(const Axis& ax, const Points& pts) {
  std::string md = "\n### Against " + ax.label + "\n\n| curve | " + ax.short_name +
                   " | runs | regimes | window | dγ_P/dN | M_R / P0 | ζ | A_H | B_L | B_U | sliding |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [cname, ps] : pts)
    for (const auto& p : ps) md += "| " + cname + " | " + fmt(p.x) + point_cells(p);
  return md;
}

// The contact network's anisotropy at each point (docs/model.md §8.12), when
// some runs measured it: at the load's peak and at the cycle's end, contact
// normals (a_c) and normal forces (a_n).
std::string fabric_table(const Axis& ax, const Points& pts) {
  bool any = false;
  for (const auto& [cname, ps] : pts)
    for (const auto& p : ps) any = any || p.a_c_peak.n > 0;
  if (!any) return "";
  std::string md = "\n### Fabric against " + ax.label +
                   "\n\nThe contact network's anisotropy (docs/model.md §8.12), per run the mean over the cycles of its "
                   "window that have it, then mean ± standard error over the runs.\n\n| curve | " + ax.short_name +
                   " | runs | cycles | a_c peak | a_c end | a_n peak | a_n end | a_c + a_n, peak − end |\n"
                   "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [cname, ps] : pts)
    for (const auto& p : ps) {
      if (p.a_c_peak.n == 0) {
        md += "| " + cname + " | " + fmt(p.x) + " | 0 | – | – | – | – | – | – |\n";
        continue;
      }
      const double rise = (p.a_c_peak.mean + p.a_n_peak.mean) - (p.a_c_end.mean + p.a_n_end.mean);
      md += "| " + cname + " | " + fmt(p.x) + " | " + std::to_string(p.a_c_peak.n) + " | " +
            std::to_string(p.fabric_first) + "–" + std::to_string(p.fabric_last) + " | " +
            pm(p.a_c_peak.mean, p.a_c_peak.error) + " | " + pm(p.a_c_end.mean, p.a_c_end.error) + " | " +
            pm(p.a_n_peak.mean, p.a_n_peak.error) + " | " + pm(p.a_n_end.mean, p.a_n_end.error) + " | " + fmt(rise) +
            " |\n";
    }
  return md;
}

// A quadratic c0 + c1 x + c2 x^2 through a curve's points (M_R and zeta
// against delta sigma), weighted with more than three points; its line goes
// to figure f.
void fit_quadratic(FitRow& fr, Figure& f, const std::string& cname, int color, const std::vector<double>& xs,
                   const std::vector<double>& ys, const std::vector<double>& sig) {
  const PolyFit pf = fit_polynomial(xs, ys, 2, xs.size() > 3 ? sig : std::vector<double>{});
  fr.model = "c0 + c1 x + c2 x^2";
  fr.n = static_cast<int>(xs.size());
  if (!pf.valid) {
    fr.result = "no fit: " + pf.note;
    return;
  }
  fr.result = pm(pf.coef[0], pf.error[0]) + ", " + pm(pf.coef[1], pf.error[1]) + ", " + pm(pf.coef[2], pf.error[2]);
  if (xs.size() == 3) fr.result += " (3 points: exact, no error)";
  FigSeries c;
  c.name = "fit " + cname;
  c.color = color;
  c.thickness = 1.0f;
  const double lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
  for (int k = 0; k <= 50; ++k) c.x.push_back(lo + (hi - lo) * k / 50.0), c.y.push_back(pf.eval(c.x.back()));
  f.series.push_back(c);
}

// A power law a x^b through a curve's points, k-theta for M_R against P0
// (whose line is not drawn: it is not a power law of P0 alone); log axes.
void fit_power(FitRow& fr, Figure& f, const Quantity& q, const Axis& ax, const std::string& cname, int color,
               const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& sig,
               const Run& first_run) {
  f.log_xy = true;
  const bool k_theta = q.column == std::string("m_r") && ax.key == "loading.p0";
  PowerLawFit pf;
  if (k_theta) {
    // theta needs each point's delta sigma: the curve holds it fixed.
    const std::vector<double> dss(xs.size(), first_run.delta_sigma);
    pf = fit_k_theta(xs, dss, ys, sig);
    fr.model = "k-theta: M_R/k_n = k (theta/k_n)^n";
  } else {
    pf = fit_power_law(xs, ys, sig);
    fr.model = "power law a x^b";
  }
  fr.n = pf.n;
  if (!pf.valid) {
    fr.result = "no power law: " + pf.note;
    f.notes.push_back(cname + ": " + pf.note);
    return;
  }
  fr.result = "b = " + pm(pf.exponent, pf.exponent_error) + ", a = " + fmt(pf.prefactor);
  fr.range = fmt(pf.x_min) + " .. " + fmt(pf.x_max);
  if (pf.n == 2) fr.result += pf.exponent_error > 0 ? " (2 points, errors from the seeds)" : " (2 points: no error)";
  if (!k_theta) {
    FigSeries c;
    c.name = "fit " + cname;
    c.color = color;
    c.thickness = 1.0f;
    for (int k = 0; k <= 50; ++k) {
      const double x = pf.x_min * std::pow(pf.x_max / pf.x_min, k / 50.0);
      c.x.push_back(x), c.y.push_back(pf.eval(x));
    }
    f.series.push_back(c);
  }
  f.notes.push_back(cname + ": exponent " + pm(pf.exponent, pf.exponent_error, 2));
}

// One curve's fit of quantity q along ax: a power law for rates and A_H
// (also k-theta for M_R(P0)), quadratics for M_R and zeta against delta
// sigma; the row has no model when q has no fit along ax.
FitRow fit_curve(Figure& f, const Quantity& q, const Axis& ax, const std::string& cname, int color,
                 const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& es,
                 const Run& first_run) {
  FitRow fr;
  fr.quantity = q.column;
  fr.x = ax.key;
  fr.curve = cname;
  fr.paper = paper_value(q.column, ax.key);
  // Weighted only when every point has an error from >= 2 seeds.
  std::vector<double> sig = es;
  for (double e : es)
    if (!(e > 0)) sig.clear();
  const bool poly = (q.column == std::string("m_r") || q.column == std::string("zeta")) &&
                    ax.key == "loading.delta_sigma";
  if (poly) fit_quadratic(fr, f, cname, color, xs, ys, sig);
  else if (q.column != std::string("zeta")) fit_power(fr, f, q, ax, cname, color, xs, ys, sig, first_run);
  return fr;
}

// The paper's law for q along ax, in grey (dashed in the SVG), over the x
// range of our points; empty where the paper gives none.
FigSeries paper_series(const Quantity& q, const Axis& ax, const Points& pts, MeanError Point::*field) {
  FigSeries ps;
  const PaperLaw law = paper_law(q.column, ax.key);
  std::vector<double> ax_x, ax_y;
  for (const auto& [cname, cps] : pts)
    for (const auto& p : cps)
      if (std::isfinite((p.*field).mean)) ax_x.push_back(p.x), ax_y.push_back((p.*field).mean);
  if (law.kind == PaperLaw::none || ax_x.size() < 2) return ps;
  ps.name = law.label;
  ps.color = 4;
  ps.thickness = 2.0f;
  ps.dashed = true;
  const double lo = *std::min_element(ax_x.begin(), ax_x.end()), hi = *std::max_element(ax_x.begin(), ax_x.end());
  if (law.kind == PaperLaw::polynomial) {
    for (int k = 0; k <= 50; ++k) {
      const double x = lo + (hi - lo) * k / 50.0;
      ps.x.push_back(x), ps.y.push_back(law.coef[0] + law.coef[1] * x + law.coef[2] * x * x);
    }
  } else {
    double lx = 0, ly = 0;
    int n = 0;
    for (std::size_t k = 0; k < ax_x.size(); ++k)
      if (ax_x[k] > 0 && ax_y[k] > 0) lx += std::log(ax_x[k]), ly += std::log(ax_y[k]), ++n;
    if (n >= 2 && lo > 0) {
      lx /= n, ly /= n;
      for (int k = 0; k <= 50; ++k) {
        const double x = lo * std::pow(hi / lo, k / 50.0);
        ps.x.push_back(x), ps.y.push_back(std::exp(ly + law.exponent * (std::log(x) - lx)));
      }
    }
  }
  return ps;
}

// Quantity q (field of the points) against ax: its figure, every curve's
// points, fit and the paper's law; the fits go to rep.fits.
void add_quantity_figure(Report& rep, const Quantity& q, MeanError Point::*field, const Axis& ax,
                         const Curves& curves, const Points& pts) {
  Figure f;
  f.file = std::string(q.file) + "_vs_" + ax.short_name + ".png";
  f.title = std::string(q.label) + " against " + ax.label + " (mean ± s.e. over seeds)";
  f.xlabel = ax.label;
  f.ylabel = q.label;
  f.y_include_zero = q.column == std::string("rate");
  f.log_x = q.column == std::string("zeta") && ax.key != "loading.delta_sigma";
  int color = 0;
  for (const auto& [cname, ps] : pts) {
    FigSeries s;
    s.name = cname;
    s.color = color;
    s.markers = true;
    std::vector<double> xs, ys, es;
    for (const auto& p : ps) {
      const MeanError& m = p.*field;
      s.x.push_back(p.x);
      s.y.push_back(m.mean);
      s.err.push_back(m.error);
      xs.push_back(p.x), ys.push_back(m.mean), es.push_back(m.error);
    }
    const FitRow fr = fit_curve(f, q, ax, cname, color, xs, ys, es, *curves.at(cname).front());
    if (!fr.model.empty()) rep.fits.push_back(fr);
    s.line = fr.model.empty();  // with a fit, the points stand alone beside its line, in the same colour
    f.series.push_back(s);
    ++color;
  }
  if (FigSeries ps = paper_series(q, ax, pts, field); !ps.x.empty()) f.series.push_back(ps);
  rep.figures.push_back(f);
}

// Everything against one swept axis: its ensemble table, and the figures
// and fits of the rate, M_R, zeta (and A_H against delta sigma).
void add_axis(Report& rep, const Sweep& sw, const std::vector<Axis>& axes, const Axis& ax,
              std::set<const Run*>& on_a_curve) {
  const Curves curves = curves_along(sw, axes, ax);
  for (const auto& [cname, rs] : curves) on_a_curve.insert(rs.begin(), rs.end());
  if (curves.empty()) return;  // no two points of one curve on this axis: the "Every condition" table has its runs
  const Points pts = points_along(curves, ax);
  rep.md_tables += ensemble_table(ax, pts);
  rep.md_tables += fabric_table(ax, pts);
  add_quantity_figure(rep, kRate, &Point::rate, ax, curves, pts);
  add_quantity_figure(rep, kMR, &Point::m_r, ax, curves, pts);
  add_quantity_figure(rep, kZeta, &Point::zeta, ax, curves, pts);
  if (ax.key == "loading.delta_sigma") add_quantity_figure(rep, kAH, &Point::a_h, ax, curves, pts);
}

// Every condition of the sweep (its runs grouped by everything but the
// sample), when some are on no axis's table: a sweep's `list` that changes
// one setting at a time has points that make no curve.
void add_conditions_table(Report& rep, const Sweep& sw, const std::vector<Axis>& axes,
                          const std::set<const Run*>& on_a_curve) {
  if (on_a_curve.size() == sw.runs.size()) return;
  std::map<std::string, std::vector<const Run*>> groups;
  for (const auto& r : sw.runs) groups[curve_name(r, axes, sw.keys, "")].push_back(&r);
  std::string md = "\n### Every condition\n\nSome conditions lie on no axis below (one setting changed at a time): "
                   "all of them, each over its samples.\n\n| condition | runs | regimes | window | dγ_P/dN | M_R / P0 | ζ "
                   "| A_H | B_L | B_U | sliding |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, g] : groups) md += "| " + name + point_cells(point_of(NAN, g));
  rep.md_tables = md + rep.md_tables;
}

// B_L, B_U over all ratcheting runs, by tangential law.
std::string bl_bu_table(const std::vector<Run>& runs) {
  std::string md =
      "\n### B_L, B_U (late means, ratcheting runs)\n\n| tangential | runs | B_L | B_U | B_U > B_L in |\n|---|---|---|---|---|\n";
  for (const char* law : {"classic", "objective"}) {
    std::vector<double> bl, bu;
    int bigger = 0;
    for (const auto& r : runs)
      if (r.row.value("tangential", "") == law && r.row.value("regime", "") == "ratcheting") {
        bl.push_back(num(r.row, "b_l")), bu.push_back(num(r.row, "b_u"));
        bigger += bu.back() > bl.back();
      }
    if (bl.empty()) continue;
    const MeanError a = mean_error(bl), b = mean_error(bu);
    md += std::string("| ") + law + " | " + std::to_string(a.n) + " | " + pm(a.mean, a.error) + " | " +
          pm(b.mean, b.error) + " | " + std::to_string(bigger) + " of " + std::to_string(a.n) + " |\n";
  }
  md += "| paper | | 0.04543 | 0.05554 | (B_U > B_L) |\n";
  return md;
}

// The regime map over (delta_sigma, mu): its table and its figure.
void add_regime_map(Report& rep, const std::vector<Run>& runs) {
  std::vector<RegimePoint> rp;
  for (const auto& r : runs) rp.push_back({r.delta_sigma, r.mu, r.row.value("regime", "?"), num(r.row, "rate")});
  const RegimeMap m = regime_map(rp);
  std::string& md = rep.regime_md;
  md = "\n### Regimes over (Δσ, μ)\n\n| μ \\ Δσ |";
  for (double d : m.delta_sigma) md += " " + fmt(d) + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < m.delta_sigma.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t j = 0; j < m.mu.size(); ++j) {
    md += "| " + fmt(m.mu[j]) + " |";
    for (std::size_t i = 0; i < m.delta_sigma.size(); ++i) {
      const RegimeCell& c = m.at(i, j);
      md += " " + c.majority + " (" + std::to_string(c.shakedown) + "/" + std::to_string(c.ratcheting) + "/" +
            std::to_string(c.collapse) + "/" + std::to_string(c.relaxing) + "/" + std::to_string(c.undetermined) +
            ") |";
    }
    md += "\n";
  }
  md += "\nRuns: shakedown/ratcheting/collapse/relaxing (gamma_P falling)/undetermined (fewer than 4 cycles); "
        "the rule is docs/model.md#regime.\n";
  rep.regime_figs.push_back({"regime_map.png", "Regime by majority over runs (delta sigma, mu)", m});
}

// The run shown in the single-run figures: --run, else the first finished.
const Run& shown_run(const std::vector<Run>& runs, int run) {
  if (run < 0) return runs.front();
  const Run* shown = nullptr;
  for (const auto& r : runs)
    if (r.row["run"].get<int>() == run) shown = &r;
  if (!shown) throw std::invalid_argument("--run " + std::to_string(run) + " is not a finished run of the table");
  return *shown;
}

// gamma_P against N, every run, a colour per condition.
void add_gamma_p_figure(Report& rep, const Sweep& sw, const std::vector<Axis>& axes) {
  Figure f;
  f.file = "gamma_p.png";
  f.title = "permanent strain gamma_P against cycle N (every finished run)";
  f.xlabel = "cycle N";
  f.ylabel = "gamma_P";
  f.y_include_zero = true;
  std::map<std::string, int> color_of;
  for (const auto& r : sw.runs) {
    const std::string c = curve_name(r, axes, sw.keys, "");
    const bool first = !color_of.count(c);
    if (first) color_of[c] = static_cast<int>(color_of.size());
    FigSeries s;
    s.name = first ? c : "";
    s.color = color_of[c];
    s.markers = true;
    s.x = r.cycles.count("cycle") ? r.cycles.at("cycle") : std::vector<double>{};
    s.y = r.cycles.count("gamma_p") ? r.cycles.at("gamma_p") : std::vector<double>{};
    f.series.push_back(s);
  }
  if (color_of.size() > 8) f.notes.push_back("(colours repeat after 8 conditions)");
  rep.figures.push_back(f);
}

// M_R and zeta against N (the paper's Fig. 6), a curve per condition: at
// each cycle the mean ± s.e. over the condition's samples, up to the last
// cycle all of them reached. Its table says when each levels off: the first
// cycle from which the mean stays within 1 % of its end value (M_R) or
// 0.01 of it (zeta), the end value being the mean of the last 10 cycles.
struct Resilience {
  std::vector<double> n;
  std::vector<MeanError> m_r, zeta;
};
Resilience resilience_of(const std::vector<const Run*>& g) {
  Resilience c;
  std::size_t len = std::numeric_limits<std::size_t>::max();
  for (const Run* r : g) {
    const bool has = r->cycles.count("cycle") && r->cycles.count("m_r") && r->cycles.count("zeta");
    len = std::min(len, has ? r->cycles.at("cycle").size() : std::size_t{0});
  }
  for (std::size_t k = 0; k < len; ++k) {
    std::vector<double> m, z;
    for (const Run* r : g) m.push_back(r->cycles.at("m_r")[k]), z.push_back(r->cycles.at("zeta")[k]);
    c.n.push_back(g.front()->cycles.at("cycle")[k]);
    c.m_r.push_back(mean_error(m)), c.zeta.push_back(mean_error(z));
  }
  return c;
}

// The end value (mean of the last 10 cycles) and the first cycle from which
// every value stays within tol of it (relative: tol times the end value).
std::pair<double, int> level_from(const std::vector<double>& n, const std::vector<MeanError>& v, double tol,
                                  bool relative) {
  const std::size_t len = v.size(), tail = std::min<std::size_t>(10, len);
  double end = 0;
  for (std::size_t k = len - tail; k < len; ++k) end += v[k].mean / static_cast<double>(tail);
  const double band = relative ? tol * std::abs(end) : tol;
  std::size_t first = len;
  while (first > 0 && std::abs(v[first - 1].mean - end) <= band) --first;
  return {end, first < len ? static_cast<int>(n[first]) : -1};  // -1: drifting still at the last cycle
}

std::string from_text(int cycle) { return cycle < 0 ? "not level" : std::to_string(cycle); }

void add_resilience_vs_n(Report& rep, const Sweep& sw, const std::vector<Axis>& axes) {
  std::map<std::string, std::vector<const Run*>> groups;
  for (const auto& r : sw.runs) groups[curve_name(r, axes, sw.keys, "")].push_back(&r);
  Figure fm, fz;
  fm.file = "m_r_vs_cycle.png", fz.file = "zeta_vs_cycle.png";
  fm.title = "M_R / P0 against cycle N (mean ± s.e. over seeds, per condition)";
  fz.title = "zeta against cycle N (mean ± s.e. over seeds, per condition)";
  fm.xlabel = fz.xlabel = "cycle N";
  fm.ylabel = "M_R / P0", fz.ylabel = "zeta";
  // The paper's Fig. 6 gives no values, only what the curves do.
  fm.notes = {"paper (Fig. 6): rises, level within a few cycles", "at small delta sigma, not by N = 1000 at 0.35"};
  fz.notes = {"paper (Fig. 6): falls slightly, level within a few", "cycles at small delta sigma, not by N = 1000 at 0.35"};
  std::string md = "\n### M_R and ζ against N\n\nPer condition, the mean over its samples at each cycle (up to the last "
                   "cycle all reached); the end value is the mean over the last 10 of those cycles, and \"level from\" "
                   "the first cycle from which the mean stays within 1 % of it (M_R) or 0.01 (ζ); \"not level\": even the last "
                   "cycle is outside that band. Every cycle's means: `resilience_vs_cycle.csv`.\n\n"
                   "| condition | runs | cycles | M_R / P0 at N = 1 | at the end | level from | ζ at N = 1 | at the end "
                   "| level from |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string csv = "condition,runs,cycle,m_r,m_r_error,zeta,zeta_error\n";
  auto num_text = [](double v, int prec) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    return std::string(b);
  };
  int color = 0;
  for (const auto& [name, g] : groups) {
    const Resilience c = resilience_of(g);
    if (c.n.empty()) continue;
    for (std::size_t k = 0; k < c.n.size(); ++k)
      csv += "\"" + name + "\"," + std::to_string(g.size()) + "," + num_text(c.n[k], 6) + "," +
             num_text(c.m_r[k].mean, 7) + "," + num_text(c.m_r[k].error, 3) + "," + num_text(c.zeta[k].mean, 6) + "," +
             num_text(c.zeta[k].error, 3) + "\n";
    const auto [m_end, m_from] = level_from(c.n, c.m_r, 0.01, true);
    const auto [z_end, z_from] = level_from(c.n, c.zeta, 0.01, false);
    md += "| " + name + " | " + std::to_string(g.size()) + " | " + std::to_string(c.n.size()) + " | " +
          pm(c.m_r.front().mean, c.m_r.front().error) + " | " + fmt(m_end, 4) + " | " + from_text(m_from) +
          " | " + pm(c.zeta.front().mean, c.zeta.front().error) + " | " + fmt(z_end, 3) + " | " +
          from_text(z_from) + " |\n";
    // The mean as a line; its error bars at about ten cycles, where they can be told apart.
    const std::size_t every = std::max<std::size_t>(1, c.n.size() / 10);
    for (auto [f, v] : {std::pair{&fm, &c.m_r}, std::pair{&fz, &c.zeta}}) {
      FigSeries s, bars;
      s.name = name;
      s.color = bars.color = color;
      bars.line = false;
      s.x = c.n;
      for (std::size_t k = 0; k < v->size(); ++k) {
        s.y.push_back((*v)[k].mean);
        if (k % every == 0 || k + 1 == v->size())
          bars.x.push_back(c.n[k]), bars.y.push_back((*v)[k].mean), bars.err.push_back((*v)[k].error);
      }
      f->series.push_back(s);
      f->series.push_back(bars);
    }
    ++color;
  }
  if (color > 8) fm.notes.push_back("(colours repeat after 8 conditions)"), fz.notes.push_back(fm.notes.back());
  // A legend line is about 3.5 % of the plot's height: room above the curves for all of them.
  fm.legend_room = fz.legend_room = std::min(0.6, 0.035 * static_cast<double>(color + fm.notes.size()) + 0.03);
  rep.resilience_md = md;
  rep.resilience_csv = csv;
  rep.figures.push_back(fm);
  rep.figures.push_back(fz);
}

// The shown run's last cycle from its series.csv: the measured q (wall
// stresses, P0), gamma, t / T0 within the cycle and the sliding fraction.
struct LastCycle {
  std::size_t n_cycles = 0;
  double gamma0 = 0.0, gamma_r = 0.0;
  std::vector<double> q, g, t, sliding;
};
LastCycle last_cycle(const Run& shown) {
  LastCycle lc;
  const Columns series = run_dir::read_columns_lenient((shown.dir / run_dir::kSeries).string());
  const auto& cyc = shown.cycles;
  const std::size_t nc = cyc.count("cycle") ? cyc.at("cycle").size() : 0;
  if (nc < 1 || !series.count("t")) return lc;
  lc.n_cycles = nc;
  const double t_end = cyc.at("t")[nc - 1], t_begin = nc >= 2 ? cyc.at("t")[nc - 2] : 0.0;
  lc.gamma0 = nc >= 2 ? cyc.at("gamma_p")[nc - 2] : 0.0, lc.gamma_r = cyc.at("gamma_r")[nc - 1];
  const double P0 = shown.p0 * shown.scene.contact.k_n;
  const auto& t = series.at("t");
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_begin - 1e-12 * t_end && t[k] <= t_end * (1 + 1e-12)) {
      lc.q.push_back((series.at("sigma2_wall")[k] - series.at("sigma1_wall")[k]) / P0);
      lc.g.push_back(series.at("gamma")[k]);
      lc.t.push_back((t[k] - t_begin) / (t_end - t_begin));
      lc.sliding.push_back(series.at("sliding")[k]);
    }
  return lc;
}

// The limit loop, scaled (q* against gamma*), with the joint fit's branches
// and the paper's B_L, B_U drawn with our M_R.
Figure loop_figure(const Run& shown, const LastCycle& lc, const LoopFit& lf) {
  const std::string name = shown.row["dir"].get<std::string>();
  Figure f;
  f.file = "loop.png";
  f.title = "limit loop of " + name + " (cycle " + fmt(shown.cycles.at("cycle")[lc.n_cycles - 1]) +
            "), scaled: q* against gamma*";
  f.xlabel = "gamma* = gamma0 + gamma_R/2 - gamma";
  f.ylabel = "q* = delta sigma/2 - q";
  FigSeries d;
  d.name = "simulation (wall stresses)";
  d.markers = true;
  d.line = false;
  const double half = 0.5 * shown.delta_sigma;
  for (std::size_t k = 0; k < lc.q.size(); ++k)
    d.x.push_back(lc.gamma0 + 0.5 * lc.gamma_r - lc.g[k]), d.y.push_back(half - lc.q[k]);
  f.series.push_back(d);
  if (!lf.valid) return f;
  for (int branch = 0; branch < 2; ++branch) {
    FigSeries c;
    c.name = branch == 0 ? "fit, loading (B_L)" : "fit, unloading (B_U)";
    c.color = 1 + branch;
    for (int k = 0; k <= 60; ++k) {
      const double qs = -half + 2 * half * k / 60.0, u = half * half - qs * qs;
      c.x.push_back(qs / lf.m_r + (branch == 0 ? lf.b_l : -lf.b_u) * u);
      c.y.push_back(qs);
    }
    f.series.push_back(c);
  }
  {  // The paper's B_L, B_U with our M_R: the shape its Fig. 8 fits.
    FigSeries c;
    c.name = "paper B_L = 0.04543, B_U = 0.05554 (our M_R)";
    c.color = 4;
    c.dashed = true;
    for (int branch = 0; branch < 2; ++branch)
      for (int k = 0; k <= 60; ++k) {
        const double qs = branch == 0 ? -half + 2 * half * k / 60.0 : half - 2 * half * k / 60.0;
        const double u = half * half - qs * qs;
        c.x.push_back(qs / lf.m_r + (branch == 0 ? 0.04543 : -0.05554) * u);
        c.y.push_back(qs);
      }
    f.series.push_back(c);
  }
  f.notes.push_back("M_R = " + pm(lf.m_r, lf.m_r_error) + " P0");
  f.notes.push_back("B_L = " + pm(lf.b_l, lf.b_l_error) + ", B_U = " + pm(lf.b_u, lf.b_u_error));
  return f;
}

std::string loop_text(const Run& shown, const LastCycle& lc, const LoopFit& lf) {
  if (!lf.valid) return "";
  return "\nLimit loop of " + shown.row["dir"].get<std::string>() + " (last cycle), joint fit with M_R free: M_R = " +
         pm(lf.m_r, lf.m_r_error) + " P0, B_L = " + pm(lf.b_l, lf.b_l_error) + ", B_U = " +
         pm(lf.b_u, lf.b_u_error) + "; fitted loop area (B_L+B_U)Δσ³/6 = " + fmt(lf.a_h_model) +
         " against the measured A_H = " + fmt(shown.cycles.at("a_h")[lc.n_cycles - 1]) + ".\n";
}

Figure sliding_figure(const Run& shown, const LastCycle& lc) {
  Figure s;
  s.file = "sliding.png";
  s.title = "fraction of sliding contacts over the last cycle of " + shown.row["dir"].get<std::string>();
  s.xlabel = "t / T0 within the cycle";
  s.ylabel = "sliding fraction";
  s.y_include_zero = true;
  FigSeries ss;
  ss.x = lc.t, ss.y = lc.sliding;
  ss.name = "|f_t| = mu f_n";
  s.series.push_back(ss);
  return s;
}

// The limit loop of the shown run's last cycle with the joint fit, and its
// sliding fraction over that cycle.
void add_limit_loop(Report& rep, const Run& shown) {
  const LastCycle lc = last_cycle(shown);
  if (lc.n_cycles == 0) return;
  const LoopFit lf = fit_limit_loop(lc.q, lc.g, shown.delta_sigma, lc.gamma0, lc.gamma_r);
  rep.figures.push_back(loop_figure(shown, lc, lf));
  rep.loop_md = loop_text(shown, lc, lf);
  rep.figures.push_back(sliding_figure(shown, lc));
}

// The vortex cells of the shown run's checkpoint, with the ids of the run's
// own tracking when its cells file of that cycle found the same cells (a
// run made with other vortex parameters keeps its own file; the picture is
// then untracked).
void add_vortex_picture(Report& rep, const Run& shown) {
  const Simulation sim = load_checkpoint_input((shown.dir / run_dir::kCheckpoint).string());
  Snapshot s = sim.snapshot(false);
  if (s.dx.size() != s.x.size() || s.x.empty()) return;
  VortexFigure v;
  v.cells = find_vortex_cells(s.x, s.y, s.dx, s.dy, s.box_w, s.box_h, {}, s.rattler);
  char name[64];
  std::snprintf(name, sizeof name, "fields/cells_%06d.csv", s.cycle);
  std::ifstream cf(shown.dir / name);
  std::string line;
  std::getline(cf, line);
  std::vector<std::string> rows;
  while (std::getline(cf, line))
    if (!line.empty()) rows.push_back(line);
  bool same = rows.size() == v.cells.cells.size();
  for (std::size_t k = 0; same && k < rows.size(); ++k) {
    double cx = 0, cy = 0;
    int id = 0, sense = 0;
    same = std::sscanf(rows[k].c_str(), "%d,%d,%lf,%lf", &id, &sense, &cx, &cy) == 4 &&
           std::abs(cx - v.cells.cells[k].cx) < 1e-9 && std::abs(cy - v.cells.cells[k].cy) < 1e-9;
  }
  for (std::size_t k = 0; same && k < rows.size(); ++k) v.cells.cells[k].id = std::atoi(rows[k].c_str());
  v.title = "vortex cells of " + shown.row["dir"].get<std::string>() + ", cycle " + std::to_string(s.cycle) + ": " +
            std::to_string(v.cells.cells.size()) + " cells (red: counter-clockwise, blue: clockwise)";
  v.file = "vortex.png";
  v.snapshot = std::move(s);
  rep.vortex_figs.push_back(std::move(v));
}

// The vortex cells over the runs that tracked them (their table columns).
std::string vortex_summary(const std::vector<Run>& runs) {
  std::vector<double> cells, life, maxl;
  for (const auto& r : runs)
    if (r.row["vortex_mean_cells"].is_number()) {
      cells.push_back(num(r.row, "vortex_mean_cells"));
      life.push_back(num(r.row, "vortex_mean_lifetime"));
      maxl.push_back(num(r.row, "vortex_max_lifetime"));
    }
  const MeanError a = mean_error(cells), b = mean_error(life);
  return "\n### Vortex cells\n\nOver " + std::to_string(a.n) + " runs: " + pm(a.mean, a.error) +
         " cells per cycle, mean lifetime " + pm(b.mean, b.error) + " cycles, longest " +
         fmt(*std::max_element(maxl.begin(), maxl.end())) +
         " cycles (lifetimes are bounded by the run length; the paper: hundreds of cycles).\n";
}

// The vortex picture and summary, for a shown run with a checkpoint.
void add_vortex_cells(Report& rep, const Run& shown, const std::vector<Run>& runs) {
  if (!fs::exists(shown.dir / run_dir::kCheckpoint)) return;
  add_vortex_picture(rep, shown);
  if (shown.row.contains("vortex_mean_cells") && shown.row["vortex_mean_cells"].is_number())
    rep.vortex_md = vortex_summary(runs);
}

void write_fits_csv(const fs::path& out, const std::vector<FitRow>& fits) {
  std::string csv = "quantity,x,curve,model,result,range,n,paper\n";
  auto q = [](const std::string& s) { return "\"" + s + "\""; };
  for (const auto& f : fits)
    csv += f.quantity + "," + f.x + "," + q(f.curve) + "," + q(f.model) + "," + q(f.result) + "," + q(f.range) +
           "," + std::to_string(f.n) + "," + q(f.paper) + "\n";
  std::ofstream(out / "fits.csv") << csv;
}

// The figures' files: the SVG plots, and the PNGs where the renderer is built.
struct Written {
  std::vector<std::string> pngs;
  std::size_t svgs = 0;
  std::string note;  // for report.md when there are no PNGs
};
Written write_figures(const Sweep& sw, const Report& rep, bool no_figures) {
  Written w;
  if (no_figures) return w;
  w.svgs = write_report_svgs(sw.out.string(), sw.width, sw.height, rep.figures).size();
#ifdef RATCHET_HAVE_SNAPSHOT
  w.pngs = render_report_figures(sw.out.string(), sw.width, sw.height, rep.figures, rep.vortex_figs, rep.regime_figs);
#else
  w.note = "\n(no PNG figures: this ratchet was built without the renderer, RATCHET_BUILD_GL=OFF; the plots "
           "are in the .svg files)\n";
#endif
  return w;
}

void write_report_md(const ReportOptions& o, const Sweep& sw, const Report& rep, const Written& figs) {
  std::set<int> seeds;
  for (const auto& r : sw.runs) seeds.insert(r.row.value("seed", 0));
  std::string md = "# Report: " + sw.table.value("sweep", std::string("sweep")) + "\n\nMade by `ratchet report " +
                   sw.dir.string() + (o.window == "as_run" ? "" : " --window " + o.window) + "` from `table.json` (" +
                   std::to_string(sw.runs.size()) + " finished runs, " + std::to_string(sw.unfinished) +
                   " not finished). Disks: " + std::to_string(sw.runs.front().row.value("n_disks", 0)) + "; seeds:";
  for (int s : seeds) md += " " + std::to_string(s);
  md += o.window == "steady"
            ? ". Means ± standard errors over the seeds of each condition; rates are the fitted dγ_P/dN of each "
              "run over its steady window, found from its cycles.csv by the MSER rule (docs/model.md §8.11; "
              "`window`: the first cycles over the samples .. the last, and how many levelled off before half "
              "the run), compression-positive.\n"
            : ". Means ± standard errors over the seeds of each condition; rates are the fitted dγ_P/dN of each "
              "run over its own window (summary.json `window`, docs/model.md §8.11), compression-positive.\n";
  md += "Each plot is also written as SVG (same name, `.svg`); the paper's law is drawn in grey beside ours "
        "(its exponent through our mean where the paper gives no prefactor).\n";
  md += rep.md_tables + rep.resilience_md + rep.bl_md + rep.regime_md + rep.loop_md + rep.vortex_md;
  md += "\n### Fits\n\n| quantity | against | curve | model | result | range | points | paper |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : rep.fits)
    md += "| " + f.quantity + " | " + f.x + " | " + f.curve + " | " + f.model + " | " + f.result + " | " + f.range +
          " | " + std::to_string(f.n) + " | " + f.paper + " |\n";
  md += "\n### Figures\n\n";
  for (const auto& w : figs.pngs) md += "![](" + fs::path(w).filename().string() + ")\n";
  md += figs.note;
  std::ofstream(sw.out / "report.md") << md;
}

}  // namespace

CLI::App* add_report_command(CLI::App& app, ReportOptions& o) {
  auto* c = app.add_subcommand("report", "figures (PNG) and fits of a sweep directory: DIR/report/");
  c->add_option("dir", o.dir, "sweep directory (with table.json, from ratchet sweep)")->required();
  c->add_option("--out", o.out, "report directory (default DIR/report)");
  c->add_option("--run", o.run, "the run shown in the single-run figures (default: the first finished)");
  c->add_option("--size", o.size, "figure size WxH (default 900x640)");
  c->add_option("--window", o.window,
                "as_run: each run's own rates and means (summary.json); steady: recomputed over the steady window "
                "found from its cycles.csv (docs/model.md#steady-window)")
      ->check(CLI::IsMember({"as_run", "steady"}));
  c->add_flag("--no-figures", o.no_figures, "only report.md and fits.csv (no OSMesa needed)");
  c->add_flag("--quiet", o.quiet, "no messages");
  return c;
}


int run_report(const ReportOptions& o) {
  return with_exit_codes([&]() -> int {
    const Sweep sw = read_sweep(o);
    const std::vector<Axis> axes = swept_axes(sw.runs);
    Report rep;
    std::set<const Run*> on_a_curve;
    for (const auto& ax : axes) add_axis(rep, sw, axes, ax, on_a_curve);
    add_conditions_table(rep, sw, axes, on_a_curve);
    rep.bl_md = bl_bu_table(sw.runs);
    add_regime_map(rep, sw.runs);
    const Run& shown = shown_run(sw.runs, o.run);
    add_gamma_p_figure(rep, sw, axes);
    add_resilience_vs_n(rep, sw, axes);
    add_limit_loop(rep, shown);
    add_vortex_cells(rep, shown, sw.runs);
    write_fits_csv(sw.out, rep.fits);
    std::ofstream(sw.out / "resilience_vs_cycle.csv") << rep.resilience_csv;
    const Written figs = write_figures(sw, rep, o.no_figures);
    write_report_md(o, sw, rep, figs);
    if (!o.quiet)
      std::fprintf(stderr, "report: %s/report.md, fits.csv, %zu figure(s) and %zu SVG plot(s) from %zu finished runs\n",
                   sw.out.c_str(), figs.pngs.size(), figs.svgs, sw.runs.size());
    return 0;
  });
}

}  // namespace ratchet
