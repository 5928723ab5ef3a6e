// The engine in a thread of its own. It owns the Simulation; the UI never
// touches it. The UI sends commands (applied between steps) and reads
// immutable frames: a Snapshot plus the run's history, handed over through a
// triple buffer so that neither side ever waits for the other.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "command_queue.h"
#include "phase_lock.h"
#include "ratchet/records.h"
#include "ratchet/scene.h"
#include "ratchet/snapshot.h"
#include "triple_buffer.h"

namespace ratchet::viewer {

// The series of a run, shared between frames without copying it: full chunks
// are immutable and shared by pointer, only the short tail is copied.
struct History {
  static constexpr std::size_t kChunk = 1024;
  std::vector<std::shared_ptr<const std::vector<SeriesSample>>> chunks;
  std::vector<SeriesSample> tail;
  std::shared_ptr<const std::vector<CycleRecord>> cycles;  // replaced (not edited) when a cycle ends
  std::size_t size() const { return chunks.size() * kChunk + tail.size(); }
  const SeriesSample& at(std::size_t k) const {
    return k < chunks.size() * kChunk ? (*chunks[k / kChunk])[k % kChunk] : tail[k - chunks.size() * kChunk];
  }
};

enum class EngineState { empty, preparing, paused, running, failed };
const char* to_string(EngineState s);

struct Frame {
  std::uint64_t seq = 0;     // grows with every publish
  std::uint64_t run = 0;     // changes when a new sample or checkpoint replaces the run
  EngineState state = EngineState::empty;
  bool has_snapshot = false;
  Snapshot snapshot;
  History history;
  Scene scene;               // the scene as applied
  double period = 0.0;       // T0, s
  double prep_time_ts = 0.0; // preparation progress, t_s
  long long step_in_cycle = 0, steps_per_cycle = 0;
  std::int64_t total_steps = 0;
  double steps_per_s = 0.0;
  double dt = 0.0, dt_bound = 0.0;  // the time step and its stability bound, s
  int series_per_cycle = 0;
  Regime regime;             // the regime rule over the cycles so far
  PackingState packing;      // solid fraction and coordination now (with and without rattlers)
  std::string message;       // the last error or notice, for the status bar
  std::uint64_t message_seq = 0;
};

struct Command {
  enum Kind {
    new_sample,       // scene: build and prepare a new sample
    set_scene,        // scene: live parameter change (Simulation::update_scene)
    run,
    pause,
    step,             // one time step
    cycle,            // run to the end of the current cycle, then pause
    save_checkpoint,  // path
    load_checkpoint,  // path (series.csv beside it is read for the plots)
    set_speed,        // value: steps per second, 0 = as fast as possible
    quit
  };
  Kind kind = run;
  Scene scene;
  std::string path;
  double value = 0.0;
};

class EngineThread {
 public:
  // lock: shared with a second engine (compare mode), this one its `side` (0 or 1).
  explicit EngineThread(PhaseLock* lock = nullptr, int side = 0);
  ~EngineThread();  // quits and joins
  EngineThread(const EngineThread&) = delete;
  EngineThread& operator=(const EngineThread&) = delete;

  void send(Command c) { commands_.push(std::move(c)); }
  // UI side: true when a newer frame arrived; frame() is the newest taken.
  bool poll() { return frames_.acquire(); }
  const Frame& frame() const { return frames_.front(); }

 private:
  struct Worker;
  CommandQueue<Command> commands_;
  TripleBuffer<Frame> frames_;
  std::unique_ptr<Worker> worker_;
  std::thread thread_;
};

}  // namespace ratchet::viewer
