#include "snapshot_cmd.h"

#include "cli_args.h"
#include "exit_codes.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "osmesa_context.h"
#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

namespace fs = std::filesystem;

namespace ratchet {

namespace {

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void say(const char* what, double v) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    std::fprintf(stderr, what, v);
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void run_cycles(Simulation& sim, int cycles, std::vector<SeriesSample>& series, bool quiet) {
  sim.set_series_sink([&](const SeriesSample& s) { series.push_back(s); });
  Progress progress(quiet);
  const int target = sim.cycle() + cycles;
  while (sim.cycle() < target) {
    sim.run_cycle();
    progress.say("snapshot: cycle %.0f done\n", sim.cycle());
  }
  sim.set_series_sink({});
}

}  // namespace

void parse_size(const std::string& s, int& w, int& h) {
  long a = 0, b = 0;
  char x = 0, rest = 0;
  const int n = std::sscanf(s.c_str(), "%ld%c%ld%c", &a, &x, &b, &rest);
  if (n == 1) b = a;
  else if (!(n == 3 && (x == 'x' || x == 'X')))
    throw std::invalid_argument("--size '" + s + "': expected WxH (e.g. 1024x768) or N for NxN");
  const long lo = OsmesaContext::kMinSide, hi = OsmesaContext::kMaxSide;
  if (a < lo || b < lo || a > hi || b > hi)
    throw std::invalid_argument("--size " + std::to_string(a) + "x" + std::to_string(b) +
                                ": each side must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                                " pixels");
  w = static_cast<int>(a);
  h = static_cast<int>(b);
}

void check_view_size(SnapshotView view, int w, int h, const std::string& option) {
  constexpr int kMinW = 960, kMinH = 600;
  if (view == SnapshotView::dashboard && (w < kMinW || h < kMinH))
    throw std::invalid_argument(option + " " + std::to_string(w) + "x" + std::to_string(h) +
                                " is too small for the dashboard, which needs at least " + std::to_string(kMinW) +
                                "x" + std::to_string(kMinH) + " pixels; give a larger size, or a single view");
}

ViewData load_view_data(const SnapshotOptions& o, const ViewNeeds& need) {
  const run_dir::Input input = run_dir::resolve_input(o.input);
  const std::string& path = input.path;
  ViewData d;
  if (input.kind == run_dir::Input::Kind::scene) {
    Scene scene = load_scene(path);
    for (const auto& a : o.sets) apply_override(scene, a);
    // The vortex view needs the per-cycle displacements, the embedded view the contact picture.
    scene.output.fields |= need.fields;
    scene.output.contact_displacements |= need.contact_displacements;
    validate(scene);
    Simulation sim(scene);
    if (!o.quiet)
      std::fprintf(stderr, "snapshot: preparing %s (%d disks) at P0, then %d cycle(s)\n", scene.name.c_str(),
                   scene.particles.count, o.cycles);
    Progress progress(o.quiet);
    sim.prepare([&](double t) {
      progress.say("snapshot: %.0f t_s of isotropic compression\n", t);
      return true;
    });
    run_cycles(sim, o.cycles, d.series, o.quiet);
    d.snapshot = sim.snapshot(true);
    d.cycles = sim.cycles();
    d.period = sim.scene().loading.t0 * sim.scales().t_s;
    d.title = sim.scene().name;
    return d;
  }
  Simulation sim = load_checkpoint_input(path);
  const fs::path csv = fs::path(path).parent_path() / run_dir::kSeries;
  if (fs::exists(csv)) d.series = run_dir::read_series(csv.string(), sim.time());
  const bool add_fields = need.fields && !sim.scene().output.fields;
  const bool add_contacts = need.contact_displacements && !sim.scene().output.contact_displacements;
  if (!o.sets.empty() || (o.cycles > 0 && (add_fields || add_contacts))) {
    Scene scene = sim.scene();
    for (const auto& a : o.sets) apply_override(scene, a);
    if (o.cycles > 0) {
      scene.output.fields |= need.fields;
      scene.output.contact_displacements |= need.contact_displacements;
    }
    sim.update_scene(scene);
  }
  run_cycles(sim, o.cycles, d.series, o.quiet);
  d.snapshot = sim.snapshot(true);
  d.cycles = sim.cycles();
  d.period = sim.scene().loading.t0 * sim.scales().t_s;
  d.title = sim.scene().name;
  return d;
}

CLI::App* add_snapshot_command(CLI::App& app, SnapshotOptions& o) {
  auto* s = app.add_subcommand("snapshot", "render a picture of a scene, checkpoint or run directory (no display)");
  s->add_option("input", o.input, "scene file or shipped name (prepared, then --cycles), checkpoint file, or run dir")
      ->required();
  s->add_option("--cycles", o.cycles, "loading cycles to run first (default 0)")->check(whole_number(0, 100000000));
  s->add_option("--view", o.view, view_names(" | ") + " (default disks)");
  s->add_option("--color", o.color, "disk colour: radius | rotation | coordination | displacement | vorticity | uniform");
  s->add_option("--size", o.size, "image size WxH in pixels (default 1024x1024)");
  s->add_option("--magnification", o.magnification, "vortex arrow length / displacement (default: automatic)")
      ->check(real_at_least(0));
  s->add_option("--set", o.sets, "override a scene key: section.key=value")->take_all();
  s->add_option("--out", o.out, "PNG file to write")->required();
  s->add_flag("--quiet", o.quiet, "no progress messages");
  s->add_option("--compare", o.compare,
                "KEY=VALUE: the scene prepared once and run twice, A as it is and B with this key, drawn side by "
                "side in a scene view (docs/outputs.md#compare)");
  s->add_flag("--difference", o.difference,
              "with --compare: draw the displacement of B minus A since the start in the vortex view instead");
  return s;
}

int run_snapshot(const SnapshotOptions& o) {
  SnapshotView view;
  if (!parse_view(o.view, view)) {
    std::fprintf(stderr, "error: --view '%s': expected one of %s\n", o.view.c_str(), view_names().c_str());
    return 2;
  }
  draw::DrawParams params = default_params(view);
  if (!o.color.empty() && !draw::parse_color_field(o.color, params.color)) {
    std::fprintf(stderr, "error: --color '%s': expected radius, rotation, coordination, displacement, vorticity or uniform\n",
                 o.color.c_str());
    return 2;
  }
  params.vortex_magnification = o.magnification;
  int w = 0, h = 0;
  try {
    parse_size(o.size, w, h);
    check_view_size(view, w, h, "--size");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return with_exit_codes([&] {
    // Everything that can fail cheaply fails before a long preparation.
    check_writable(o.out);
    { OsmesaContext probe(OsmesaContext::kMinSide, OsmesaContext::kMinSide); }
    if (o.difference && o.compare.empty())
      throw std::invalid_argument("--difference needs --compare KEY=VALUE: the difference of which two runs?");
    if (!o.compare.empty() && !o.difference && !is_scene_view(view))
      throw std::invalid_argument("--compare draws two scene views side by side (disks, contacts, embedded, vortex, "
                                  "ratchet), not --view " + o.view + "; both runs' curves: `ratchet run SCENE "
                                  "--compare KEY=VALUE` writes compare.csv");
    const ViewNeeds need = view_needs(o.difference ? SnapshotView::vortex : view, params);
    ViewData data;
    ComparePair pair;
    if (o.compare.empty()) {
      data = load_view_data(o, need);
    } else {
      pair = load_compare_pair(o, need);
      data = o.difference ? difference_view(pair, o.compare) : pair.a;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const RenderedImage img =
        o.compare.empty() || o.difference
            ? render_offscreen(data, o.difference ? SnapshotView::vortex
                                                  : view, w, h, o.difference ? default_params(SnapshotView::vortex) : params)
            : render_pair_offscreen(pair.a, pair.b, view, w, h, params);
    const auto t1 = std::chrono::steady_clock::now();
    write_png(o.out, img.width, img.height, img.rgb);
    const auto t2 = std::chrono::steady_clock::now();
    auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    if (!o.quiet)
      std::fprintf(stderr, "wrote %s (%dx%d, %s view, cycle %d, %zu disks, %.3f s = render %.3f s + PNG %.3f s, on %s)\n",
                   o.out.c_str(), w, h, to_string(view), data.snapshot.cycle, data.snapshot.x.size(), secs(t0, t2),
                   secs(t0, t1), secs(t1, t2), img.gl_renderer.c_str());
    if (need.fields && data.snapshot.dx.empty())
      std::fprintf(stderr,
                   "note: the input has no per-cycle displacement field; run with --set output.fields=true, or give "
                   "--cycles 1 or more\n");
    if (need.contact_displacements && data.snapshot.embedded.empty())
      std::fprintf(stderr,
                   "note: the input has no contact picture; run with --set output.contact_displacements=true, or "
                   "give --cycles 1 or more\n");
    return 0;
  });
}

int snapshot_main(int argc, char** argv) {
  CLI::App app{"ratchet snapshot"};
  SnapshotOptions o;
  CLI::App* s = add_snapshot_command(app, o);
  // Parse "snapshot <args...>" through the subcommand so that help and
  // messages are the same as when wired into the main program.
  std::vector<std::string> args;
  args.reserve(static_cast<std::size_t>(argc));
  for (int k = argc - 1; k >= 1; --k) args.emplace_back(argv[k]);
  args.emplace_back("snapshot");
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return parse_error_exit(app, e);
  }
  (void)s;
  return run_snapshot(o);
}

}  // namespace ratchet
