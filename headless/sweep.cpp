#include "sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_args.h"
#include "ratchet/assets.h"
#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"
#include "exit_codes.h"
#include "run_output.h"

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace ratchet {
namespace {

std::atomic<bool> g_stop{false};
void on_stop(int) { g_stop = true; }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp" + std::to_string(::getpid());  // concurrent array tasks
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!(f << text) || !f.flush())
      throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  }
  fs::rename(tmp, p);
}

std::string run_name(int index) {
  char b[32];
  std::snprintf(b, sizeof b, "runs/%04d", index);
  return b;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the ratchet executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace

Sweep expand_sweep(const std::string& text, const std::string& origin, const std::string& base_dir,
                   const std::string& assets_dir) {
  ojson j;
  try {
    j = ojson::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const std::exception& e) {
    throw SceneError(origin + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw SceneError(origin + ": a sweep file is a JSON object (see docs/sweeps.md)");
  for (const auto& [k, v] : j.items())
    if (k != "name" && k != "description" && k != "base" && k != "set" && k != "grid" && k != "list" &&
        k != "samples")
      throw SceneError(origin + ": unknown key '" + k +
                       "': a sweep has name, description, base, set, grid, list and samples (docs/sweeps.md)");
  // "fresh": every run prepares its own sample, at its own conditions (P0,
  // mu, k_t/k_n, prep.mu ...) and seed, instead of starting from a packing
  // file made once at other conditions (docs/sweeps.md#fresh-samples).
  bool fresh = false;
  if (j.contains("samples")) {
    const ojson& v = j["samples"];
    if (!v.is_string() || (v.get<std::string>() != "fresh" && v.get<std::string>() != "given"))
      throw SceneError(origin + ": 'samples' = " + v.dump() +
                       " is not allowed: must be \"fresh\" (each run prepares its own sample) or \"given\" "
                       "(the scenes' own particles.packing; the default)");
    fresh = v.get<std::string>() == "fresh";
  }
  Sweep sw;
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw SceneError(origin + ": 'name' must be a string");
    sw.name = j["name"].get<std::string>();
  }
  Scene base;
  if (j.contains("base")) {
    const ojson& b = j["base"];
    if (b.is_string()) {
      std::string arg = b.get<std::string>();
      if (!fs::exists(arg) && fs::exists(fs::path(base_dir) / arg)) arg = (fs::path(base_dir) / arg).string();
      base = load_scene(find_scene(arg, assets_dir));
    } else if (b.is_object()) {
      base = parse_scene(b.dump(), origin + ": base");
      const fs::path pk = base.particles.packing;
      if (!pk.empty() && pk.is_relative())
        base.particles.packing = fs::absolute(fs::path(base_dir) / pk).lexically_normal().string();
    } else {
      throw SceneError(origin + ": 'base' must be a scene name, a scene file or a scene object");
    }
  }
  // A relative packing in a sweep file is relative to the sweep file (as in a
  // scene file); made absolute, as load_scene does, also in DIR/sweep.json.
  auto resolve = [&](const std::string& key, const ojson& v) -> ojson {
    if (key == "particles.packing" && v.is_string() && !v.get<std::string>().empty() &&
        fs::path(v.get<std::string>()).is_relative())
      return fs::absolute(fs::path(base_dir) / v.get<std::string>()).lexically_normal().string();
    return v;
  };
  auto apply = [&](Scene& s, const std::string& key, const ojson& v, const std::string& where) {
    if (v.is_array() || v.is_object() || v.is_null())
      throw SceneError(origin + ": " + where + ": the value of '" + key + "' must be a number, boolean or string");
    const ojson value = resolve(key, v);
    try {
      apply_override(s, key + "=" + value.dump());
    } catch (const SceneError& e) {
      throw SceneError(origin + ": " + where + ": " + e.what());
    }
  };
  ojson set = j.value("set", ojson::object());
  if (!set.is_object()) throw SceneError(origin + ": 'set' must be an object of \"section.key\": value");
  for (const auto& [k, v] : set.items()) apply(base, k, v, "set");

  ojson list = j.value("list", ojson::array({ojson::object()}));
  if (!list.is_array() || list.empty())
    throw SceneError(origin + ": 'list' must be a non-empty array of objects {\"section.key\": value, ...}");
  ojson grid = j.value("grid", ojson::object());
  if (!grid.is_object()) throw SceneError(origin + ": 'grid' must be an object of \"section.key\": [values]");
  std::vector<std::string> gkeys;
  std::vector<std::vector<ojson>> gvals;
  for (const auto& [k, v] : grid.items()) {
    if (!v.is_array() || v.empty())
      throw SceneError(origin + ": grid: '" + k + "' needs a non-empty array of values, e.g. [0.1, 0.2]");
    // An axis of objects is a bundle: each value sets several keys together
    // (a seed with its packing); the axis name is only a label.
    const bool bundle = v[0].is_object();
    for (const auto& x : v)
      if (x.is_object() != bundle)
        throw SceneError(origin + ": grid: '" + k + "' mixes objects and plain values: use one or the other");
    gkeys.push_back(k);
    gvals.emplace_back(v.begin(), v.end());
  }
  for (const auto& entry : list) {
    if (!entry.is_object()) throw SceneError(origin + ": list: every entry must be an object");
    for (const auto& [k, v] : entry.items())
      if (std::find(sw.keys.begin(), sw.keys.end(), k) == sw.keys.end()) sw.keys.push_back(k);
  }
  const std::size_t list_keys = sw.keys.size();
  for (std::size_t q = 0; q < gkeys.size(); ++q) {
    std::vector<std::string> ks;
    if (gvals[q][0].is_object()) {
      for (const auto& x : gvals[q])
        for (const auto& [k, v] : x.items())
          if (std::find(ks.begin(), ks.end(), k) == ks.end()) ks.push_back(k);
    } else {
      ks.push_back(gkeys[q]);
    }
    for (const auto& k : ks) {
      if (std::find(sw.keys.begin(), sw.keys.begin() + static_cast<std::ptrdiff_t>(list_keys), k) !=
          sw.keys.begin() + static_cast<std::ptrdiff_t>(list_keys))
        throw SceneError(origin + ": '" + k + "' is in both list and grid: give it in one of them");
      if (std::find(sw.keys.begin(), sw.keys.end(), k) != sw.keys.end())
        throw SceneError(origin + ": '" + k + "' is set by two grid axes: give it in one of them");
      sw.keys.push_back(k);
    }
  }
  std::size_t points = 1;
  for (const auto& v : gvals) points *= v.size();
  if (points * list.size() > 100000) throw SceneError(origin + ": more than 100000 runs: split the sweep");
  for (std::size_t li = 0; li < list.size(); ++li) {
    for (std::size_t g = 0; g < points; ++g) {
      SweepRun r;
      r.index = static_cast<int>(sw.runs.size());
      r.name = run_name(r.index);
      r.scene = base;
      r.params = ojson::object();
      const std::string where = "run " + std::to_string(r.index);
      for (const auto& [k, v] : list[li].items()) {
        apply(r.scene, k, v, where);
        r.params[k] = v;
      }
      // First grid key varies slowest.
      std::size_t rest = g;
      std::vector<std::size_t> idx(gkeys.size());
      for (std::size_t q = gkeys.size(); q-- > 0;) {
        idx[q] = rest % gvals[q].size();
        rest /= gvals[q].size();
      }
      for (std::size_t q = 0; q < gkeys.size(); ++q) {
        const ojson& v = gvals[q][idx[q]];
        if (v.is_object()) {
          for (const auto& [k, x] : v.items()) {
            apply(r.scene, k, x, where);
            r.params[k] = x;
          }
        } else {
          apply(r.scene, gkeys[q], v, where);
          r.params[gkeys[q]] = v;
        }
      }
      if (fresh) {
        if (r.params.contains("particles.packing") || set.contains("particles.packing"))
          throw SceneError(origin + ": " + where + ": 'samples' is \"fresh\" but particles.packing is set: drop "
                           "one of them");
        r.scene.particles.packing.clear();
        r.scene.prep.start = PrepStart::compress;
      }
      char nm[32];
      std::snprintf(nm, sizeof nm, "_%04d", r.index);
      r.scene.name = sw.name + nm;
      validate(r.scene);
      sw.runs.push_back(std::move(r));
    }
  }
  sw.expanded = ojson::object();
  sw.expanded["name"] = sw.name;
  if (j.contains("description")) sw.expanded["description"] = j["description"];
  sw.expanded["base"] = ojson::parse(scene_to_json(base));
  for (auto& entry : list)
    for (auto& [k, v] : entry.items()) v = resolve(k, v);
  for (auto& [k, vals] : grid.items())
    for (auto& v : vals) {
      if (v.is_object())
        for (auto& [ik, iv] : v.items()) iv = resolve(ik, iv);
      else
        v = resolve(k, v);
    }
  sw.expanded["list"] = list;
  sw.expanded["grid"] = grid;
  if (fresh) sw.expanded["samples"] = "fresh";
  return sw;
}

namespace {

enum class RunState { todo, resume, done, failed };

struct RunStatus {
  RunState state = RunState::todo;
  std::string detail;
};

RunStatus run_status(const fs::path& dir, const Scene& scene) {
  RunStatus s;
  if (fs::exists(dir / run_dir::kSummary)) {
    try {
      const run_dir::Summary sum = run_dir::read_summary(dir.string());
      if (sum.status == "finished" && sum.cycles.value_or(-1) >= scene.loading.cycles) {
        s.state = RunState::done;
        return s;
      }
      if (sum.status.rfind("failed", 0) == 0) {
        s.state = RunState::failed;
        s.detail = sum.status;
        return s;
      }
    } catch (const std::exception&) {  // a damaged summary: the checkpoint decides
    }
  }
  if (fs::exists(dir / run_dir::kCheckpoint)) s.state = RunState::resume;
  return s;
}

// A sweep directory laid out before integration.disk_order existed: its run
// files lack the key, and its runs were made in input order, the only one
// then (their checkpoints, format 1, resume in it). Such a sweep continues as
// it began: every run in input order, as the build that started it would
// have made them, and the run files (read by the runs started from them)
// now say so. A run file that differs in anything else is left alone, and
// lay_out refuses the directory as another sweep.
void keep_input_order_of_old_sweep(Sweep& sw, const fs::path& out) {
  if (!fs::exists(out / "sweep.json")) return;
  auto lacks_key = [](const fs::path& rj) {
    try {
      const auto j = nlohmann::json::parse(slurp(rj));
      return j.contains("integration") && j["integration"].is_object() && !j["integration"].contains("disk_order");
    } catch (const std::exception&) {
      return false;  // unreadable: lay_out's comparison refuses it
    }
  };
  bool old = false;
  for (const auto& r : sw.runs) {
    const fs::path rj = out / (r.name + ".json");
    if (fs::exists(rj) && lacks_key(rj)) old = true;
  }
  if (!old) return;
  for (auto& r : sw.runs) r.scene.integration.disk_order = DiskOrder::input;
  if (sw.expanded.contains("base") && sw.expanded["base"].contains("integration"))
    sw.expanded["base"]["integration"]["disk_order"] = to_string(DiskOrder::input);
  for (const auto& r : sw.runs) {
    const fs::path rj = out / (r.name + ".json");
    if (!fs::exists(rj) || !lacks_key(rj)) continue;
    Scene as_read = r.scene;  // how the key-less file reads now: the default order
    as_read.integration.disk_order = DiskOrder::spatial;
    try {
      if (scene_to_json(parse_scene(slurp(rj), rj.string())) == scene_to_json(as_read))
        write_file(rj, scene_to_json(r.scene));
    } catch (const std::exception&) {  // not a scene: lay_out's comparison refuses it
    }
  }
}

bool same_scene(const fs::path& rj, const Scene& scene) {
  try {
    return scene_to_json(parse_scene(slurp(rj), rj.string())) == scene_to_json(scene);
  } catch (const std::exception&) {
    return false;
  }
}

// The sweep directory's fixed files: DIR/sweep.json (the expanded sweep) and
// DIR/runs/NNNN.json (each run's complete scene). An existing directory must
// hold the same sweep.
void lay_out(const Sweep& sw, const fs::path& out) {
  fs::create_directories(out / "runs");
  const std::string expanded = sw.expanded.dump(2) + "\n";
  const fs::path sj = out / "sweep.json";
  if (fs::exists(sj)) {
    for (const auto& r : sw.runs) {
      const fs::path rj = out / (r.name + ".json");
      // Compared as scenes: a run file written before a key with a default
      // existed reads as that default and is the same run.
      if (fs::exists(rj) && !same_scene(rj, r.scene))
        throw std::invalid_argument("'" + out.string() + "' holds a different sweep (the scene of " + r.name +
                                    " differs from this sweep file's): choose another --out, or remove it");
    }
  }
  if (!fs::exists(sj) || slurp(sj) != expanded) write_file(sj, expanded);
  for (const auto& r : sw.runs) {
    const fs::path rj = out / (r.name + ".json");
    if (!fs::exists(rj)) write_file(rj, scene_to_json(r.scene));
  }
}

// Locks a run directory against a second sweep (or an orphaned child still
// writing). The descriptor is inherited by the child and so held until the
// run process exits.
int try_lock(const fs::path& dir) {
  fs::create_directories(dir);
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0) throw std::runtime_error("cannot open '" + (dir / ".lock").string() + "': " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log, int lock_fd) {
  // The run finds the lock it inherits by this name rather than locking its
  // directory a second time (RunOutput). Built before the fork: the child
  // only execs.
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "RATCHET_LOCK_FD=", 16) != 0) env.emplace_back(*e);
  env.push_back("RATCHET_LOCK_FD=" + std::to_string(lock_fd));
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A killed sweep must not leave runs writing on: they get SIGTERM,
    // checkpoint and stop, and the next sweep resumes them.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(130);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    // lock_fd stays open across exec: the lock lives as long as the run.
    ::execve(argv[0], argv.data(), envp.data());
    std::fprintf(stderr, "cannot execute %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

// The per-run summary fields merged into the table.
const char* const kColumns[] = {"cycles", "regime", "rate", "rate_error", "gamma_r", "m_r", "zeta", "b_l", "b_u",
                                "a_h", "sliding_mean", "phi", "z", "z_nr", "rattlers", "prep_phi", "prep_z",
                                "prep_z_nr", "prep_rattler_fraction", "vortex_mean_cells", "vortex_mean_lifetime",
                                "vortex_max_lifetime", "c_nonaffine_lag1", "c_vorticity_lag1", "window_first",
                                "window_steady", "wall_clock_s", "cpu_s"};

// A number of the table: null for NaN (a NaN in the summary, or a value it lacks).
ojson table_number(double v) { return std::isnan(v) ? ojson(nullptr) : ojson(v); }

// A run's columns of the table from its summary.json.
void add_summary(ojson& row, const run_dir::Summary& s) {
  row["cycles"] = s.cycles.value_or(0);
  row["regime"] = s.regime;
  row["rate"] = table_number(s.rate);
  row["rate_error"] = table_number(s.rate_error);
  row["gamma_r"] = table_number(s.gamma_r);
  for (const char* k : {"m_r", "zeta", "b_l", "b_u", "a_h", "sliding_mean", "phi", "z", "z_nr", "rattlers"}) {
    const auto it = s.late_means.find(k);
    row[k] = table_number(it == s.late_means.end() ? 0.0 : it->second);
  }
  if (s.preparation) {
    row["prep_phi"] = table_number(s.preparation->phi);
    row["prep_z"] = table_number(s.preparation->z);
    row["prep_z_nr"] = table_number(s.preparation->z_nr);
    row["prep_rattler_fraction"] = table_number(s.preparation->rattler_fraction);
  }
  if (s.vortex) {
    row["vortex_mean_cells"] = table_number(s.vortex->mean_cells_per_cycle);
    row["vortex_mean_lifetime"] = table_number(s.vortex->mean_lifetime);
    row["vortex_max_lifetime"] = s.vortex->max_lifetime;
    row["c_nonaffine_lag1"] = table_number(s.vortex->c_nonaffine_lag1);
    row["c_vorticity_lag1"] = table_number(s.vortex->c_vorticity_lag1);
  }
  if (s.window) {
    row["window_first"] = s.window->first_cycle;
    row["window_steady"] = s.window->steady;
  }
  row["wall_clock_s"] = table_number(s.wall_clock_s);
  row["cpu_s"] = table_number(s.cpu_s);
}

std::string csv_value(const ojson& v) {
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }
    return s;
  }
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v.get<double>());
    return b;
  }
  return v.dump();
}

