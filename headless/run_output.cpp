#include "run_output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ratchet/durable_file.h"
#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"
#include "ratchet/vtk.h"
#include "output_units.h"

namespace fs = std::filesystem;

namespace ratchet {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Process CPU time (all threads): on a shared machine it is the figure that
// does not depend on what else runs (a run's cost, cpu-particle-steps/s);
// wall time is what a user waits.
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

[[noreturn]] void io_fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(errno) +
                           " (check that the directory exists and is writable and that the disk is not full)");
}

void write_atomic(const std::string& path, const std::string& text) { write_file_durably(path, text, "file"); }

// An exclusive flock on DIR/.lock, or the one a sweep took for this process
// (RATCHET_LOCK_FD: an inherited descriptor of that same file). Throws
// std::invalid_argument when another process holds it.
int lock_run_dir(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  if (const char* e = std::getenv("RATCHET_LOCK_FD")) {
    char* end = nullptr;
    const long fd = std::strtol(e, &end, 10);
    struct stat held {}, here {};
    if (end != e && *end == '\0' && fd >= 0 && ::fstat(static_cast<int>(fd), &held) == 0 &&
        ::stat(path.c_str(), &here) == 0 && held.st_dev == here.st_dev && held.st_ino == here.st_ino) {
      const int dup = ::fcntl(static_cast<int>(fd), F_DUPFD_CLOEXEC, 0);
      if (dup < 0) io_fail("hold the lock", path);
      return dup;
    }
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) io_fail("create the lock", path);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err != EWOULDBLOCK) {
      errno = err;
      io_fail("lock", path);
    }
    throw std::invalid_argument("'" + dir + "' is being written already: a `ratchet run`, `resume` or sweep (or a "
                                "Simulation still open in this Python process) holds " + path +
                                "; wait for it to end, or stop it (it checkpoints on SIGTERM) and resume the run then");
  }
  return fd;
}

// Fault injection for the crash tests (tests/faults/): RATCHET_TEST_KILL=row:N
// SIGKILLs the process right after cycle N's row reached cycles.csv, before
// its checkpoint; checkpoint:N right after that checkpoint is in place.
void fault_point(const char* where, int cycle) {
  static const char* spec = std::getenv("RATCHET_TEST_KILL");
  if (!spec) return;
  const std::string s = spec, w = where;
  if (s.size() > w.size() + 1 && s.compare(0, w.size(), w) == 0 && s[w.size()] == ':' &&
      std::atoi(s.c_str() + w.size() + 1) == cycle)
    std::raise(SIGKILL);
}

std::int64_t file_size(std::FILE* f) {
  const long p = std::ftell(f);
  return p;
}

// The mean of a field over the regime's window (analysis.window: the second
// half of the cycles, or the steady window found from the data).
template <class F>
double late_mean(const std::vector<CycleRecord>& c, std::size_t first, F f) {
  if (c.empty() || first >= c.size()) return 0.0;
  double s = 0.0;
  for (std::size_t k = first; k < c.size(); ++k) s += f(c[k]);
  return s / static_cast<double>(c.size() - first);
}

int cycles_columns() { return static_cast<int>(run_dir::header_names(run_dir::kCyclesHeader).size()); }

// cycles.csv of a run that an earlier version wrote, with fewer columns
// (a prefix of today's): rewritten with today's header, its first `rows`
// rows (the checkpoint's records) kept and padded with nan, what that
// version did not measure. Through a temporary file, so that a crash leaves
// either layout whole.
void upgrade_cycles_csv(const fs::path& p, const std::vector<std::string>& lines, std::size_t rows, int old_columns) {
  const int now = cycles_columns();
  if (lines.size() < rows + 1)
    throw std::invalid_argument("'" + p.string() + "' holds " + std::to_string(lines.empty() ? 0 : lines.size() - 1) +
                                " cycles, fewer than its checkpoint's " + std::to_string(rows) +
                                ": it was changed or damaged; start the run again");
  std::string pad;
  for (int k = old_columns; k < now; ++k) pad += ",nan";
  std::string text = run_dir::kCyclesHeader;
  for (std::size_t k = 1; k <= rows; ++k) text += lines[k] + pad + "\n";
  write_file_durably(p.string(), text, "cycles.csv");
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot read '" + p.string() + "': " + std::strerror(errno));
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

}  // namespace

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[64];
  if (s < 60) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  return b;
}

