// The run directory's file formats and readers (ratchet/run_dir.h).
#include "ratchet/run_dir.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ratchet/scene_io.h"

namespace fs = std::filesystem;

namespace ratchet::run_dir {

const char* const kSeriesHeader = "t,sigma1,sigma2,sigma1_wall,sigma2_wall,eps1,eps2,gamma,q,sliding,kinetic\n";
const char* const kCyclesHeader =
    "cycle,t,gamma_p,rate,eps1,eps2,eps1_r,eps2_r,gamma_r,m_r,zeta,a_h,b_l,b_u,sliding_mean,sliding_peak,phi,z,"
    "work,d_kinetic,d_elastic,friction,viscous,imbalance,rattlers,z_nr,overlap_mean,ratchet_contacts,ratchet_dissipation,"
    "ratchet_age,ratchet_in_cells,contacts_in_cells,a_c_peak,a_n_peak,a_c_end,a_n_end\n";

std::string series_row(const SeriesSample& s) {
  char row[512];
  std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.t, s.sigma1,
                s.sigma2, s.sigma1_wall, s.sigma2_wall, s.eps1, s.eps2, s.gamma, s.q, s.sliding, s.kinetic);
  return row;
}

std::string cycles_row(const CycleRecord& c) {
  char row[1024];
  std::snprintf(row, sizeof row,
                "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                c.cycle, c.t, c.gamma_p, c.rate, c.eps1, c.eps2, c.eps1_r, c.eps2_r, c.gamma_r, c.m_r, c.zeta, c.a_h,
                c.b_l, c.b_u, c.sliding_mean, c.sliding_peak, c.phi, c.z, c.work, c.d_kinetic, c.d_elastic,
                c.friction, c.viscous, c.imbalance, static_cast<int>(c.rattlers), c.z_nr, c.overlap_mean,
                static_cast<int>(c.ratchet_contacts), c.ratchet_dissipation, c.ratchet_age, c.ratchet_in_cells,
                c.contacts_in_cells, c.a_c_peak, c.a_n_peak, c.a_c_end, c.a_n_end);
  return row;
}

std::vector<std::string> header_names(const std::string& line) {
  std::vector<std::string> names;
  std::stringstream ss(line);
  std::string n;
  while (std::getline(ss, n, ',')) names.push_back(n);
  if (!names.empty() && !names.back().empty() && names.back().back() == '\n') names.back().pop_back();
  return names;
}

namespace {

}  // namespace

Columns read_columns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read '" + path + "': " + std::strerror(errno));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = header_names(line);
  Columns c;
  for (const auto& n : names) c[n];
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string v;
    std::size_t k = 0;
    for (; k < names.size() && std::getline(ss, v, ','); ++k) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str())
        throw std::invalid_argument("'" + path + "' line " + std::to_string(row) + ": '" + v + "' is not a number");
      c[names[k]].push_back(d);
    }
    if (k != names.size())
      throw std::invalid_argument("'" + path + "' line " + std::to_string(row) + ": fewer columns than the header");
  }
  return c;
}

Columns read_columns_lenient(const std::string& path) {
  Columns c;
  std::ifstream in(path);
  if (!in) return c;
  std::string line;
  if (!std::getline(in, line)) return c;
  const std::vector<std::string> names = header_names(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string v;
    for (std::size_t k = 0; k < names.size() && std::getline(ss, v, ','); ++k) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      c[names[k]].push_back(end != v.c_str() ? d : NAN);
    }
  }
  return c;
}

