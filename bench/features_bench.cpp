// "Model only what a scene needs": what each optional measurement or
// feature costs when a scene asks for it, and that it costs nothing when it
// does not. Each benchmark runs whole loading cycles (the per-cycle features
// work at the cycles' ends) of the shipped `ratcheting` scene's 400-disk
// packing at rest, with the loading period shortened to ~2,000 steps. The
// baseline has every option off; bench/features.sh prints each case's median
// time as a ratio to it, all measured in one interleaved run.
//   build/bench/ratchet-features-bench --benchmark_repetitions=7 --benchmark_enable_random_interleaving=true
#include <benchmark/benchmark.h>

#include <string>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

namespace {

using ratchet::Scene;
using ratchet::Simulation;

struct Options {
  bool energy = false, fields = false, contact_displacements = false;
  double mu = -1.0, mu_wall = -1.0;  // < 0: the scene's
};

Scene scene_with(const Options& o) {
  Scene s = ratchet::load_scene(std::string(RATCHET_SOURCE_DIR) + "/assets/scenes/ratcheting.json");
  s.loading.t0 = 200.0;  // a short cycle: the cost per step is what is compared
  s.integration.threads = 1;
  s.output.energy = o.energy;
  s.output.fields = o.fields;
  s.output.contact_displacements = o.contact_displacements;
  if (o.mu >= 0) s.contact.mu = o.mu;
  if (o.mu_wall >= 0) s.contact.mu_wall = o.mu_wall;
  return s;
}

void run_cycles(benchmark::State& state, const Options& o) {
  Simulation sim(scene_with(o));
  sim.skip_preparation();  // the packing file is at rest already
  sim.run_cycle();         // warm: contact list, caches
  long long steps = 0;
  for (auto _ : state) {
    sim.run_cycle();
    steps += sim.scales().steps_per_cycle;
  }
  state.counters["ns_per_particle_step"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(sim.snapshot(false).x.size()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps_per_cycle"] = static_cast<double>(sim.scales().steps_per_cycle);
}

void BM_Baseline(benchmark::State& s) { run_cycles(s, {}); }
void BM_EnergyLedger(benchmark::State& s) { run_cycles(s, {.energy = true}); }
void BM_Fields(benchmark::State& s) { run_cycles(s, {.fields = true}); }
void BM_ContactDisplacements(benchmark::State& s) { run_cycles(s, {.contact_displacements = true}); }
void BM_AllOn(benchmark::State& s) { run_cycles(s, {.energy = true, .fields = true, .contact_displacements = true}); }
// mu = 0 everywhere: no tangential law and no rotational degrees of freedom.
void BM_Frictionless(benchmark::State& s) { run_cycles(s, {.mu = 0.0, .mu_wall = 0.0}); }
// The same, but a negligible wall friction keeps the rotations integrated
// (and the wall contacts' tangential law, a few dozen disks): what μ = 0
// would cost if rotations were not skipped.
void BM_FrictionlessWithRotations(benchmark::State& s) { run_cycles(s, {.mu = 0.0, .mu_wall = 1e-12}); }

BENCHMARK(BM_Baseline)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_EnergyLedger)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Fields)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_ContactDisplacements)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_AllOn)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Frictionless)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_FrictionlessWithRotations)->Unit(benchmark::kMillisecond)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