RunOutput::RunOutput(RunOutput&& o) noexcept
    : dir_(std::move(o.dir_)), series_(o.series_), cycles_(o.cycles_), lock_fd_(o.lock_fd_), wall_start_(o.wall_start_),
      cpu_start_(o.cpu_start_), vortex_(std::move(o.vortex_)) {
  o.series_ = o.cycles_ = nullptr;
  o.lock_fd_ = -1;
}

RunOutput::~RunOutput() {
  if (series_) std::fclose(series_);
  if (cycles_) std::fclose(cycles_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

RunOutput RunOutput::create(const std::string& dir, const Simulation& sim, bool force) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
  RunOutput o;
  o.lock_fd_ = lock_run_dir(dir);
  for (const char* f : {"checkpoint.bin", "cycles.csv", "series.csv", "summary.json", "vortex.csv", "vortex_lives.csv",
                        "persistence.csv"}) {
    if (!fs::exists(fs::path(dir) / f)) continue;
    if (!force)
      throw std::invalid_argument("'" + dir + "' holds a run already (" + f +
                                  "): continue it with `ratchet resume " + dir +
                                  "`, choose another --out, or pass --force to overwrite it");
    fs::remove(fs::path(dir) / f);
  }
  o.dir_ = dir;
  o.wall_start_ = now_s();
  o.cpu_start_ = cpu_s();
  write_atomic(dir + "/scene.json", scene_to_json(sim.scene()));
  o.series_ = std::fopen((dir + "/series.csv").c_str(), "w");
  if (!o.series_) io_fail("write", dir + "/series.csv");
  o.cycles_ = std::fopen((dir + "/cycles.csv").c_str(), "w");
  if (!o.cycles_) io_fail("write", dir + "/cycles.csv");
  std::fputs(run_dir::kSeriesHeader, o.series_);
  std::fputs(run_dir::kCyclesHeader, o.cycles_);
  o.flush();
  if (sim.scene().output.fields) o.vortex_.create(dir, sim.scene().analysis.persistence_lags);
  return o;
}

RunOutput RunOutput::reopen(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "checkpoint.bin")) {
    if (fs::exists(fs::path(dir) / "scene.json"))
      throw std::invalid_argument("'" + dir + "' has no checkpoint.bin: its run stopped before the first one (during "
                                  "the preparation); start it again with `ratchet run " + dir + "/scene.json --out " +
                                  dir + " --force`");
    throw std::invalid_argument("'" + dir + "' has no checkpoint.bin: it is not a run directory (start one with "
                                "`ratchet run SCENE --out " + dir + "`)");
  }
  RunOutput o;
  o.lock_fd_ = lock_run_dir(dir);
  o.dir_ = dir;
  o.wall_start_ = now_s();
  o.cpu_start_ = cpu_s();
  return o;
}

