// ratchet: the command-line program. run, resume, prepare, bench.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "ratchet/durable_file.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "cli_args.h"
#include "compare.h"
#include "exit_codes.h"
#include "run_output.h"
#include "report.h"
#include "vortex_cmd.h"
#include "sweep.h"
#ifdef RATCHET_HAVE_SNAPSHOT
#include "run_frames.h"
#include "snapshot_cmd.h"
#endif

namespace fs = std::filesystem;
using namespace ratchet;

namespace {

const CLI::Validator kCount = whole_number(0, 100000000);
const CLI::Validator kPositiveCount = whole_number(1, 100000000);
const CLI::Validator kThreads = whole_number(1, 256);

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

Scene scene_from_args(const std::string& arg, const std::vector<std::string>& sets) {
  const std::string path = find_scene(arg);
  if (is_checkpoint(path))
    throw SceneError("'" + path + "' is a checkpoint, not a scene: continue its run with `ratchet resume DIR`, or "
                     "start from its packing with a scene that sets particles.packing = \"" + path + "\"");
  Scene s = load_scene(path);
  for (const auto& a : sets) apply_override(s, a);
  return s;
}

class Progress {
 public:
  explicit Progress(bool quiet) : tty_(!quiet && isatty(STDERR_FILENO)), quiet_(quiet) {}
  void prep(double t_ts) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(tty_ ? 200 : 10000)) return;
    last_ = now;
    std::fprintf(stderr, tty_ ? "\r\033[Kpreparing: %.0f t_s of isotropic compression" : "preparing: %.0f t_s\n", t_ts);
  }
  void cycle(const Simulation& s, int target, double steps_per_s, bool force) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double frac = static_cast<double>(s.step_in_cycle()) / static_cast<double>(s.scales().steps_per_cycle);
    const double done = s.cycle() + frac;
    const double left_steps = (target - done) * static_cast<double>(s.scales().steps_per_cycle);
    const double eta = steps_per_s > 0 ? left_steps / steps_per_s : 0.0;
    const int width = 30;
    const int fill = target > 0 ? static_cast<int>(width * done / target) : width;
    std::string bar(static_cast<std::size_t>(std::clamp(fill, 0, width)), '#');
    bar.resize(width, '.');
    const double gp = s.cycles().empty() ? 0.0 : s.cycles().back().gamma_p;
    if (tty_)
      std::fprintf(stderr, "\r\033[K[%s] cycle %d/%d  t = %.4g s  %.3g steps/s  ETA %s  gamma_P = %.3e", bar.c_str(),
                   s.cycle(), target, s.time(), steps_per_s, format_duration(eta).c_str(), gp);
    else if (force)
      std::fprintf(stderr, "cycle %d/%d  t = %.6g s  %.4g steps/s  ETA %s  gamma_P = %.6e\n", s.cycle(), target,
                   s.time(), steps_per_s, format_duration(eta).c_str(), gp);
  }
  void done() {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_, quiet_;
  std::chrono::steady_clock::time_point last_{};
};

// Observers of a run beyond its files: the frames of --snapshot-every.
struct RunHooks {
  std::function<void(const SeriesSample&)> sample;
  std::function<void(const Simulation&)> cycle;  // after the cycle's outputs
};

// "regime ratcheting (d gamma/dN = ...)", or the reason no rate was measured.
std::string regime_line(const Regime& r) {
  char rate[96];
  std::snprintf(rate, sizeof rate, "d gamma/dN = %.3e +- %.1e", r.rate, r.rate_error);
  if (r.name == "undetermined") return "regime undetermined (" + (r.reason.empty() ? std::string(rate) : r.reason) + ")";
  return "regime " + r.name + " (" + rate + ")";
}

