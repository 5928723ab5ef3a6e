#include "engine_thread.h"

#include <pthread.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <optional>

#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "ratchet/vortex.h"

namespace ratchet::viewer {

using Clock = std::chrono::steady_clock;

const char* to_string(EngineState s) {
  switch (s) {
    case EngineState::empty: return "no sample";
    case EngineState::preparing: return "preparing";
    case EngineState::paused: return "paused";
    case EngineState::running: return "running";
    case EngineState::failed: return "failed";
  }
  return "?";
}

namespace {
// A flag the preparation callback raises to leave prepare() early.
struct PrepAborted {};
}  // namespace

struct EngineThread::Worker {
  CommandQueue<Command>& commands;
  TripleBuffer<Frame>& frames;

  std::unique_ptr<Simulation> sim;
  EngineState state = EngineState::empty;
  bool quit = false;
  bool to_cycle_end = false;           // "one cycle": run, then pause at the boundary
  bool run_after_prep = true;
  double speed = 0.0;                  // steps/s, 0: as fast as possible
  double step_credit = 0.0;            // speed limiting
  Clock::time_point last_advance = Clock::now();
  std::deque<Command> deferred;        // commands that ended a preparation, replayed after it
  std::optional<Scene> pending_scene;  // live changes sent during preparation
  double prep_time = 0.0;

  // The history being built.
  std::vector<std::shared_ptr<const std::vector<SeriesSample>>> chunks;
  std::vector<SeriesSample> tail;
  std::shared_ptr<const std::vector<CycleRecord>> cycles = std::make_shared<const std::vector<CycleRecord>>();

  std::uint64_t run = 0, seq = 0, message_seq = 0;
  std::string message;
  Clock::time_point last_publish{}, rate_t0 = Clock::now();
  std::int64_t published_steps = -2;
  EngineState published_state = EngineState::empty;
  std::uint64_t published_message = 0;
  std::int64_t rate_steps0 = 0;
  double steps_per_s = 0.0;

  PhaseLock* lock = nullptr;
  int side = 0;
  Worker(CommandQueue<Command>& c, TripleBuffer<Frame>& f) : commands(c), frames(f) {}

  double phase() const {
    return sim && sim->prepared()
               ? sim->cycle() + static_cast<double>(sim->step_in_cycle()) / static_cast<double>(sim->scales().steps_per_cycle)
               : 0.0;
  }

  void say(const std::string& m) {
    message = m;
    ++message_seq;
  }

  void reset_history() {
    regime = Regime{};
    tracker = VortexTracker{};
    vortex.reset();
    chunks.clear();
    tail.clear();
    cycles = std::make_shared<const std::vector<CycleRecord>>();
    ++run;
  }

  void append(const SeriesSample& s) {
    tail.push_back(s);
    if (tail.size() == History::kChunk) {
      chunks.push_back(std::make_shared<const std::vector<SeriesSample>>(std::move(tail)));
      tail = {};
      tail.reserve(History::kChunk);
    }
  }

  void attach_sink() {
    sim->set_series_sink([this](const SeriesSample& s) { append(s); });
  }

  void on_cycle_end() {
    cycles = std::make_shared<const std::vector<CycleRecord>>(sim->cycles());
    regime = sim->regime();
    // The vortex cells of the cycle just finished, tracked from cycle to
    // cycle (ids and ages), found once here rather than in every frame.
    vortex.reset();
    const Snapshot s = sim->snapshot(false);
    if (!s.dx.empty() && s.box_w > 0 && s.box_h > 0) {
      // The cycle's rattlers left out, as the CLI's vortex files do.
      auto cells =
          std::make_shared<VortexCells>(find_vortex_cells(s.x, s.y, s.dx, s.dy, s.box_w, s.box_h, {}, s.rattler));
      tracker.update(sim->cycle(), *cells);
      vortex = std::move(cells);
    }
  }
  Regime regime;
  VortexTracker tracker;
  std::shared_ptr<const VortexCells> vortex;