int write_table(const Sweep& sw, const fs::path& out, bool quiet) {
  ojson rows = ojson::array();
  int finished = 0;
  for (const auto& r : sw.runs) {
    ojson row;
    row["run"] = r.index;
    row["dir"] = r.name;
    for (const auto& k : sw.keys) row[k] = r.params.contains(k) ? r.params[k] : ojson(nullptr);
    row["n_disks"] = r.scene.particles.count;
    row["tangential"] = to_string(r.scene.contact.tangential);
    row["seed"] = r.scene.particles.seed;
    const fs::path dir = out / r.name;
    const RunStatus st = run_status(dir, r.scene);
    row["status"] = st.state == RunState::done     ? "finished"
                    : st.state == RunState::failed ? "failed"
                    : st.state == RunState::resume ? "unfinished"
                                                   : "not run";
    for (const char* c : kColumns) row[c] = nullptr;
    if (fs::exists(dir / run_dir::kSummary)) {
      try {
        add_summary(row, run_dir::read_summary(dir.string()));
      } catch (const std::exception& e) {
        row["status"] = std::string("unreadable summary: ") + e.what();
      }
    }
    finished += st.state == RunState::done;
    rows.push_back(row);
  }
  ojson table;
  table["sweep"] = sw.name;
  table["keys"] = sw.keys;
  table["note"] = "one row per run; rate = fitted d gamma_P/dN over the run's window, cycles window_first.. "
                  "(summary.json regime.rate and window), m_r .. z = means over it; compression-positive strains (docs/model.md)";
  table["runs"] = rows;
  write_file(out / "table.json", table.dump(2) + "\n");
  std::string csv;
  std::vector<std::string> cols = {"run", "dir"};
  for (const auto& k : sw.keys) cols.push_back(k);
  for (const char* c : {"n_disks", "tangential", "seed", "status"}) cols.emplace_back(c);
  for (const char* c : kColumns) cols.emplace_back(c);
  for (std::size_t k = 0; k < cols.size(); ++k) csv += (k ? "," : "") + cols[k];
  csv += "\n";
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k) csv += ',';
      csv += csv_value(row[cols[k]]);
    }
    csv += "\n";
  }
  write_file(out / "table.csv", csv);
  if (!quiet)
    std::fprintf(stderr, "table: %s/table.csv (%d of %zu runs finished)\n", out.c_str(), finished, sw.runs.size());
  return finished == static_cast<int>(sw.runs.size()) ? 0 : 3;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int emit_slurm(const Sweep& sw, const fs::path& out, const SweepOptions& o) {
  const fs::path sd = out / "slurm";
  fs::create_directories(sd);
  const std::string exe = self_exe();
  const fs::path absout = fs::absolute(out);
  int cpus = 1;
  for (const auto& r : sw.runs) cpus = std::max(cpus, r.scene.integration.threads);
  std::string extra;
  for (const auto& x : o.slurm_options) extra += "#SBATCH " + x + "\n";
  const std::string sweep_json = shell_quote((absout / "sweep.json").string());
  const std::string q_out = shell_quote(absout.string()), q_exe = shell_quote(exe);
  std::string arr = "#!/bin/sh\n# Generated by `ratchet sweep --emit slurm`: one array task per run of sweep '" +
                    sw.name + "'.\n# A task skips a finished run and resumes an unfinished one from its checkpoint,"
                    " so resubmitting is safe.\n";
  arr += "#SBATCH --job-name=ratchet-" + sw.name + "\n";
  arr += "#SBATCH --array=0-" + std::to_string(sw.runs.size() - 1) + "\n";
  arr += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  arr += "#SBATCH --output=" + (absout / "slurm" / "task_%a.out").string() + "\n";
  arr += extra;
  arr += "exec " + q_exe + " sweep " + sweep_json + " --out " + q_out + " --task \"$SLURM_ARRAY_TASK_ID\" --quiet\n";
  std::string col = "#!/bin/sh\n# Generated by `ratchet sweep --emit slurm`: merges the runs' summaries.\n";
  col += "#SBATCH --job-name=ratchet-" + sw.name + "-collect\n#SBATCH --ntasks=1\n";
  col += "#SBATCH --output=" + (absout / "slurm" / "collect.out").string() + "\n" + extra;
  col += "exec " + q_exe + " sweep " + sweep_json + " --out " + q_out + " --collect\n";
  std::string sub = "#!/bin/sh\n# Submits the array, then the collect step once every task has ended.\nset -e\n";
  sub += "jid=$(sbatch --parsable " + shell_quote((absout / "slurm" / "array.sbatch").string()) + ")\n";
  sub += "sbatch --dependency=afterany:\"${jid%%;*}\" " + shell_quote((absout / "slurm" / "collect.sbatch").string()) +
         "\necho \"submitted array job $jid; the table appears in " + absout.string() + "/table.csv\"\n";
  write_file(sd / "array.sbatch", arr);
  write_file(sd / "collect.sbatch", col);
  write_file(sd / "submit.sh", sub);
  fs::permissions(sd / "submit.sh", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  std::fprintf(stderr, "%zu runs: %s/slurm/array.sbatch (job array), collect.sbatch, submit.sh\n"
               "submit with: %s/slurm/submit.sh   (or: sbatch --wait array.sbatch, then ratchet sweep %s --out %s "
               "--collect)\n", sw.runs.size(), absout.c_str(), absout.c_str(), (absout / "sweep.json").c_str(),
               absout.c_str());
  return 0;
}

struct Running {
  int index;
  pid_t pid;
  std::chrono::steady_clock::time_point start;
  bool resumed;
};

int execute(const Sweep& sw, const fs::path& out, const SweepOptions& o, const std::vector<int>& which) {
  // The runs execute this very binary, even when the file was rebuilt or
  // removed while the sweep runs (a sweep never mixes two builds).
  const std::string exe = "/proc/self/exe";
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  std::deque<int> queue;
  int done = 0, failed = 0, skipped = 0;
  for (int i : which) {
    const RunStatus st = run_status(out / sw.runs[i].name, sw.runs[i].scene);
    if (st.state == RunState::done) ++done, ++skipped;
    else if (st.state == RunState::failed) {
      ++failed;
      if (!o.quiet)
        std::fprintf(stderr, "%s failed before (%s): not retried; remove %s to run it again\n",
                     sw.runs[i].name.c_str(), st.detail.c_str(), (out / sw.runs[i].name).c_str());
    } else queue.push_back(i);
  }
  if (!o.quiet)
    std::fprintf(stderr, "sweep %s: %zu runs, %d finished already, %d failed before, %zu to do, %d at a time\n",
                 sw.name.c_str(), which.size(), skipped, failed, queue.size(), o.jobs);
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::vector<Running> running;
  std::vector<double> durations;
  double cpu = 0;  // user + system seconds of the runs this sweep waited for
  bool forwarded = false;
  const auto t_begin = std::chrono::steady_clock::now();
  auto last_print = t_begin - std::chrono::hours(1);
  std::deque<int> busy;  // locked by someone else: retried later
  auto progress = [&](bool force) {
    if (o.quiet) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_print < std::chrono::milliseconds(tty ? 500 : 30000)) return;
    last_print = now;
    const std::size_t left = queue.size() + busy.size();
    double eta = -1;
    if (!durations.empty()) {
      double mean = 0;
      for (double d : durations) mean += d;
      mean /= static_cast<double>(durations.size());
      double rem = static_cast<double>(left) * mean;
      for (const auto& r : running) rem += std::max(0.0, mean - std::chrono::duration<double>(now - r.start).count());
      eta = rem / std::max(1, o.jobs);
    }
    std::fprintf(stderr, tty ? "\r\033[Ksweep: %d done, %zu running, %zu left, %d failed  ETA %s"
                             : "sweep: %d done, %zu running, %zu left, %d failed  ETA %s\n",
                 done, running.size(), left, failed, eta < 0 ? "?" : format_duration(eta).c_str());
  };
  while (!queue.empty() || !running.empty() || !busy.empty()) {
    if (g_stop && !forwarded) {
      for (const auto& r : running) ::kill(r.pid, SIGTERM);
      forwarded = true;
      queue.clear();
      busy.clear();
      if (!o.quiet) std::fprintf(stderr, "\nstopping: %zu running run(s) checkpoint and stop\n", running.size());
    }
    while (!g_stop && static_cast<int>(running.size()) < o.jobs && !queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      const SweepRun& r = sw.runs[i];
      const fs::path dir = out / r.name;
      const int lock = try_lock(dir);
      if (lock < 0) {
        busy.push_back(i);
        continue;
      }
      const RunStatus st = run_status(dir, r.scene);  // again, under the lock
      if (st.state == RunState::done || st.state == RunState::failed) {
        ::close(lock);
        (st.state == RunState::done ? done : failed)++;
        continue;
      }
      std::vector<std::string> args;
      if (st.state == RunState::resume)
        args = {exe, "resume", dir.string(), "--quiet"};
      else
        args = {exe, "run", (out / (r.name + ".json")).string(), "--out", dir.string(), "--quiet", "--force"};
      const pid_t pid = spawn(args, dir / "log.txt", lock);
      ::close(lock);
      running.push_back({i, pid, std::chrono::steady_clock::now(), st.state == RunState::resume});
      if (!o.quiet && !tty)
        std::fprintf(stderr, "%s %s\n", st.state == RunState::resume ? "resume" : "start", r.name.c_str());
      progress(true);
    }
    bool changed = false;
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      rusage ru{};
      const pid_t w = ::wait4(running[k].pid, &status, WNOHANG, &ru);
      if (w == 0) {
        ++k;
        continue;
      }
      if (w > 0)
        cpu += static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
      const Running r = running[k];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      changed = true;
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const SweepRun& run = sw.runs[r.index];
      const RunStatus st = run_status(out / run.name, run.scene);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
      if (st.state == RunState::done) {
        ++done;
        if (!r.resumed) durations.push_back(secs);
        if (!o.quiet && !tty) std::fprintf(stderr, "done %s (%s)\n", run.name.c_str(), format_duration(secs).c_str());
      } else if (g_stop || code == 130) {
        if (!o.quiet)
          std::fprintf(stderr, "%s%s stopped (exit %d); it resumes from its checkpoint next time\n", tty ? "\n" : "",
                       run.name.c_str(), code);
      } else {
        ++failed;
        std::fprintf(stderr, "%s%s failed (exit %d): see %s\n", tty ? "\n" : "", run.name.c_str(), code,
                     (out / run.name / "log.txt").c_str());
      }
    }
    if (!busy.empty() && queue.empty() && !g_stop) {
      // Runs held by another process: wait for them without spinning.
      if (running.empty()) {
        if (!o.quiet)
          std::fprintf(stderr, "%s%zu run(s) are locked by another process (a second sweep, or a run of a killed "
                       "one finishing); waiting\n", tty ? "\n" : "", busy.size());
        std::this_thread::sleep_for(std::chrono::seconds(2));
      }
      queue.insert(queue.end(), busy.begin(), busy.end());
      busy.clear();
    }
    progress(changed);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (tty) std::fprintf(stderr, "\n");
  if (!o.quiet)
    std::fprintf(stderr, "sweep %s: %d of %zu runs finished, %d failed, in %s, %s of CPU in the runs it ran\n",
                 sw.name.c_str(), done, which.size(), failed,
                 format_duration(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count())
                     .c_str(),
                 format_duration(cpu).c_str());
  if (g_stop) return 130;
  return failed > 0 ? 3 : 0;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& o) {
  auto* c = app.add_subcommand("sweep", "run a parameter sweep (docs/sweeps.md): parallel runs, resumable, one table");
  c->add_option("sweep", o.file, "sweep file (JSON)")->required();
  c->add_option("--out", o.out, "sweep directory (runs/, table.csv, table.json)")->required();
  c->add_option("--jobs", o.jobs, "runs at a time (default 1)")->check(whole_number(1, 1024));
  c->add_option("--emit", o.emit, "slurm: write a job array and a collect step instead of running")
      ->check(CLI::IsMember({"slurm"}));
  c->add_option("--slurm-option", o.slurm_options, "extra #SBATCH line for --emit slurm, e.g. --partition=short")
      ->take_all();
  c->add_flag("--collect", o.collect, "only merge the runs' summaries into the table");
  c->add_option("--task", o.task, "run only the run with this index (what a Slurm array task does)")
      ->check(whole_number(0, 100000000));
  c->add_flag("--dry-run", o.dry_run, "list the runs and their parameters, run nothing");
  c->add_flag("--quiet", o.quiet, "no progress display");
  return c;
}