// Runs cycles until `target` completed cycles, with outputs, checkpoints and
// the interrupt handling shared by run and resume.
int drive(Simulation& sim, RunOutput& out, int target, bool quiet, const RunHooks& hooks = {}) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Progress progress(quiet);
  const auto t_start = std::chrono::steady_clock::now();
  const std::int64_t steps_start = sim.total_steps();
  auto rate = [&] {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return secs > 0 ? static_cast<double>(sim.total_steps() - steps_start) / secs : 0.0;
  };
  sim.set_series_sink([&](const SeriesSample& s) {
    out.series(s);
    if (hooks.sample) hooks.sample(s);
  });
  const int ck = sim.scene().output.checkpoint_every;
  const int vtk = sim.scene().output.vtk_every;
  int status = 0;
  try {
    while (sim.cycle() < target) {
      if (g_interrupted) {
        status = 130;
        break;
      }
      if (sim.step()) {
        out.cycle(sim.cycles().back());
        out.fields(sim);
        if (vtk > 0 && sim.cycle() % vtk == 0) out.vtk(sim);
        if (ck > 0 && sim.cycle() % ck == 0) out.checkpoint(sim);
        if (hooks.cycle) hooks.cycle(sim);
        progress.cycle(sim, target, rate(), true);
      } else if ((sim.step_in_cycle() & 1023) == 0) {
        progress.cycle(sim, target, rate(), false);
      }
    }
  } catch (const RunError& e) {
    progress.done();
    std::fprintf(stderr, "error: %s\n", e.what());
    out.summary(sim, rate(), std::string("failed: ") + e.what());
    std::fprintf(stderr, "outputs so far are intact in %s (last checkpoint: %s)\n", out.dir().c_str(),
                 out.checkpoint_path().c_str());
    return 3;
  } catch (const std::runtime_error& e) {  // an output could not be written (full disk, ...)
    progress.done();
    std::fprintf(stderr, "error: %s\nthe last checkpoint %s and the rows before it are intact: fix the cause, then "
                 "continue with `ratchet resume %s`\n", e.what(), out.checkpoint_path().c_str(), out.dir().c_str());
    return 1;
  }
  progress.done();
  // Also mid-cycle (SIGINT): the checkpoint holds the cycle's partial
  // samples, so resume continues the same cycle bit-exactly.
  out.checkpoint(sim);
  out.summary(sim, rate(), status == 130 ? "interrupted" : "finished");
  if (!quiet) std::fprintf(stderr, "%s after %d cycles: %s\nresults in %s\n", status == 130 ? "interrupted" : "done",
                           sim.cycle(), regime_line(sim.regime()).c_str(), out.dir().c_str());
  if (status == 130)
    std::fprintf(stderr, "continue with: ratchet resume %s (at step %lld of cycle %d)\n", out.dir().c_str(),
                 sim.step_in_cycle(), sim.cycle() + 1);
  return status;
}

// The --threads help of run and resume (figures: docs/performance.md, "Threads").
constexpr const char* kThreadsHelp =
    "threads for the engine (default 1; results identical for any count; 2 run 1.4-1.9x faster with 4000 "
    "disks or more on two free cores, about as fast as 1 with 1000, and slower on a loaded machine; waiting "
    "threads spin, then sleep, as OMP_WAIT_POLICY says: docs/performance.md#threads)";

// What the command line sets, for every subcommand.
struct Options {
  std::string scene_arg, out_dir, packing_out, bench_packing, branch_dir, compare_arg, schema_out;
  std::vector<std::string> sets;
  int cycles = -1, threads = 0, vtk_every = -1, bench_steps = 2000, bench_repeats = 3, bench_warmup = -1;
  bool quiet = false, force = false;
  int snapshot_every = 0;
  std::string snapshot_view = "dashboard", snapshot_size = "1024x1024";
  SweepOptions sweep;
  ReportOptions report;
  VortexCmdOptions vortex;
#ifdef RATCHET_HAVE_SNAPSHOT
  SnapshotOptions snapshot;
#endif
};

struct Commands {
  CLI::App *run, *resume, *prepare, *bench, *check, *schema, *sweep, *report, *vortex;
  CLI::App* snapshot = nullptr;  // built with the renderer only
};

void add_frame_options(CLI::App* c, Options& o) {
  c->add_option("--snapshot-every", o.snapshot_every, "write DIR/frames/<view>_NNNNNN.png every K cycles (OSMesa)")
      ->check(kCount);
  c->add_option("--snapshot-view", o.snapshot_view, "frames: one of the snapshot views (default dashboard)");
  c->add_option("--snapshot-size", o.snapshot_size, "frames: WxH in pixels (default 1024x1024)");
}

