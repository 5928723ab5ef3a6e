// `ratchet snapshot SCENE|CHECKPOINT|RUN_DIR [--cycles N] [--view V] [--size WxH] --out FILE.png`:
// a picture of a run without a display (OSMesa), drawn by the viewer's renderer.
//
// Wiring into the ratchet CLI (headless/main.cpp), either
//   ratchet::SnapshotOptions snap_opts;
//   CLI::App* snap = ratchet::add_snapshot_command(app, snap_opts);
//   ... after CLI11_PARSE:  if (snap->parsed()) return ratchet::run_snapshot(snap_opts);
// or, before CLI11 parses anything:
//   if (argc > 1 && std::string(argv[1]) == "snapshot") return ratchet::snapshot_main(argc - 1, argv + 1);
// CMake: target_link_libraries(ratchet PRIVATE ratchet_headless_render)
#pragma once

#include <string>
#include <vector>

#include "snapshot_render.h"

namespace CLI {
class App;
}

namespace ratchet {

struct SnapshotOptions {
  std::string input;               // scene file, shipped scene name, checkpoint file or run directory
  std::vector<std::string> sets;   // --set section.key=value (scene; live keys for a checkpoint)
  int cycles = 0;                  // loading cycles to run before the picture
  std::string view = "disks";      // disks | contacts | vortex | loop | dashboard
  std::string color;               // disk colour field; empty: the view's default
  std::string size = "1024x1024";  // WxH, or N for NxN
  double magnification = 0.0;      // vortex arrows; 0: automatic
  std::string out;                 // FILE.png
  bool quiet = false;
  std::string compare;             // KEY=VALUE: the scene twice from one prepared sample (snapshot_compare.cpp)
  bool difference = false;         // with compare: B - A since the start instead of the pair
};

// Adds the "snapshot" subcommand with its options bound to `opts`.
CLI::App* add_snapshot_command(CLI::App& app, SnapshotOptions& opts);
// Runs it: prints errors to stderr; returns 0, 2 (bad arguments, scene), 3 (the run failed), 1 (other: no
// OSMesa, unwritable output, ...).
int run_snapshot(const SnapshotOptions& opts);
// The whole command from arguments (argv[0] is the command's name and ignored).
int snapshot_main(int argc, char** argv);

// The state and history the picture shows, from a scene (prepared, then
// `cycles` cycles), a checkpoint (plus the series.csv beside it, plus
// `cycles` more) or a run directory (its checkpoint.bin). Throws.
ViewData load_view_data(const SnapshotOptions& opts, const ViewNeeds& need);
// "800x600" or "800"; throws std::invalid_argument with a message.
void parse_size(const std::string& s, int& w, int& h);
// The dashboard needs 960x600 pixels to show the scene and seven plots whole
// (legends and titles are cut below that); throws naming `option` otherwise.
void check_view_size(SnapshotView view, int w, int h, const std::string& option);

// --compare: A (the scene) and B (the scene with KEY=VALUE) from one sample
// prepared once, each after --cycles cycles; their displacement difference.
struct ComparePair {
  ViewData a, b;
};
ComparePair load_compare_pair(const SnapshotOptions& opts, const ViewNeeds& need);
ViewData difference_view(const ComparePair& pair, const std::string& assignment);

}  // namespace ratchet
