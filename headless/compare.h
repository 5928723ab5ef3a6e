// `ratchet run --compare KEY=VALUE SCENE`: one prepared sample loaded twice,
// A under the scene and B under the scene with one key changed, and a table
// of the two side by side (docs/outputs.md#compare). The runs are ordinary
// run directories (DIR/A, DIR/B, resumable each); DIR/prepared.ckpt is the
// sample both start from (prep.start = as_prepared, docs/model.md §7.5).
#pragma once

#include <functional>
#include <string>

#include "compare_scene.h"
#include "ratchet/simulation.h"
#include "run_output.h"

namespace ratchet {

// Runs `sim` into `out` up to `cycles` cycles (the CLI's own loop): its exit status.
using CompareDrive = std::function<int(Simulation& sim, RunOutput& out, int cycles)>;

struct CompareOptions {
  std::string assignment;  // KEY=VALUE, as --set takes it
  std::string dir;         // the comparison's directory
  bool force = false;
  bool quiet = false;
};

int run_compare(const Scene& scene, const CompareOptions& opt, const CompareDrive& drive);
// DIR/compare.csv from DIR/A/cycles.csv and DIR/B/cycles.csv (the cycles both have).
void write_compare_table(const std::string& dir);

}  // namespace ratchet