CLI::App* add_run_command(CLI::App& app, Options& o) {
  auto* run = app.add_subcommand("run", "prepare a sample and load it cyclically");
  run->add_option("scene", o.scene_arg, "scene file or shipped scene name (ratcheting, shakedown, collapse, two_disks)")
      ->required();
  run->add_option("--cycles", o.cycles, "loading cycles (overrides loading.cycles)")->check(kCount);
  run->add_option("--out", o.out_dir, "output directory (default out/<scene name>)");
  run->add_option("--set", o.sets, "override a scene key: section.key=value")->take_all();
  run->add_option("--threads", o.threads, kThreadsHelp)->check(kThreads);
  run->add_option("--vtk-every", o.vtk_every, "write VTK files every K cycles")->check(kCount);
  run->add_flag("--quiet", o.quiet, "no progress display");
  run->add_flag("--force", o.force, "overwrite an existing run in the output directory");
  run->add_option("--compare", o.compare_arg,
                  "KEY=VALUE: run the scene twice from one prepared sample, A as it is and B with this key "
                  "changed, into DIR/A, DIR/B and the table DIR/compare.csv (docs/outputs.md#compare)");
  add_frame_options(run, o);
  return run;
}

CLI::App* add_resume_command(CLI::App& app, Options& o) {
  auto* resume = app.add_subcommand("resume", "continue a run from its last checkpoint, bit-exactly");
  resume->add_option("dir", o.out_dir, "the run's output directory")->required();
  resume->add_option("--cycles", o.cycles, "more cycles to run (default: up to loading.cycles)")
      ->check(kCount);
  resume->add_option("--threads", o.threads, kThreadsHelp)->check(kThreads);
  resume->add_option("--branch", o.branch_dir,
                     "continue a copy of the run in this new directory under the --set changes (the tangential "
                     "law, mu, delta sigma, ...: docs/model.md#branch); the run itself is left as it is");
  resume->add_option("--set", o.sets, "with --branch: a key the branch changes, section.key=value")->take_all();
  resume->add_flag("--quiet", o.quiet, "no progress display");
  add_frame_options(resume, o);
  return resume;
}

CLI::App* add_prepare_command(CLI::App& app, Options& o) {
  auto* prepare = app.add_subcommand("prepare", "compress a sample to rest at P0 and save it (packing or checkpoint)");
  prepare->add_option("scene", o.scene_arg, "scene file or shipped scene name")->required();
  prepare->add_option("--set", o.sets, "override a scene key")->take_all();
  prepare->add_option("--out", o.packing_out,
                      "file to write: FILE.xyr, the positions and radii (x y r text); any other name, a checkpoint of "
                      "the prepared sample, which a scene starts from exactly as prepared with particles.packing = "
                      "FILE and prep.start = \"as_prepared\"")
      ->required();
  prepare->add_flag("--quiet", o.quiet, "no progress display");
  return prepare;
}

CLI::App* add_bench_command(CLI::App& app, Options& o) {
  auto* bench = app.add_subcommand("bench", "time the engine: particle-steps per second");
  bench->add_option("scene", o.scene_arg, "scene file or shipped scene name")->required();
  bench->add_option("--packing", o.bench_packing, "x y r packing to time (e.g. from bench/lammps/run.sh)");
  bench->add_option("--set", o.sets, "override a scene key")->take_all();
  bench->add_option("--steps", o.bench_steps, "steps per repeat")->check(kPositiveCount);
  bench->add_option("--repeats", o.bench_repeats, "repeats (the median is reported)")->check(kPositiveCount);
  bench->add_option("--threads", o.threads, "threads")->check(kThreads);
  bench->add_option("--warmup", o.bench_warmup,
                    "untimed steps before the first repeat (default: min(steps, 200)); e.g. to let a packing "
                    "from elsewhere settle before it is timed")
      ->check(kCount);
  return bench;
}

CLI::App* add_check_command(CLI::App& app, Options& o) {
  auto* check = app.add_subcommand("check", "read and validate a scene without running it, and print it with "
                                               "every default filled in (the sample and the time step's bound are "
                                               "checked only by run)");
  check->add_option("scene", o.scene_arg, "scene file or shipped scene name")->required();
  check->add_option("--set", o.sets, "override a scene key: section.key=value")->take_all();
  return check;
}

CLI::App* add_schema_command(CLI::App& app, Options& o) {
  auto* schema = app.add_subcommand("schema", "print the JSON Schema of scene files: every key with its type, "
                                                "default and range (the table the parser reads)");
  schema->add_option("--out", o.schema_out, "write it to this file instead of standard output");
  return schema;
}

// Every subcommand, in the order of the help.
Commands add_commands(CLI::App& app, Options& o) {
  Commands c;
  c.run = add_run_command(app, o);
  c.resume = add_resume_command(app, o);
  c.prepare = add_prepare_command(app, o);
  c.bench = add_bench_command(app, o);
  c.check = add_check_command(app, o);
  c.schema = add_schema_command(app, o);
  c.sweep = add_sweep_command(app, o.sweep);
  c.report = add_report_command(app, o.report);
  c.vortex = add_vortex_command(app, o.vortex);
#ifdef RATCHET_HAVE_SNAPSHOT
  c.snapshot = add_snapshot_command(app, o.snapshot);
#endif
  return c;
}