void RunOutput::truncate_to(const std::map<std::string, std::int64_t>& meta, int persistence_lags,
                            std::size_t records) {
  // Cut the CSV files back to what they held when the checkpoint was taken:
  // rows written after it are recomputed, bit for bit.
  for (const char* name : {"series.csv", "cycles.csv"}) {
    const auto it = meta.find(std::string(name) + ".bytes");
    if (it == meta.end())
      throw std::invalid_argument("checkpoint has no size for " + std::string(name) +
                                  ": it was not written by `ratchet run`; start the run again");
    const fs::path p = fs::path(dir_) / name;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec || size < static_cast<std::uintmax_t>(it->second))
      throw std::invalid_argument("'" + p.string() + "' is shorter than when the checkpoint was written: it was " +
                                  "changed or damaged; start the run again");
  }
  const fs::path cycles = fs::path(dir_) / "cycles.csv";
  const std::vector<std::string> want = run_dir::header_names(run_dir::kCyclesHeader);
  const int now = static_cast<int>(want.size());
  // The columns when the checkpoint was taken (its meta has them since the
  // fabric columns; before, the layout had 32).
  const auto at = meta.find("cycles.csv.columns");
  const int then = at == meta.end() ? 32 : static_cast<int>(at->second);
  std::vector<std::string> lines = read_lines(cycles);
  const std::vector<std::string> names = run_dir::header_names(lines.empty() ? std::string() : lines[0]);
  const bool prefix = !names.empty() && names.size() <= want.size() && std::equal(names.begin(), names.end(), want.begin());
  if (!prefix)
    throw std::invalid_argument("'" + cycles.string() + "' has columns this version does not write (its header is '" +
                                (lines.empty() ? std::string() : lines[0]) +
                                "'): resume it with the version that wrote it, or start the run again");
  const bool upgrade = static_cast<int>(names.size()) < now;
  // Already rewritten with today's header after a checkpoint of the old
  // layout (a crash before the next checkpoint): its byte count is the old
  // layout's, so the checkpoint's rows are kept by count instead.
  const bool rewritten = !upgrade && then < now;
  for (const char* name : {"series.csv", "cycles.csv"}) {
    if (rewritten && std::strcmp(name, "cycles.csv") == 0) {
      upgrade_cycles_csv(cycles, lines, records, now);
      continue;
    }
    const fs::path p = fs::path(dir_) / name;
    std::error_code ec;
    fs::resize_file(p, static_cast<std::uintmax_t>(meta.at(std::string(name) + ".bytes")), ec);
    if (ec) throw std::runtime_error("cannot truncate '" + p.string() + "': " + ec.message());
  }
  if (upgrade) upgrade_cycles_csv(cycles, read_lines(cycles), records, static_cast<int>(names.size()));
  open_appending();
  const auto c = meta.find("vortex.cycle");
  vortex_.reopen(dir_, meta, c == meta.end() ? 0 : static_cast<int>(c->second), persistence_lags);
}

void RunOutput::open_appending() {
  series_ = std::fopen((dir_ + "/series.csv").c_str(), "a");
  if (!series_) io_fail("append to", dir_ + "/series.csv");
  cycles_ = std::fopen((dir_ + "/cycles.csv").c_str(), "a");
  if (!cycles_) io_fail("append to", dir_ + "/cycles.csv");
}

void RunOutput::flush() {
  // ferror too: a write that failed inside an earlier fprintf (its buffer
  // full) is reported here, not lost.
  if (std::fflush(series_) != 0 || std::ferror(series_)) io_fail("write", dir_ + "/series.csv");
  if (std::fflush(cycles_) != 0 || std::ferror(cycles_)) io_fail("write", dir_ + "/cycles.csv");
}

void RunOutput::prepared(const Simulation& sim) { checkpoint(sim); }

void RunOutput::series(const SeriesSample& s) {
  std::fputs(run_dir::series_row(s).c_str(), series_);
}

void RunOutput::cycle(const CycleRecord& c) {
  std::fputs(run_dir::cycles_row(c).c_str(), cycles_);
  flush();
  fault_point("row", c.cycle);
}

void RunOutput::checkpoint(const Simulation& sim) {
  // The rows first, on disk: the checkpoint records their length, and resume
  // cuts the files back to it (never forward).
  sync_stream(series_, dir_ + "/series.csv");
  sync_stream(cycles_, dir_ + "/cycles.csv");
  std::map<std::string, std::int64_t> meta;
  meta["series.csv.bytes"] = file_size(series_);
  meta["cycles.csv.bytes"] = file_size(cycles_);
  meta["cycles.csv.columns"] = cycles_columns();
  if (vortex_.active()) {
    vortex_.add_meta(meta);
    meta["vortex.cycle"] = sim.cycle();
  }
  sim.save_checkpoint(checkpoint_path(), meta);
  fault_point("checkpoint", sim.cycle());
}

void RunOutput::vtk(const Simulation& sim) {
  const fs::path d = fs::path(dir_) / "vtk";
  fs::create_directories(d);
  const Snapshot s = sim.snapshot(true);
  const VtkEncoding enc = sim.scene().output.vtk_ascii ? VtkEncoding::ascii : VtkEncoding::binary;
  std::vector<std::string> names;
  for (const char* kind : {"disks", "contacts", "walls"}) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06d.vtp", kind, sim.cycle());
    names.emplace_back(name);
  }
  write_vtk_disks(s, (d / names[0]).string(), enc);
  write_vtk_contacts(s, (d / names[1]).string(), enc);
  write_vtk_walls(s, (d / names[2]).string(), enc);
  update_vtk_collection((d / "run.pvd").string(), sim.cycle(), s.time, names);
}

