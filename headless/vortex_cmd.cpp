#include "vortex_cmd.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli_args.h"
#include "exit_codes.h"
#include "ratchet/run_dir.h"
#include "run_vortex.h"

namespace fs = std::filesystem;

namespace ratchet {
namespace {

// Columns of a CSV file by name; throws with the file's name on a bad row.
run_dir::Columns read_columns(const fs::path& p) { return run_dir::read_columns(p.string()); }

std::string tag(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

CLI::App* add_vortex_command(CLI::App& app, VortexCmdOptions& o) {
  auto* c = app.add_subcommand("vortex", "find and track the vortex cells of a run again, with other parameters");
  c->add_option("dir", o.dir, "run directory (made with output.fields on)")->required();
  c->add_option("--out", o.out, "output directory (default DIR/vortex_k<kernel>_t<threshold>)");
  c->add_option("--spacing", o.spacing, "grid spacing in mean disk spacings (default 1)")->check(real_at_least(0));
  c->add_option("--kernel", o.kernel, "coarse-graining width in mean disk spacings (default: the grid spacing)")
      ->check(real_at_least(0));
  c->add_option("--threshold", o.threshold, "Okubo-Weiss threshold k: cells where W < -k sd(W) (default 0.2)")
      ->check(real_at_least(0));
  c->add_option("--min-nodes", o.min_nodes, "smallest cell, in grid nodes (default 3)")
      ->check(whole_number(1, 100000000));
  c->add_option("--max-jump", o.max_jump, "tracking: largest centroid jump per cycle / the larger radius (default 1)")
      ->check(real_at_least(0, true));
  c->add_flag("--quiet", o.quiet, "no summary on stdout");
  return c;
}

int run_vortex_cmd(const VortexCmdOptions& o) {
  return with_exit_codes([&]() -> int {
    const fs::path dir = o.dir;
    if (!fs::exists(dir / run_dir::kCheckpoint) || !fs::exists(dir / run_dir::kCycles))
      throw std::invalid_argument("'" + dir.string() + "' is not a run directory (no checkpoint.bin or cycles.csv)");
    // The box at each cycle's end, from the strains: L_k = L_k0 (1 - eps_k).
    const Simulation sim = load_checkpoint_input((dir / run_dir::kCheckpoint).string());
    const double L10 = sim.loading_box(0), L20 = sim.loading_box(1);
    if (!(L10 > 0 && L20 > 0)) throw std::invalid_argument("'" + dir.string() + "' has not started cyclic loading");
    const auto cyc = read_columns(dir / run_dir::kCycles);
    // The boxes exactly as the run saw them (its vortex.csv), when it has them;
    // else from L_k0 and the strains (the same to the last bits or so).
    std::map<int, std::pair<double, double>> boxes;
    if (fs::exists(dir / "vortex.csv")) {
      const auto v = read_columns(dir / "vortex.csv");
      if (v.count("box_w") && v.count("box_h") && v.count("cycle"))
        for (std::size_t k = 0; k < v.at("cycle").size(); ++k)
          boxes[static_cast<int>(v.at("cycle")[k])] = {v.at("box_w")[k], v.at("box_h")[k]};
    }
    for (const char* k : {"cycle", "eps1", "eps2"})
      if (!cyc.count(k)) throw std::invalid_argument("'" + (dir / "cycles.csv").string() + "' has no column " + k);
    VortexParams vp;
    vp.okubo_weiss_k = o.threshold;
    vp.min_nodes = o.min_nodes;
    VortexTrackParams tp;
    tp.max_jump = o.max_jump;
    const fs::path out = o.out.empty() ? dir / ("vortex_k" + tag(o.kernel) + "_t" + tag(o.threshold)) : fs::path(o.out);
    if (fs::equivalent(fs::absolute(out), fs::absolute(dir)))
      throw std::invalid_argument("--out is the run directory: its own vortex files would be overwritten; give another");
    fs::create_directories(out);
    RunVortex rv;
    rv.set_params(vp, tp);
    rv.create(out.string(), sim.scene().analysis.persistence_lags);
    int found = 0;
    bool without_rattlers = false;
    for (std::size_t k = 0; k < cyc.at("cycle").size(); ++k) {
      const int c = static_cast<int>(cyc.at("cycle")[k]);
      char name[64];
      std::snprintf(name, sizeof name, "displacement_%06d.csv", c);
      const fs::path f = dir / "fields" / name;
      if (!fs::exists(f)) continue;
      const DisplacementField d = read_displacement_field(f.string());
      if (!d.has_rattlers) without_rattlers = true;
      const auto box = boxes.find(c);
      const double w = box != boxes.end() ? box->second.first : L10 * (1.0 - cyc.at("eps1")[k]);
      const double h = box != boxes.end() ? box->second.second : L20 * (1.0 - cyc.at("eps2")[k]);
      // Spacing and kernel are given in mean spacings of this cycle's box.
      const double a = std::sqrt(w * h / static_cast<double>(d.x.size()));
      rv.set_spacing(o.spacing * a, o.kernel * a);
      rv.cycle(c, d.x, d.y, d.dx, d.dy, w, h, d.rattler);
      ++found;
    }
    if (found == 0)
      throw std::invalid_argument("'" + dir.string() + "' has no fields/displacement_NNNNNN.csv: run it with " +
                                  "--set output.fields=true");
    if (without_rattlers)
      std::fprintf(stderr, "note: some displacement files have no rattler column (written before rattlers were "
                           "recorded): all their disks were used\n");
    const auto s = rv.summary();
    if (!o.quiet)
      std::printf("%d cycles re-analysed (kernel %s, threshold %s): %.2f cells per cycle, %d tracked, lifetime mean %.2f, "
                  "median %d, longest %d cycles (rattlers left out)\nwritten: "
                  "%s/{vortex.csv,vortex_lives.csv,persistence.csv,fields/cells_NNNNNN.csv}\n",
                  found, o.kernel > 0 ? (tag(o.kernel) + " spacings").c_str() : "= grid spacing", tag(o.threshold).c_str(),
                  s["mean_cells_per_cycle"].get<double>(), s["cells_tracked"].get<int>(),
                  s["mean_lifetime"].get<double>(), s["median_lifetime"].get<int>(), s["max_lifetime"].get<int>(),
                  out.string().c_str());
    std::ofstream(out / "summary.json") << s.dump(2) << "\n";
    return 0;
  });
}

}  // namespace ratchet