// The frames of --snapshot-every for run and resume.
class Frames {
 public:
  explicit Frames(const Options& o) : o_(o) {}
#ifdef RATCHET_HAVE_SNAPSHOT
  // The renderer is made before anything runs: no OSMesa, a bad view or
  // size fail now, not after the preparation.
  void make(const Scene& scene) {
    if (o_.snapshot_every > 0)
      frames_ = std::make_unique<RunFrames>(RunFramesOptions{o_.snapshot_every, o_.snapshot_view, o_.snapshot_size},
                                            scene);
  }
  RunHooks hooks(const std::string& dir, bool fresh, double t, bool q) {
    RunHooks h;
    if (!frames_) return h;
    frames_->begin(dir, fresh, t);
    if (!q)
      std::fprintf(stderr, "frames: every %d cycle(s), %s (%dx%d)\n", o_.snapshot_every, frames_->pattern().c_str(),
                   frames_->width(), frames_->height());
    h.sample = [this](const SeriesSample& s) {
      if (frames_) frames_->sample(s);
    };
    h.cycle = [this](const Simulation& sim) {
      if (!frames_) return;
      try {
        frames_->cycle_end(sim);
      } catch (const std::exception& e) {  // the run goes on; its frames stop
        std::fprintf(stderr, "\nerror: frame of cycle %d: %s; no more frames are written\n", sim.cycle(), e.what());
        frames_.reset();
      }
    };
    return h;
  }
  int done(int status) const {
    if (frames_ && !o_.quiet)
      std::fprintf(stderr, "%d frame(s) in %s, %.2f s each\n", frames_->written(), frames_->pattern().c_str(),
                   frames_->written() ? frames_->seconds() / frames_->written() : 0.0);
    return status;
  }

 private:
  std::unique_ptr<RunFrames> frames_;
#else
  void make(const Scene&) {
    if (o_.snapshot_every > 0)
      throw std::invalid_argument("--snapshot-every: this ratchet was built without the renderer "
                                  "(RATCHET_BUILD_GL=OFF); use a build with it, or --vtk-every");
  }
  RunHooks hooks(const std::string&, bool, double, bool) { return RunHooks{}; }
  int done(int status) const { return status; }

 private:
#endif
  const Options& o_;
};

int check_command(const Options& o) {
  std::fputs(scene_to_json(scene_from_args(o.scene_arg, o.sets)).c_str(), stdout);
  return 0;
}

int schema_command(const Options& o) {
  if (o.schema_out.empty()) {
    std::fputs(scene_schema().c_str(), stdout);
  } else {
    write_file_durably(o.schema_out, scene_schema(), "schema");
  }
  return 0;
}

// The scene of `ratchet run`: the file or name with --set, --cycles,
// --threads and --vtk-every applied.
Scene run_scene(const Options& o) {
  Scene scene = scene_from_args(o.scene_arg, o.sets);
  if (o.cycles >= 0) scene.loading.cycles = o.cycles;
  if (o.threads > 0) scene.integration.threads = o.threads;
  if (o.vtk_every >= 0) scene.output.vtk_every = o.vtk_every;
  validate(scene);
  return scene;
}

void print_run_start(const Scene& scene, const Simulation& sim) {
  std::fprintf(stderr, "%s: %d disks, %s, %s tangential law, dt = %.4g s (%.3g of the bound), t_s = %.4g s, "
             "%lld steps per cycle\n", scene.name.c_str(), scene.particles.count,
             to_string(scene.integration.integrator), to_string(scene.contact.tangential), sim.scales().dt,
             sim.scales().dt / sim.scales().dt_bound, sim.scales().t_s, sim.scales().steps_per_cycle);
}

// The preparation of a run. false: interrupted (nothing to resume). A
// failure, as one later in the run, leaves a summary.json that says what
// happened.
bool prepare_run(Simulation& sim, RunOutput& out, const Options& o) {
  Progress progress(o.quiet);
  try {
    sim.prepare([&](double t) {
      progress.prep(t);
      return !g_interrupted.load();
    });
  } catch (const RunError& e) {
    progress.done();
    out.summary(sim, 0.0, g_interrupted ? std::string("interrupted in preparation")
                                        : std::string("failed in preparation: ") + e.what());
    if (g_interrupted) {
      if (!o.quiet) std::fprintf(stderr, "interrupted in preparation: nothing to resume; results in %s\n",
                                 o.out_dir.c_str());
      return false;
    }
    throw;
  }
  progress.done();
  out.prepared(sim);
  return true;
}