void RunOutput::fields(const Simulation& sim) {
  const Scene& sc = sim.scene();
  if (!sc.output.fields && !sc.output.contact_displacements) return;
  const fs::path d = fs::path(dir_) / "fields";
  fs::create_directories(d);
  char name[64];
  if (sc.output.fields) {
    // Displacement of each disk centre over the cycle just finished, at its
    // end position (the uniform box deformation is not removed here: it is
    // a view's choice; eps1 and eps2 in cycles.csv give it), and whether the
    // disk was a rattler of the cycle (ratchet/rattlers.h).
    const Snapshot s = sim.snapshot(false);
    std::string text = "i,x,y,r,dx,dy,rattler\n";
    char row[256];
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      std::snprintf(row, sizeof row, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", i, s.x[i], s.y[i], s.r[i],
                    s.dx.empty() ? 0.0 : s.dx[i], s.dy.empty() ? 0.0 : s.dy[i],
                    s.rattler.empty() ? 0 : static_cast<int>(s.rattler[i]));
      text += row;
    }
    std::snprintf(name, sizeof name, "displacement_%06d.csv", sim.cycle());
    write_atomic((d / name).string(), text);
    vortex_.cycle(sim);
  }
  if (sc.output.contact_displacements) {
    // The paper's contact picture: per contact alive at both ends of the
    // cycle, the displacements s_i, s_j of the two embedded material points
    // relative to the contact point's own motion.
    std::string text = "i,j,cx,cy,six,siy,sjx,sjy\n";
    char row[320];
    for (const auto& c : sim.contact_displacements()) {
      std::snprintf(row, sizeof row, "%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", c.i, c.j, c.cx, c.cy, c.six,
                    c.siy, c.sjx, c.sjy);
      text += row;
    }
    std::snprintf(name, sizeof name, "contacts_%06d.csv", sim.cycle());
    write_atomic((d / name).string(), text);
  }
}