std::vector<SeriesSample> read_series(const std::string& path, double t_max) {
  std::vector<SeriesSample> out;
  std::ifstream f(path);
  std::string line;
  if (!f || !std::getline(f, line)) return out;
  const std::vector<std::string> cols = header_names(line);
  auto field = [](SeriesSample& s, const std::string& name) -> double* {
    if (name == "t") return &s.t;
    if (name == "sigma1") return &s.sigma1;
    if (name == "sigma2") return &s.sigma2;
    if (name == "sigma1_wall") return &s.sigma1_wall;
    if (name == "sigma2_wall") return &s.sigma2_wall;
    if (name == "eps1") return &s.eps1;
    if (name == "eps2") return &s.eps2;
    if (name == "gamma") return &s.gamma;
    if (name == "q") return &s.q;
    if (name == "sliding") return &s.sliding;
    if (name == "kinetic") return &s.kinetic;
    return nullptr;
  };
  const double tol = 1e-9 * std::max(std::abs(t_max), 1e-30);
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    SeriesSample s;
    std::size_t a = 0;
    for (std::size_t k = 0; k < cols.size() && a <= line.size(); ++k) {
      const std::size_t e = std::min(line.find(',', a), line.size());
      if (double* v = field(s, cols[k])) *v = std::strtod(line.c_str() + a, nullptr);
      a = e + 1;
    }
    if (s.t > t_max + tol) break;
    out.push_back(s);
  }
  return out;
}

Scene read_scene(const std::string& dir) { return load_scene((fs::path(dir) / kScene).string()); }

namespace {

// A number at j[key]: def when the key is missing, NaN for null (how a NaN is written).
double number(const nlohmann::json& j, const char* key, double def) {
  const auto it = j.find(key);
  if (it == j.end()) return def;
  return it->is_null() ? NAN : it->get<double>();
}

}  // namespace

Summary read_summary(const std::string& dir) {
  const std::string path = (fs::path(dir) / kSummary).string();
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) throw std::invalid_argument("not a JSON object");
    Summary s;
    s.status = j.value("status", "");
    if (j.contains("cycles")) s.cycles = j["cycles"].get<long long>();
    const nlohmann::json none = nlohmann::json::object();
    const nlohmann::json& regime = j.contains("regime") ? j["regime"] : none;
    s.regime = regime.value("name", "");
    s.rate = number(regime, "rate", 0.0);
    s.rate_error = number(regime, "rate_error", 0.0);
    s.gamma_r = number(regime, "gamma_r", 0.0);
    if (j.contains("late_means"))
      for (const auto& [k, v] : j["late_means"].items())
        if (v.is_number() || v.is_null()) s.late_means[k] = v.is_null() ? NAN : v.get<double>();
    if (j.contains("preparation") && j["preparation"].is_object()) {
      const nlohmann::json& p = j["preparation"];
      s.preparation = Summary::Preparation{number(p, "phi", 0.0), number(p, "z", 0.0), number(p, "z_nr", 0.0),
                                           number(p, "rattler_fraction", 0.0)};
    }
    if (j.contains("vortex") && j["vortex"].is_object()) {
      const nlohmann::json& v = j["vortex"];
      Summary::Vortex x;
      x.mean_cells_per_cycle = number(v, "mean_cells_per_cycle", 0.0);
      x.mean_lifetime = number(v, "mean_lifetime", 0.0);
      x.max_lifetime = v.value("max_lifetime", 0LL);
      if (v.contains("persistence"))
        for (const auto& l : v["persistence"]["lags"])
          if (l.value("lag", 0) == 1) {
            x.c_nonaffine_lag1 = number(l, "c_nonaffine", NAN);
            x.c_vorticity_lag1 = number(l, "c_vorticity", NAN);
          }
      s.vortex = x;
    }
    if (j.contains("window") && j["window"].is_object()) {
      const nlohmann::json& w = j["window"];
      s.window = Summary::Window{w.value("first_cycle", 0LL), w.value("steady", false)};
    }
    s.wall_clock_s = number(j, "wall_clock_s", 0.0);
    s.cpu_s = number(j, "cpu_s", 0.0);
    return s;
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

Input resolve_input(const std::string& arg) {
  Input in;
  in.path = arg;
  if (fs::is_directory(in.path)) {
    in.path = (fs::path(in.path) / kCheckpoint).string();
    if (!fs::exists(in.path))
      throw std::invalid_argument("'" + arg + "' is a directory without a checkpoint.bin: give a run directory, "
                                  "a checkpoint or a scene");
  }
  if (!fs::exists(in.path)) in.path = find_scene(arg);
  in.kind = looks_like_scene_text(in.path) ? Input::Kind::scene : Input::Kind::checkpoint;
  return in;
}

}  // namespace ratchet::run_dir
