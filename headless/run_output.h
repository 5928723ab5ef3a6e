// The files of a run directory: scene.json, series.csv, cycles.csv,
// summary.json, checkpoint.bin, and on request vtk/ and fields/. Rows are
// flushed at each cycle's end; the checkpoint records how long the CSV files
// were, so that resume cuts them back to exactly that and appends.
#pragma once

#include <cstdio>
#include <map>
#include <string>

#include "ratchet/simulation.h"
#include "run_vortex.h"

namespace ratchet {

class RunOutput {
 public:
  // Both lock DIR/.lock for as long as the output lives: a second process
  // that would write the same run directory (a second `run`, `resume` or
  // sweep) is refused with std::invalid_argument instead of interleaving its
  // rows and checkpoints with this one's. A sweep locks a run before it starts
  // its process and hands the lock down (RATCHET_LOCK_FD): the same lock.
  static RunOutput create(const std::string& dir, const Simulation& sim, bool force);
  static RunOutput reopen(const std::string& dir);
  RunOutput(RunOutput&&) noexcept;
  ~RunOutput();

  void prepared(const Simulation& sim);          // checkpoint at cycle 0
  void series(const SeriesSample& s);
  void cycle(const CycleRecord& c);
  void checkpoint(const Simulation& sim);
  void vtk(const Simulation& sim);
  void fields(const Simulation& sim);
  void summary(const Simulation& sim, double steps_per_s, const std::string& status);
  // The run's files cut back to the checkpoint; `records`: the cycles it
  // holds. A cycles.csv an earlier version wrote gains today's columns (nan
  // in its old rows).
  void truncate_to(const std::map<std::string, std::int64_t>& meta, int persistence_lags, std::size_t records);

  const std::string& dir() const { return dir_; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint.bin"; }

 private:
  RunOutput() = default;
  void open_appending();
  void flush();
  std::string dir_;
  std::FILE* series_ = nullptr;
  std::FILE* cycles_ = nullptr;
  int lock_fd_ = -1;  // DIR/.lock, flock-ed
  double wall_start_ = 0.0;
  double cpu_start_ = 0.0;  // the process CPU time when wall_start_ was taken
  RunVortex vortex_;  // output.fields: vortex cells and their tracking
};

std::string format_duration(double seconds);
// Times `repeats` stretches of `steps` steps after `warmup` untimed ones.
int run_bench(const Scene& scene, int steps, int repeats, int warmup);

}  // namespace ratchet
