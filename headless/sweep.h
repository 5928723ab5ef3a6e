// `ratchet sweep SWEEP --out DIR [--jobs K]`: a sweep file (docs/sweeps.md)
// expanded into runs, executed as K parallel `ratchet run` child processes,
// resumable after a kill (finished runs are skipped, unfinished ones resume
// from their checkpoint), merged into DIR/table.csv and DIR/table.json.
// `--emit slurm` writes a job array and a collect step instead of running;
// `--collect` only merges; `--task I` runs run I alone (what an array task does).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ratchet/scene.h"

namespace CLI {
class App;
}

namespace ratchet {

struct SweepOptions {
  std::string file;          // sweep file (JSON, comments allowed)
  std::string out;           // sweep directory
  int jobs = 1;              // parallel runs
  std::string emit;          // "" or "slurm"
  bool collect = false;      // only merge the summaries
  int task = -1;             // run only this index
  bool quiet = false;
  bool dry_run = false;      // list the runs and exit
  std::vector<std::string> slurm_options;  // extra #SBATCH lines (e.g. --partition=short)
};

struct SweepRun {
  int index = 0;
  std::string name;               // runs/NNNN
  nlohmann::ordered_json params;  // the swept keys and their values for this run
  Scene scene;
};

struct Sweep {
  std::string name = "sweep";
  std::vector<std::string> keys;  // swept keys, in file order (table columns)
  std::vector<SweepRun> runs;
  nlohmann::ordered_json expanded;  // the sweep with its base scene inlined (written to DIR/sweep.json)
};

// Parses and expands; `origin` (the file name) prefixes messages, relative
// base scene paths are taken from `base_dir`. Throws SceneError naming the problem.
Sweep expand_sweep(const std::string& text, const std::string& origin, const std::string& base_dir,
                   const std::string& assets_dir);

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& opts);
int run_sweep(const SweepOptions& opts);

}  // namespace ratchet