int run_command(Options& o, Frames& frames) {
  const Scene scene = run_scene(o);
  if (o.out_dir.empty()) o.out_dir = "out/" + scene.name;
  if (!o.compare_arg.empty()) {
    if (o.snapshot_every > 0)
      throw std::invalid_argument("--snapshot-every with --compare: frames are written for single runs; render "
                                  "the pair with `ratchet snapshot SCENE --compare KEY=VALUE`");
    return run_compare(scene, {o.compare_arg, o.out_dir, o.force, o.quiet},
                       [&](Simulation& sim, RunOutput& out, int n) { return drive(sim, out, n, o.quiet); });
  }
  frames.make(scene);
  Simulation sim(scene);
  RunOutput out = RunOutput::create(o.out_dir, sim, o.force);
  const RunHooks hooks = frames.hooks(o.out_dir, true, 0.0, o.quiet);
  if (!o.quiet) print_run_start(scene, sim);
  if (!prepare_run(sim, out, o)) return 130;
  return frames.done(drive(sim, out, scene.loading.cycles, o.quiet, hooks));
}

// resume --branch: the run directory copied whole to `to` through a
// temporary name, so that a failed copy leaves no half branch. Returns `to`.
std::string start_branch(const std::string& from, const std::string& to) {
  const fs::path tmp = fs::path(to).string() + ".branching";
  fs::remove_all(tmp);
  fs::copy(from, tmp, fs::copy_options::recursive);
  fs::remove(tmp / "summary.json");
  fs::rename(tmp, to);
  return to;
}

// resume --branch: the change checked on the source's state before anything
// is copied, then the copy. Returns the branch's directory.
std::string check_and_copy_branch(const Options& o) {
  if (o.sets.empty())
    throw std::invalid_argument("--branch " + o.branch_dir + " needs the change it makes: --set KEY=VALUE (e.g. "
                                "contact.tangential=objective)");
  if (fs::exists(o.branch_dir))
    throw std::invalid_argument("--branch '" + o.branch_dir + "' exists: a branch starts in a new directory");
  // The source stays locked until it is copied: a run another process is
  // writing would be copied half-way between its rows and its checkpoint.
  const RunOutput source = RunOutput::reopen(o.out_dir);
  Simulation probe = load_checkpoint_input(source.checkpoint_path());
  Scene changed = probe.scene();
  for (const auto& a : o.sets) apply_override(changed, a);
  probe.branch(changed);
  return start_branch(o.out_dir, o.branch_dir);
}

// The branch's state and files: the run's rows up to its checkpoint, the
// changed scene, branch.json, and at once a checkpoint, so that a resume of
// the branch continues under its own scene.
void begin_branch(Simulation& sim, RunOutput& out, const std::map<std::string, std::int64_t>& meta,
                  const Options& o, const std::string& branch_from) {
  Scene changed = sim.scene();
  for (const auto& a : o.sets) apply_override(changed, a);
  out.truncate_to(meta, changed.analysis.persistence_lags, sim.cycles().size());
  sim.branch(changed);
  nlohmann::ordered_json b;
  b["from"] = fs::absolute(branch_from).lexically_normal().string();
  b["cycle"] = sim.cycle();
  b["set"] = o.sets;
  write_file_durably(o.out_dir + "/branch.json", b.dump(2) + "\n", "branch.json");
  write_file_durably(o.out_dir + "/scene.json", scene_to_json(sim.scene()), "the branch's scene");
  out.checkpoint(sim);
}

int resume_command(Options& o, Frames& frames) {
  if (o.branch_dir.empty() && !o.sets.empty())
    throw std::invalid_argument("resume --set changes the run: continue a copy under the change with "
                                "`ratchet resume " + o.out_dir + " --branch NEWDIR --set KEY=VALUE`");
  const std::string branch_from = o.out_dir;
  if (!o.branch_dir.empty()) o.out_dir = check_and_copy_branch(o);
  std::map<std::string, std::int64_t> meta;
  RunOutput out = RunOutput::reopen(o.out_dir);
  Simulation sim = load_checkpoint_input(out.checkpoint_path(), &meta);
  if (!o.branch_dir.empty()) begin_branch(sim, out, meta, o, branch_from);
  else out.truncate_to(meta, sim.scene().analysis.persistence_lags, sim.cycles().size());
  frames.make(sim.scene());
  const RunHooks hooks = frames.hooks(o.out_dir, false, sim.time(), o.quiet);
  if (o.threads > 0) sim.set_threads(o.threads);
  const int target = o.cycles >= 0 ? sim.cycle() + o.cycles : sim.scene().loading.cycles;
  if (!o.quiet) std::fprintf(stderr, "resuming %s at cycle %d, up to cycle %d\n", o.out_dir.c_str(), sim.cycle(), target);
  return frames.done(drive(sim, out, target, o.quiet, hooks));
}

