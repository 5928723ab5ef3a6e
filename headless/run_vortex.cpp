#include "run_vortex.h"

#include "ratchet/run_dir.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace ratchet {
namespace {

constexpr const char* kVortexHeader =
    "cycle,cells,cells_ccw,cells_cw,mean_radius,mean_abs_rotation,omega_rms,mean_age,max_age,ended,rattlers,box_w,"
    "box_h\n";
constexpr const char* kPersistenceHeader =
    "cycle,lag,disks,c_nonaffine,c_nonaffine_all,vorticity_disks,c_vorticity\n";
constexpr const char* kLivesHeader = "id,sense,born,last,lifetime,mean_radius\n";
constexpr const char* kCellsHeader = "id,sense,cx,cy,nodes,area,radius,circulation,rotation,peak,born,age,radius_sum\n";

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(errno) +
                           " (check the directory exists, is writable and the disk is not full)");
}

std::vector<std::vector<double>> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string displacement_path(const std::string& dir, int cycle) {
  char name[64];
  std::snprintf(name, sizeof name, "displacement_%06d.csv", cycle);
  return (fs::path(dir) / "fields" / name).string();
}

std::string cells_path(const std::string& dir, int cycle) {
  char name[64];
  std::snprintf(name, sizeof name, "cells_%06d.csv", cycle);
  return (fs::path(dir) / "fields" / name).string();
}

}  // namespace

std::vector<VortexCell> read_vortex_cells(const std::string& path) {
  std::vector<VortexCell> cells;
  for (const auto& r : read_rows(path)) {
    if (r.size() < 13) throw std::runtime_error("'" + path + "': a row has fewer than 13 columns");
    VortexCell c;
    c.id = static_cast<int>(r[0]);
    c.sense = static_cast<int>(r[1]);
    c.cx = r[2], c.cy = r[3];
    c.nodes = static_cast<int>(r[4]);
    c.area = r[5], c.radius = r[6], c.circulation = r[7], c.rotation = r[8], c.peak = r[9];
    c.born = static_cast<int>(r[10]);
    c.age = static_cast<int>(r[11]);
    c.radius_sum = r[12];
    cells.push_back(c);
  }
  return cells;
}

DisplacementField read_displacement_field(const std::string& path) {
  auto c = run_dir::read_columns(path);
  for (const char* col : {"x", "y", "dx", "dy"})
    if (!c.count(col)) throw std::invalid_argument("'" + path + "' has no column " + col);
  DisplacementField f;
  f.x = std::move(c["x"]), f.y = std::move(c["y"]), f.dx = std::move(c["dx"]), f.dy = std::move(c["dy"]);
  f.has_rattlers = c.count("rattler") > 0;
  f.rattler.assign(f.x.size(), 0);
  if (f.has_rattlers)
    for (std::size_t i = 0; i < f.x.size(); ++i) f.rattler[i] = c["rattler"][i] != 0.0;
  return f;
}

RunVortex::RunVortex(RunVortex&& o) noexcept
    : dir_(std::move(o.dir_)), vortex_(o.vortex_), lives_(o.lives_), persistence_(o.persistence_),
      persistence_fields_(std::move(o.persistence_fields_)), params_(o.params_), tracker_(std::move(o.tracker_)) {
  o.vortex_ = o.lives_ = o.persistence_ = nullptr;
}

RunVortex& RunVortex::operator=(RunVortex&& o) noexcept {
  std::swap(dir_, o.dir_);
  std::swap(vortex_, o.vortex_);
  std::swap(lives_, o.lives_);
  std::swap(persistence_, o.persistence_);
  std::swap(persistence_fields_, o.persistence_fields_);
  std::swap(params_, o.params_);
  std::swap(tracker_, o.tracker_);
  return *this;
}

RunVortex::~RunVortex() {
  if (vortex_) std::fclose(vortex_);
  if (lives_) std::fclose(lives_);
  if (persistence_) std::fclose(persistence_);
}

void RunVortex::create(const std::string& dir, int lags) {
  dir_ = dir;
  persistence_fields_ = FieldPersistence(lags);
  persistence_ = std::fopen((dir + "/persistence.csv").c_str(), "w");
  if (!persistence_) fail("write", dir + "/persistence.csv");
  std::fputs(kPersistenceHeader, persistence_);
  vortex_ = std::fopen((dir + "/vortex.csv").c_str(), "w");
  if (!vortex_) fail("write", dir + "/vortex.csv");
  lives_ = std::fopen((dir + "/vortex_lives.csv").c_str(), "w");
  if (!lives_) fail("write", dir + "/vortex_lives.csv");
  std::fputs(kVortexHeader, vortex_);
  std::fputs(kLivesHeader, lives_);
  flush();
}

