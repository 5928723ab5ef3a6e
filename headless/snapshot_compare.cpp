// ratchet snapshot SCENE --compare KEY=VALUE: the scene prepared once, run
// twice from that sample (A as it is, B with KEY=VALUE), drawn side by side
// in one scene view, or with --difference the displacement of B minus A
// since the start (both start from the same positions) in the vortex view:
// its non-affine part as arrows, its vorticity and cells.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "compare_scene.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "snapshot_cmd.h"

namespace fs = std::filesystem;

namespace ratchet {

namespace {

ViewData run_from(const Scene& s, int cycles, const std::string& title) {
  Simulation sim(s);
  sim.prepare();
  ViewData d;
  sim.set_series_sink([&](const SeriesSample& x) { d.series.push_back(x); });
  for (int k = 0; k < cycles; ++k) sim.run_cycle();
  sim.set_series_sink({});
  d.snapshot = sim.snapshot(true);
  d.cycles = sim.cycles();
  d.period = s.loading.t0 * sim.scales().t_s;
  d.title = title;
  return d;
}

}  // namespace

ComparePair load_compare_pair(const SnapshotOptions& o, const ViewNeeds& need) {
  std::string path = o.input;
  if (!fs::exists(path)) path = find_scene(path);
  if (!looks_like_scene_text(path))
    throw std::invalid_argument("--compare: '" + o.input + "' is not a scene; the pair is made from a scene "
                                "(prepared once, then run twice): give a scene file or a shipped scene's name");
  Scene a = load_scene(path);
  for (const auto& s : o.sets) apply_override(a, s);
  a.output.fields |= need.fields;
  a.output.contact_displacements |= need.contact_displacements;
  validate(a);
  Scene b = compare_scene(a, o.compare);
  Simulation::time_scales(b);  // B's time step against its bound, before the preparation
  std::string sample = a.particles.packing;
  std::string temp;
  if (a.prep.start != PrepStart::as_prepared) {
    temp = (fs::temp_directory_path() / ("ratchet_snapshot_pair_" + std::to_string(getpid()) + ".ckpt")).string();
    if (!o.quiet) std::fprintf(stderr, "snapshot: preparing %s once, then %d cycle(s) of A and of B\n", a.name.c_str(), o.cycles);
    Simulation prep(a);
    prep.prepare();
    prep.save_checkpoint(temp);
    sample = temp;
  }
  ComparePair p;
  try {
    for (Scene* s : {&a, &b}) {
      s->particles.packing = sample;
      s->prep.start = PrepStart::as_prepared;
    }
    p.a = run_from(a, o.cycles, "A: " + a.name);
    p.b = run_from(b, o.cycles, "B: " + o.compare);
  } catch (...) {
    if (!temp.empty()) fs::remove(temp);
    throw;
  }
  if (!temp.empty()) fs::remove(temp);
  return p;
}

ViewData difference_view(const ComparePair& p, const std::string& assignment) {
  ViewData d = p.a;
  const Snapshot &a = p.a.snapshot, &b = p.b.snapshot;
  d.snapshot.dx.resize(a.x.size());
  d.snapshot.dy.resize(a.x.size());
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    d.snapshot.dx[k] = b.x[k] - a.x[k];
    d.snapshot.dy[k] = b.y[k] - a.y[k];
  }
  // Left out where either run had a rattler in its last cycle.
  if (a.rattler.size() == a.x.size() && b.rattler.size() == a.x.size())
    for (std::size_t k = 0; k < a.x.size(); ++k) d.snapshot.rattler[k] = a.rattler[k] | b.rattler[k];
  d.snapshot.vortex.reset();
  d.title = "B - A since the start (B: " + assignment + ")";
  return d;
}

}  // namespace ratchet