void RunOutput::summary(const Simulation& sim, double steps_per_s, const std::string& status) {
  using nlohmann::json;
  const Regime r = sim.regime();
  const auto& c = sim.cycles();
  json j;
  j["version"] = RATCHET_VERSION;
  j["status"] = status;
  j["scene"] = json::parse(scene_to_json(sim.scene()));
  j["sign_convention"] =
      "compression positive: eps_i = (L_i0 - L_i)/L_i0, gamma = eps2 - eps1 (grows under the vertical load); "
      "stresses compressive positive; q and delta_sigma in units of P0; M_R in units of P0";
  j["integrator"] = to_string(sim.scene().integration.integrator);
  j["tangential"] = to_string(sim.scene().contact.tangential);
  j["cycles"] = sim.cycle();
  j["regime"] = {{"name", r.name}, {"rate", r.rate}, {"rate_error", r.rate_error}, {"gamma_r", r.gamma_r},
                 {"reason", r.reason}, {"rule", "docs/model.md#regime"}};
  j["window"] = {{"rule", to_string(sim.scene().analysis.window)}, {"first_cycle", r.window_first},
                 {"last_cycle", r.window_last}, {"steady", r.window_steady}, {"note", r.window_note},
                 {"definition", "docs/model.md#steady-window"}};
  // Index of the window's first record (cycles are numbered from 1, contiguous).
  const std::size_t first = c.empty() || r.window_first < c.front().cycle
                                ? 0
                                : static_cast<std::size_t>(r.window_first - c.front().cycle);
  j["fitted_strain_rate"] = r.rate;
  // A branch (resume --branch): where it came from, at which cycle, and what it changed.
  if (fs::exists(fs::path(dir_) / "branch.json")) {
    std::ifstream b(fs::path(dir_) / "branch.json");
    j["branch"] = json::parse(b, nullptr, /*allow_exceptions=*/false);
  }
  j["late_means"] = {
      {"note", "means over the cycles of \"window\""},
      {"m_r", late_mean(c, first, [](const CycleRecord& x) { return x.m_r; })},
      {"zeta", late_mean(c, first, [](const CycleRecord& x) { return x.zeta; })},
      {"b_l", late_mean(c, first, [](const CycleRecord& x) { return x.b_l; })},
      {"b_u", late_mean(c, first, [](const CycleRecord& x) { return x.b_u; })},
      {"a_h", late_mean(c, first, [](const CycleRecord& x) { return x.a_h; })},
      {"sliding_mean", late_mean(c, first, [](const CycleRecord& x) { return x.sliding_mean; })},
      {"phi", late_mean(c, first, [](const CycleRecord& x) { return x.phi; })},
      {"z", late_mean(c, first, [](const CycleRecord& x) { return x.z; })},
      {"energy_imbalance_over_dissipation",
       late_mean(c, first, [](const CycleRecord& x) {
         const double dis = x.friction + x.viscous;
         return dis > 0 ? x.imbalance / dis : 0.0;
       })}};
  j["m_r"] = j["late_means"]["m_r"];
  j["zeta"] = j["late_means"]["zeta"];
  j["b_l"] = j["late_means"]["b_l"];
  j["b_u"] = j["late_means"]["b_u"];
  const TimeScales& ts = sim.scales();
  j["time"] = {{"t_s", ts.t_s}, {"dt", ts.dt}, {"dt_bound", ts.dt_bound}, {"dt_over_bound", ts.dt / ts.dt_bound},
               {"steps_per_cycle", ts.steps_per_cycle}, {"omega_max", ts.omega_max}};
  const double wall = now_s() - wall_start_;
  j["steps"] = sim.total_steps();
  j["contact_rebuilds"] = sim.contact_rebuilds();
  j["wall_clock_s"] = wall;
  j["cpu_s"] = cpu_s() - cpu_start_;
  j["steps_per_s"] = steps_per_s;
  j["particle_steps_per_s"] = steps_per_s * sim.scene().particles.count;
  j["threads"] = sim.threads();
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim.state_hash()));
  j["state_hash"] = hash;
  const PackingState& ps = sim.prepared_state();
  j["preparation"] = {
      {"note", "the packing when cyclic loading began (docs/model.md#preparation); z_nr: the coordination "
               "without its rattlers"},
      {"mu", sim.scene().prep.mu >= 0 ? sim.scene().prep.mu : sim.scene().contact.mu},
      {"start", to_string(sim.scene().prep.start)},
      {"phi", ps.phi}, {"phi_net", ps.phi_net}, {"z", ps.z}, {"z_nr", ps.z_nr}, {"rattler_fraction", ps.rattler_fraction},
      {"rattlers", ps.rattlers}, {"overlap_mean", ps.overlap_mean}};
  j["late_means"]["rattlers"] = late_mean(c, first, [](const CycleRecord& x) { return x.rattlers; });
  j["late_means"]["z_nr"] = late_mean(c, first, [](const CycleRecord& x) { return x.z_nr; });
  j["units"] = output_units();
  j["files"] = {"scene.json", "series.csv", "cycles.csv", "checkpoint.bin"};
  if (vortex_.active()) {
    j["vortex"] = vortex_.summary();
    for (const char* f : {"vortex.csv", "vortex_lives.csv"}) j["files"].push_back(f);
  }
  if (const fs::path pvd = fs::path(dir_) / "vtk" / "run.pvd"; fs::exists(pvd)) {
    j["files"].push_back("vtk/run.pvd");
    for (const auto& f : vtk_collection_files(pvd.string())) j["files"].push_back("vtk/" + f);
  }
  // Only what is there: a run that failed in preparation has no checkpoint.
  json present = json::array();
  for (const auto& f : j["files"])
    if (fs::exists(fs::path(dir_) / f.get<std::string>())) present.push_back(f);
  j["files"] = present;
  write_atomic(dir_ + "/summary.json", j.dump(2) + "\n");
}