// What prepare prints of the prepared sample: a sentence on stderr, and the
// same on stdout as one line of key=value, for scripts (docs/model.md#preparation).
void print_prepared(const Options& o, const Scene& scene, const Simulation& sim, bool as_text, double seconds) {
  const PackingState st = sim.prepared_state();
  const double prep_mu = sim.scene().prep.mu >= 0 ? sim.scene().prep.mu : sim.scene().contact.mu;
  std::fprintf(stderr,
               "wrote %s (%s): %d disks at rest at P0 = %g k_n (prep.mu = %g), in %.1f s\n"
               "  solid fraction %.4f (%.4f with the overlaps counted once), z %.3f, without rattlers z %.3f; "
               "rattlers %d (%.1f %%); mean overlap %.3g mean radii\n",
               o.packing_out.c_str(), as_text ? "positions and radii" : "checkpoint, as prepared",
               scene.particles.count, scene.loading.p0, prep_mu, seconds, st.phi, st.phi_net, st.z, st.z_nr,
               st.rattlers, 100.0 * st.rattler_fraction, st.overlap_mean);
  std::printf("phi=%.6f phi_net=%.6f z=%.6f z_nr=%.6f rattler_fraction=%.6f overlap_mean=%.6g prep_mu=%g\n", st.phi,
              st.phi_net, st.z, st.z_nr, st.rattler_fraction, st.overlap_mean, prep_mu);
}

int prepare_command(const Options& o) {
  const Scene scene = scene_from_args(o.scene_arg, o.sets);
  Simulation sim(scene);
  Progress progress(o.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  sim.prepare([&](double t) {
    progress.prep(t);
    return !g_interrupted.load();
  });
  progress.done();
  const bool as_text = fs::path(o.packing_out).extension() == ".xyr";
  if (as_text) write_packing(o.packing_out, sim.snapshot(false));
  else sim.save_checkpoint(o.packing_out);
  print_prepared(o, scene, sim, as_text, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

int bench_command(const Options& o) {
  Scene scene = scene_from_args(o.scene_arg, o.sets);
  if (!o.bench_packing.empty()) {
    scene.particles.packing = o.bench_packing;
    scene.particles.count = static_cast<int>(read_packing(o.bench_packing).r.size());
  }
  if (o.threads > 0) scene.integration.threads = o.threads;
  return run_bench(scene, o.bench_steps, o.bench_repeats,
                   o.bench_warmup < 0 ? std::min(o.bench_steps, 200) : o.bench_warmup);
}

// The commands with their own exit codes (sweep, report, vortex, snapshot); -1: another.
int run_own_command(const Commands& c, const Options& o) {
  if (c.sweep->parsed()) return run_sweep(o.sweep);
  if (c.report->parsed()) return run_report(o.report);
  if (c.vortex->parsed()) return run_vortex_cmd(o.vortex);
#ifdef RATCHET_HAVE_SNAPSHOT
  if (c.snapshot->parsed()) return run_snapshot(o.snapshot);
#endif
  return -1;
}

int run_engine_command(const Commands& c, Options& o) {
  Frames frames(o);
  return with_exit_codes([&] {
    if (c.check->parsed()) return check_command(o);
    if (c.schema->parsed()) return schema_command(o);
    if (c.run->parsed()) return run_command(o, frames);
    if (c.resume->parsed()) return resume_command(o, frames);
    if (c.prepare->parsed()) return prepare_command(o);
    if (c.bench->parsed()) return bench_command(o);
    return 0;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ratchet: granular ratcheting of a polydisperse disk packing under cyclic biaxial loading"};
  app.require_subcommand(1);
  app.set_version_flag("--version", RATCHET_VERSION);
  Options o;
  const Commands commands = add_commands(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_error_exit(app, e);
  }
  if (const int status = run_own_command(commands, o); status >= 0) return status;
  return run_engine_command(commands, o);
}