void RunVortex::reopen(const std::string& dir, const std::map<std::string, std::int64_t>& meta, int cycle,
                       int lags) {
  dir_ = dir;
  const auto it_v = meta.find("vortex.csv.bytes");
  if (it_v == meta.end()) return;  // fields were off (or the run predates vortex output)
  for (const char* name : {"vortex.csv", "vortex_lives.csv", "persistence.csv"}) {
    const auto it = meta.find(std::string(name) + ".bytes");
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (it == meta.end() || ec || size < static_cast<std::uintmax_t>(it->second))
      throw std::runtime_error("'" + p.string() + "' is missing or shorter than when the checkpoint was written; "
                               "start the run again");
    fs::resize_file(p, static_cast<std::uintmax_t>(it->second), ec);
    if (ec) throw std::runtime_error("cannot truncate '" + p.string() + "': " + ec.message());
  }
  vortex_ = std::fopen((dir + "/vortex.csv").c_str(), "a");
  if (!vortex_) fail("append to", dir + "/vortex.csv");
  lives_ = std::fopen((dir + "/vortex_lives.csv").c_str(), "a");
  if (!lives_) fail("append to", dir + "/vortex_lives.csv");
  persistence_ = std::fopen((dir + "/persistence.csv").c_str(), "a");
  if (!persistence_) fail("append to", dir + "/persistence.csv");
  // The correlations' memory: the last `lags` cycles' fields, found again
  // from their displacement files and the exact boxes vortex.csv keeps.
  persistence_fields_ = FieldPersistence(lags);
  for (const auto& r : read_rows(dir + "/vortex.csv")) {
    if (r.size() < 13 || r[0] > cycle || r[0] <= cycle - lags) continue;
    const int c = static_cast<int>(r[0]);
    const DisplacementField f = read_displacement_field(displacement_path(dir, c));
    const VortexCells cells = find_vortex_cells(f.x, f.y, f.dx, f.dy, r[11], r[12], params_, f.rattler);
    persistence_fields_.update(make_cycle_field(c, f.x, f.y, f.dx, f.dy, f.rattler, cells));
  }
  std::vector<VortexCell> live;
  if (cycle > 0 && fs::exists(cells_path(dir, cycle))) live = read_vortex_cells(cells_path(dir, cycle));
  const auto it_n = meta.find("vortex.next_id");
  tracker_.restore(live, it_n == meta.end() ? 0 : static_cast<int>(it_n->second), cycle);
}

void RunVortex::flush() {
  if (std::fflush(vortex_) != 0) fail("write", dir_ + "/vortex.csv");
  if (std::fflush(lives_) != 0) fail("write", dir_ + "/vortex_lives.csv");
  if (std::fflush(persistence_) != 0) fail("write", dir_ + "/persistence.csv");
}

void RunVortex::cycle(const Simulation& sim) {
  if (!vortex_) return;
  const Snapshot s = sim.snapshot(false);
  if (s.dx.size() != s.x.size()) return;
  cycle(sim.cycle(), s.x, s.y, s.dx, s.dy, s.box_w, s.box_h, s.rattler);
}

void RunVortex::cycle(int cycle, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& dx, const std::vector<double>& dy, double box_w, double box_h,
                      const std::vector<std::uint8_t>& excluded) {
  if (!vortex_) return;
  VortexCells found = find_vortex_cells(x, y, dx, dy, box_w, box_h, params_, excluded);
  for (const FieldCorrelation& c :
       persistence_fields_.update(make_cycle_field(cycle, x, y, dx, dy, excluded, found)))
    std::fprintf(persistence_, "%d,%d,%d,%.9g,%.9g,%d,%.9g\n", c.cycle, c.lag, c.disks, c.nonaffine, c.nonaffine_all,
                 c.vorticity_disks, c.vorticity);
  int n_rattlers = 0;
  for (std::uint8_t v : excluded) n_rattlers += v;
  const std::size_t ended_before = tracker_.ended().size();
  tracker_.update(cycle, found);
  std::string text = kCellsHeader;
  char row[400];
  int ccw = 0, max_age = 0;
  double r_sum = 0, rot_sum = 0, age_sum = 0;
  for (const VortexCell& c : found.cells) {
    // Full precision: a resumed run continues the tracking from this file.
    std::snprintf(row, sizeof row, "%d,%d,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g\n", c.id, c.sense,
                  c.cx, c.cy, c.nodes, c.area, c.radius, c.circulation, c.rotation, c.peak, c.born, c.age,
                  c.radius_sum);
    text += row;
    ccw += c.sense > 0;
    r_sum += c.radius;
    rot_sum += std::abs(c.rotation);
    age_sum += c.age;
    max_age = std::max(max_age, c.age);
  }
  fs::create_directories(fs::path(dir_) / "fields");
  const std::string path = cells_path(dir_, cycle);
  {
    std::ofstream f(path);
    if (!(f << text)) fail("write", path);
  }
  const auto n = static_cast<double>(found.cells.size());
  const std::size_t ended = tracker_.ended().size() - ended_before;
  // The box at full precision: a resumed run finds the last cycles' fields again with it.
  std::fprintf(vortex_, "%d,%zu,%d,%zu,%.9g,%.9g,%.9g,%.9g,%d,%zu,%d,%.17g,%.17g\n", cycle, found.cells.size(), ccw,
               found.cells.size() - static_cast<std::size_t>(ccw), n > 0 ? r_sum / n : 0.0, n > 0 ? rot_sum / n : 0.0,
               found.omega_rms, n > 0 ? age_sum / n : 0.0, max_age, ended, n_rattlers, box_w, box_h);
  for (std::size_t k = ended_before; k < tracker_.ended().size(); ++k) {
    const VortexLife& l = tracker_.ended()[k];
    std::fprintf(lives_, "%d,%d,%d,%d,%d,%.9g\n", l.id, l.sense, l.born, l.last, l.lifetime(), l.mean_radius);
  }
  flush();
}