int run_bench(const Scene& scene, int steps, int repeats, int warmup) {
  Simulation sim(scene);
  sim.skip_preparation();
  // Untimed: caches and the contact list warm, and a packing made elsewhere
  // (e.g. LAMMPS's, jammed far above our P0) relaxes before it is timed.
  const std::int64_t builds_w = sim.contact_rebuilds();
  const double tw = now_s();
  for (int k = 0; k < warmup; ++k) sim.step();
  std::printf("ratchet N=%d warmup steps=%d rebuilds=%lld wall=%.2fs\n", scene.particles.count, warmup,
              static_cast<long long>(sim.contact_rebuilds() - builds_w), now_s() - tw);
  std::vector<double> rates, cpu_rates;
  for (int rep = 0; rep < repeats; ++rep) {
    const std::int64_t builds0 = sim.contact_rebuilds();
    sim.reset_team_times();
    const double t0 = now_s(), c0 = cpu_s();
    for (int k = 0; k < steps; ++k) sim.step();
    const double dt = now_s() - t0, dc = cpu_s() - c0;
    rates.push_back(steps / dt);
    cpu_rates.push_back(steps / dc);
    // Rebuilds tell a settled packing (few) from one still rearranging (many).
    std::printf("ratchet N=%d integrator=%s threads=%d repeat=%d steps/s=%.1f particle-steps/s=%.4g "
                "cpu-particle-steps/s=%.4g rebuilds=%lld\n",
                scene.particles.count, to_string(scene.integration.integrator), sim.threads(), rep + 1, steps / dt,
                steps / dt * scene.particles.count, steps / dc * scene.particles.count,
                static_cast<long long>(sim.contact_rebuilds() - builds0));
    // Where a threaded step's time went: the members' work against the
    // step's time in the team (the rest is waiting), and the shares' cut.
    const Simulation::TeamTimes tt = sim.team_times();
    if (tt.steps > 0 && tt.step > 0.0) {
      // The phases of a step, per member, in ticks per step (the TSC: about
      // cycles): comparable between a one- and a two-thread run.
      std::string ph;
      char b[96];
      for (std::size_t t = 0; t < tt.phases_per_step.size(); ++t) {
        std::snprintf(b, sizeof b, " member%zu=%.0f/%.0f/%.0f", t, tt.phases_per_step[t][0], tt.phases_per_step[t][1],
                      tt.phases_per_step[t][2]);
        ph += b;
      }
      std::printf("ratchet phases repeat=%d timed-steps=%lld ticks/step predictor/forces/corrector:%s step=%.0f\n",
                  rep + 1, static_cast<long long>(tt.steps), ph.c_str(), tt.step);
    }
    if (tt.steps > 0 && tt.step > 0.0 && !tt.shares.empty()) {
      double work = 0.0;
      std::string members, shares;
      char buf[64];
      for (std::size_t t = 0; t < tt.work_per_step.size(); ++t) {
        work += tt.work_per_step[t];
        std::snprintf(buf, sizeof buf, "%s%.3f", t ? "/" : "", tt.work_per_step[t] / tt.step);
        members += buf;
      }
      for (std::size_t t = 0; t < tt.shares.size(); ++t) {
        std::snprintf(buf, sizeof buf, "%s%.3f", t ? "/" : "", tt.shares[t]);
        shares += buf;
      }
      std::printf("ratchet team repeat=%d timed-steps=%lld work/step-time=%s idle=%.1f%% pair-shares=%s\n", rep + 1,
                  static_cast<long long>(tt.steps), members.c_str(),
                  100.0 * (1.0 - work / (static_cast<double>(tt.work_per_step.size()) * tt.step)), shares.c_str());
    }
  }
  long long touching = 0;  // contacts at the end: per-contact costs from the rates
  for (int z : sim.snapshot(false).z) touching += z;
  // The list's candidates (pairs within the skin, and wall contacts) against
  // the touching ones: the pair loop's work per contact.
  std::printf("ratchet N=%d contacts=%lld (z = %.3f) list=%zu\n", scene.particles.count, touching / 2,
              static_cast<double>(touching) / scene.particles.count, sim.contact_history_size());
  std::sort(rates.begin(), rates.end());
  std::sort(cpu_rates.begin(), cpu_rates.end());
  const double med = rates[rates.size() / 2], cmed = cpu_rates[cpu_rates.size() / 2];
  std::printf("MEDIAN ratchet N=%d integrator=%s threads=%d steps/s=%.1f particle-steps/s=%.4g "
              "cpu-particle-steps/s=%.4g warmup=%d\n",
              scene.particles.count, to_string(scene.integration.integrator), sim.threads(), med,
              med * scene.particles.count, cmed * scene.particles.count, warmup);
  return 0;
}

}  // namespace ratchet
