// Simulation: a scene run through the protocol of docs/model.md §7 (generation,
// isotropic compression to rest at P0, cyclic loading of sigma2) with the
// measurements of §6. Single-threaded from the caller's point of view; the
// viewer runs it in a worker thread and reads it through snapshot().
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ratchet/records.h"
#include "ratchet/scene.h"
#include "ratchet/snapshot.h"

namespace ratchet {

// A failure of the run itself (NaN, blow-up, no rest reached): what() names
// the disk, the step and the quantity.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The time scales of a scene, computed before anything runs.
struct TimeScales {
  double t_s = 0.0;        // sqrt(mean disk mass / k_n), s
  double dt_bound = 0.0;   // stability bound of the chosen integrator, s
  double dt = 0.0;         // the step used (<= dt_bound), s
  long long steps_per_cycle = 0;
  double omega_max = 0.0;  // fastest two-body mode, 1/s (docs/model.md)
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Without building anything heavier than the radii; throws std::invalid_argument
  // for a time step above the stability bound.
  static TimeScales time_scales(const Scene& scene);

  const Scene& scene() const { return scene_; }
  const TimeScales& scales() const { return scales_; }

  // Isotropic compression to rest at P0 (documented criteria). `progress`
  // gets the elapsed preparation time in t_s; returning false aborts.
  void prepare(const std::function<bool(double)>& progress = {});
  bool prepared() const;
  // The packing now: solid fraction, coordination with and without rattlers,
  // mean overlap; and as it was when cyclic loading began.
  PackingState packing_state() const;
  const PackingState& prepared_state() const;
  // Starts cyclic loading from the packing as it is (no compression): for
  // benchmarks and hand-built verification scenes.
  void skip_preparation();
  // One time step of cyclic loading (requires prepare()). Returns true when
  // the step finished a cycle; the new record is then cycles().back().
  bool step();
  // Runs to the end of the current cycle.
  void run_cycle();
  int cycle() const;                        // completed cycles
  long long step_in_cycle() const;
  // The box side L_k0 at the start of cyclic loading (k = 0: L1, 1: L2), the
  // reference of the strains eps_k = (L_k0 - L_k) / L_k0; 0 before it.
  double loading_box(int k) const;
  double time() const;                      // s since cyclic loading began
  const std::vector<CycleRecord>& cycles() const;
  Regime regime() const;

  // Called for every series sample (series_per_cycle per cycle).
  void set_series_sink(std::function<void(const SeriesSample&)> sink);
  SeriesSample sample() const;              // the current state as a series sample
  Snapshot snapshot(bool with_contacts = true) const;
  // Last completed cycle's embedded-point displacements (output.contact_displacements).
  const std::vector<EmbeddedContactDisplacement>& contact_displacements() const;

  // Live parameter changes (viewer): applied between steps. Changing what the
  // physics cannot take live (particle count, radii, seed) throws.
  void update_scene(const Scene& scene);

  // Bit-exact checkpoints. `meta` is carried through untouched (the CLI stores
  // its output file sizes there).
  void save_checkpoint(const std::string& path, const std::map<std::string, std::int64_t>& meta = {}) const;
  // Throws std::runtime_error naming the file and the problem for anything but
  // a complete checkpoint of this version: a loaded Simulation is whole.
  static Simulation load_checkpoint(const std::string& path, std::map<std::string, std::int64_t>* meta = nullptr);
  // The same from the file's bytes; `origin` starts the messages (fuzzing, tests).
  static Simulation load_checkpoint_data(const std::string& bytes, const std::string& origin,
                                         std::map<std::string, std::int64_t>* meta = nullptr);

  // The engine's internal order of the disks (integration.disk_order): the
  // input index of each internal disk. Everything above speaks input order;
  // this is for tests and benchmarks.
  const std::vector<int>& disk_ids() const;

  // A hash of the complete dynamic state (in the internal order), for determinism checks.
  std::uint64_t state_hash() const;
  std::int64_t total_steps() const;
  std::int64_t contact_rebuilds() const;
  // Candidate pairs and wall contacts holding a tangential history (soak: must stay bounded).
  std::size_t contact_history_size() const;
  int threads() const;
  // How the step's threads (one in a serial run) spent the steps timed
  // since the last reset (steps without a rebuild; in clock ticks, the
  // time-stamp counter where there is one): each member's share of the
  // pairs now (empty in a serial run), its work per step (its waits left
  // out) and that work's three phases (the predictor with the list's
  // staleness scan; the pair forces with the walls'; the corrector with the
  // shared disks' sums and the run checks' scan), and a step's whole time
  // (in the team). 1 - the sum of the works / (threads x step) is the time
  // the members stood idle at barriers and the run's end. For `ratchet bench`.
  struct TeamTimes {
    std::vector<double> shares, work_per_step;
    std::vector<std::array<double, 3>> phases_per_step;
    double step = 0.0;
    std::int64_t steps = 0;
  };
  TeamTimes team_times() const;
  void reset_team_times();
  // min_pairs: the smallest contact list run in parallel (tests set 0 to
  // exercise the threaded path on small packings).
  void set_threads(int threads, int min_pairs = 2048);

  struct Impl;

 private:
  Simulation();
  void begin_loading();
  void adopt_prepared();
  void prepare_to_solid_fraction(const std::function<bool(double)>& progress);
  Scene scene_;
  TimeScales scales_;
  std::unique_ptr<Impl> impl_;
};

// Reads "x y r" packing text (an optional first line "box Lx Ly"): the format
// of bench/lammps/run.sh and of assets/packings.
struct PackingFile {
  double box_w = 0.0, box_h = 0.0;
  std::vector<double> x, y, r;
};
PackingFile read_packing(const std::string& path);
// Whether the file starts with a checkpoint's magic (a scene, packing or
// run argument is told from a checkpoint by it).
bool is_checkpoint(const std::string& path);
// The same from the file's text; `origin` names it in messages.
PackingFile read_packing_text(const std::string& text, const std::string& origin);
void write_packing(const std::string& path, const Snapshot& snapshot);

}  // namespace ratchet