  void publish() {
    Frame& f = frames.back();
    f.seq = ++seq;
    f.run = run;
    f.state = state;
    f.has_snapshot = sim != nullptr;
    if (sim) {
      f.snapshot = sim->snapshot(true);
      f.packing = sim->packing_state();
      if (!f.snapshot.dx.empty()) f.snapshot.vortex = vortex;
      f.scene = sim->scene();
      f.period = sim->scene().loading.t0 * sim->scales().t_s;
      f.step_in_cycle = sim->prepared() ? sim->step_in_cycle() : 0;
      f.steps_per_cycle = sim->scales().steps_per_cycle;
      f.total_steps = sim->total_steps();
      f.dt = sim->scales().dt;
      f.dt_bound = sim->scales().dt_bound;
      f.series_per_cycle = sim->scene().output.series_per_cycle;
    }
    f.regime = regime;
    f.history.chunks = chunks;  // pointers: the chunks themselves are shared
    f.history.tail = tail;
    f.history.cycles = cycles;
    f.prep_time_ts = prep_time;
    f.steps_per_s = steps_per_s;
    f.message = message;
    f.message_seq = message_seq;
    frames.publish();
    last_publish = Clock::now();
    published_steps = sim ? sim->total_steps() : -1;
    published_state = state;
    published_message = message_seq;
  }

  // Something the UI has not seen yet: steps, a state change, a message.
  bool stale() const {
    return (sim ? sim->total_steps() : -1) != published_steps || state != published_state ||
           message_seq != published_message;
  }

  void publish_if_due() {
    if (Clock::now() - last_publish >= std::chrono::milliseconds(16)) publish();
  }

  void measure_rate() {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - rate_t0).count();
    if (dt < 0.5 || !sim) return;
    steps_per_s = static_cast<double>(sim->total_steps() - rate_steps0) / dt;
    rate_t0 = now;
    rate_steps0 = sim->total_steps();
  }

  // --- commands ---------------------------------------------------------------

  void new_sample(const Scene& scene) {
    try {
      sim = std::make_unique<Simulation>(scene);
    } catch (const std::exception& e) {
      say(std::string("cannot build the sample: ") + e.what());
      return;  // the previous run, if any, stays
    }
    reset_history();
    attach_sink();
    state = EngineState::preparing;
    prep_time = 0.0;
    rate_steps0 = sim->total_steps();
    say("preparing " + scene.name + ": isotropic compression to P0");
    publish();
    bool paused = false;
    try {
      sim->prepare([&](double t_ts) {
        prep_time = t_ts;
        for (;;) {
          for (Command& c : commands.drain()) {
            switch (c.kind) {
              case Command::quit:
                quit = true;
                throw PrepAborted{};
              case Command::new_sample:
              case Command::load_checkpoint:
                deferred.push_back(std::move(c));
                throw PrepAborted{};
              case Command::pause: paused = true, run_after_prep = false; break;
              case Command::run: paused = false, run_after_prep = true; break;
              case Command::set_scene: pending_scene = std::move(c.scene); break;
              case Command::set_speed: speed = c.value; break;
              default: break;  // steps and checkpoints need a prepared sample
            }
          }
          measure_rate();
          publish_if_due();
          if (!paused) return true;
          commands.wait_for(std::chrono::milliseconds(50));
        }
      });
    } catch (const PrepAborted&) {
      sim.reset();
      state = EngineState::empty;
      say("preparation abandoned");
      return;
    } catch (const std::exception& e) {
      state = EngineState::failed;
      say(std::string("preparation failed: ") + e.what());
      return;
    }
    state = run_after_prep ? EngineState::running : EngineState::paused;
    say("prepared: cyclic loading starts");
    if (pending_scene) {
      set_scene(*pending_scene);
      pending_scene.reset();
    }
  }

  void set_scene(const Scene& s) {
    if (!sim) return;
    if (state == EngineState::preparing) {
      pending_scene = s;
      return;
    }
    try {
      sim->update_scene(s);
      say("parameters applied");
    } catch (const std::exception& e) {
      say(std::string("not applied: ") + e.what());
    }
  }

  void load_checkpoint(const std::string& path) {
    try {
      auto next = std::make_unique<Simulation>(Simulation::load_checkpoint(path));
      sim = std::move(next);
    } catch (const std::exception& e) {
      say(e.what());
      return;
    }
    reset_history();
    const std::filesystem::path csv = std::filesystem::path(path).parent_path() / run_dir::kSeries;
    for (const SeriesSample& s : run_dir::read_series(csv.string(), sim->time())) append(s);
    on_cycle_end();
    attach_sink();
    state = sim->prepared() ? EngineState::paused : EngineState::empty;
    rate_steps0 = sim->total_steps();
    say("loaded " + path);
  }