void RunVortex::add_meta(std::map<std::string, std::int64_t>& meta) {
  if (!vortex_) return;
  flush();
  meta["vortex.csv.bytes"] = std::ftell(vortex_);
  meta["vortex_lives.csv.bytes"] = std::ftell(lives_);
  meta["persistence.csv.bytes"] = std::ftell(persistence_);
  meta["vortex.next_id"] = tracker_.next_id();
}

nlohmann::json RunVortex::summary() const {
  using nlohmann::json;
  if (!vortex_) return nullptr;
  // All ended lives, also those from before a resume, come from the file.
  std::vector<int> life;
  for (const auto& r : read_rows(dir_ + "/vortex_lives.csv")) life.push_back(static_cast<int>(r[4]));
  const std::size_t n_ended = life.size();
  for (const auto& l : tracker_.open_lives()) life.push_back(l.lifetime());
  std::vector<double> counts;
  for (const auto& r : read_rows(dir_ + "/vortex.csv")) counts.push_back(r[1]);
  double mean_count = 0;
  for (double c : counts) mean_count += c;
  if (!counts.empty()) mean_count /= static_cast<double>(counts.size());
  // Mean correlation per lag over the run's cycles (a NaN, a field without energy, left out).
  struct Mean {
    double sum = 0;
    int n = 0;
    void add(double v) {
      if (std::isfinite(v)) sum += v, ++n;
    }
    json value() const { return n > 0 ? json(sum / n) : json(nullptr); }
  };
  std::map<int, std::array<Mean, 3>> by_lag;  // c_nonaffine, c_nonaffine_all, c_vorticity
  std::map<int, int> rows_at;
  for (const auto& r : read_rows(dir_ + "/persistence.csv")) {
    if (r.size() < 7) continue;
    const int lag = static_cast<int>(r[1]);
    auto& acc = by_lag[lag];
    acc[0].add(r[3]), acc[1].add(r[4]), acc[2].add(r[6]);
    ++rows_at[lag];
  }
  json persistence = json::array();
  for (const auto& [lag, acc] : by_lag)
    persistence.push_back({{"lag", lag}, {"cycles", rows_at[lag]}, {"c_nonaffine", acc[0].value()},
                           {"c_nonaffine_all_disks", acc[1].value()}, {"c_vorticity", acc[2].value()}});
  std::sort(life.begin(), life.end());
  double mean_life = 0;
  for (int l : life) mean_life += l;
  if (!life.empty()) mean_life /= static_cast<double>(life.size());
  return json{{"note", "cells of the per-cycle displacement field with each cycle's rattlers left out "
                       "(ratchet/vortex.h, ratchet/rattlers.h); lifetimes in cycles, open cells counted up to the "
                       "last cycle"},
              {"persistence",
               {{"note", "mean over cycles of the correlation between the fields of cycles N and N - lag "
                         "(persistence.csv; docs/model.md#persistence): c_nonaffine, the rattler-free non-affine "
                         "displacement per disk; c_vorticity, its coarse-grained vorticity per grid node; "
                         "c_nonaffine_all_disks, the same field with rattlers kept in the fit and the sum"},
                {"lags", persistence}}},
              {"mean_cells_per_cycle", mean_count},
              {"cells_tracked", life.size()},
              {"cells_ended", n_ended},
              {"mean_lifetime", mean_life},
              {"median_lifetime", life.empty() ? 0 : life[life.size() / 2]},
              {"max_lifetime", life.empty() ? 0 : life.back()},
              {"files", {"vortex.csv", "vortex_lives.csv", "persistence.csv", "fields/cells_NNNNNN.csv"}}};
}

}  // namespace ratchet