int run_sweep(const SweepOptions& o) {
  return with_exit_codes([&] {
    if (!fs::exists(o.file)) throw std::invalid_argument("sweep file '" + o.file + "' does not exist");
    std::string assets;  // only needed for a base given as a shipped name
    try {
      assets = assets_dir();
    } catch (const std::invalid_argument&) {
    }
    Sweep sw = expand_sweep(slurp(o.file), o.file, fs::path(o.file).parent_path().string(), assets);
    if (sw.runs.empty()) throw std::invalid_argument(o.file + ": the sweep has no runs");
    if (o.dry_run) {
      for (const auto& r : sw.runs) std::printf("%s %s\n", r.name.c_str(), r.params.dump().c_str());
      return 0;
    }
    const fs::path out = o.out;
    keep_input_order_of_old_sweep(sw, out);
    lay_out(sw, out);
    if (o.emit == "slurm") return emit_slurm(sw, out, o);
    if (o.collect) return write_table(sw, out, o.quiet);
    std::vector<int> which;
    if (o.task >= 0) {
      if (o.task >= static_cast<int>(sw.runs.size()))
        throw std::invalid_argument("--task " + std::to_string(o.task) + ": the sweep has runs 0 to " +
                                    std::to_string(sw.runs.size() - 1));
      which.push_back(o.task);
    } else {
      for (const auto& r : sw.runs) which.push_back(r.index);
    }
    const int rc = execute(sw, out, o, which);
    // A single task leaves the table to the collect step (tasks run concurrently).
    if (o.task < 0) {
      const int trc = write_table(sw, out, o.quiet);
      return rc != 0 ? rc : trc;
    }
    return rc;
  });
}

}  // namespace ratchet