  void one_step() {
    if (!sim || !sim->prepared()) return;
    try {
      if (sim->step()) on_cycle_end();
    } catch (const std::exception& e) {
      state = EngineState::failed;
      say(std::string("the run failed: ") + e.what());
    }
  }

  void apply(Command& c) {
    switch (c.kind) {
      case Command::new_sample:
        new_sample(c.scene);
        if (lock) lock->set(side, phase());
        break;
      case Command::set_scene: set_scene(c.scene); break;
      case Command::run:
        run_after_prep = true;
        if (sim && sim->prepared() && state != EngineState::failed) state = EngineState::running;
        break;
      case Command::pause:
        run_after_prep = false;
        to_cycle_end = false;
        if (state == EngineState::running) state = EngineState::paused;
        break;
      case Command::step:
        if (state == EngineState::running) state = EngineState::paused;
        one_step();
        break;
      case Command::cycle:
        if (sim && sim->prepared() && state != EngineState::failed) {
          to_cycle_end = true;
          state = EngineState::running;
        }
        break;
      case Command::save_checkpoint:
        if (!sim) break;
        try {
          sim->save_checkpoint(c.path);
          say("saved " + c.path + (sim->step_in_cycle() != 0 ? " (mid-cycle)" : ""));
        } catch (const std::exception& e) {
          say(e.what());
        }
        break;
      case Command::load_checkpoint:
        load_checkpoint(c.path);
        if (lock) lock->set(side, phase());
        break;
      case Command::set_speed:
        speed = c.value;
        step_credit = 0.0;
        last_advance = Clock::now();
        break;
      case Command::quit: quit = true; break;
    }
  }

  // --- running ----------------------------------------------------------------

  // Steps for about 8 ms (one UI frame at most), fewer under a speed limit.
  void advance() {
    const auto t0 = Clock::now();
    long long allowed = -1;
    if (speed > 0) {
      // Credit accrues with wall time, capped at 0.1 s worth so that a pause
      // does not turn into a burst.
      step_credit = std::min(step_credit + speed * std::chrono::duration<double>(t0 - last_advance).count(),
                             speed * 0.1 + 1);
      last_advance = t0;
      allowed = static_cast<long long>(step_credit);
      if (allowed == 0) {
        commands.wait_for(std::chrono::milliseconds(2));
        return;
      }
    }
    long long n = 0;
    try {
      while (allowed < 0 || n < allowed) {
        if (lock && !lock->may_step(side)) {  // ahead of the other engine: let it catch up
          if (n == 0) commands.wait_for(std::chrono::milliseconds(1));
          break;
        }
        const bool ended = sim->step();
        ++n;
        if (lock) lock->set(side, phase());
        if (ended) {
          on_cycle_end();
          if (to_cycle_end) {
            to_cycle_end = false;
            state = EngineState::paused;
            break;
          }
        }
        if ((n & 15) == 0 && Clock::now() - t0 > std::chrono::milliseconds(8)) break;
      }
    } catch (const std::exception& e) {
      state = EngineState::failed;
      say(std::string("the run failed: ") + e.what());
    }
    if (speed > 0) step_credit -= static_cast<double>(n);
  }

  void loop() {
    pthread_setname_np(pthread_self(), "engine");  // top, perf, and --report-fps tell it apart
    publish();
    while (!quit) {
      while (!deferred.empty() && !quit) {
        Command c = std::move(deferred.front());
        deferred.pop_front();
        apply(c);
      }
      bool changed = false;
      for (Command& c : commands.drain()) {
        apply(c);
        changed = true;
        if (quit) break;
      }
      if (quit) break;
      if (state == EngineState::running && sim) {
        advance();
        measure_rate();
        publish_if_due();
      } else {
        steps_per_s = 0.0;
        // Idle: show a command's effect (or the end of a run) at once, then sleep.
        if (changed || stale()) publish();
        else commands.wait_for(std::chrono::milliseconds(100));
      }
    }
  }
};

EngineThread::EngineThread(PhaseLock* lock, int side) : worker_(std::make_unique<Worker>(commands_, frames_)) {
  worker_->lock = lock;
  worker_->side = side;
  thread_ = std::thread([this] { worker_->loop(); });
}

EngineThread::~EngineThread() {
  send(Command{Command::quit, {}, {}, 0.0});
  if (thread_.joinable()) thread_.join();
}

}  // namespace ratchet::viewer
