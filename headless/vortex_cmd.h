// `ratchet vortex RUN_DIR`: the vortex cells of a finished (or stopped) run
// found again from its saved per-cycle displacement fields
// (fields/displacement_NNNNNN.csv, written when output.fields is on), with
// other detection or tracking parameters than the run used. How long cells
// live depends on the coarse-graining width and the threshold: this is how
// to measure that dependence without rerunning the physics.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ratchet {

struct VortexCmdOptions {
  std::string dir;            // the run directory
  std::string out;            // default DIR/vortex_k<kernel>_t<threshold>
  double spacing = 0.0;       // grid spacing in mean disk spacings (0: one)
  double kernel = 0.0;        // coarse-graining width in mean disk spacings (0: the grid spacing)
  double threshold = 0.2;     // Okubo-Weiss: W < -threshold sd(W)
  int min_nodes = 3;
  double max_jump = 1.0;      // tracking: centroid jump / larger radius
  bool quiet = false;
};

CLI::App* add_vortex_command(CLI::App& app, VortexCmdOptions& o);
int run_vortex_cmd(const VortexCmdOptions& o);

}  // namespace ratchet
