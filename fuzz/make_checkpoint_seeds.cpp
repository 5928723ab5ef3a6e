// Writes the checkpoint seeds of fuzz/corpus/checkpoint/: small states in the
// situations the reader must restore (before loading, mid-cycle with fields
// and embedded contacts, after a cycle, Verlet), each without its trailing
// checksum (fuzz_checkpoint appends it). Rerun after a format change:
//   build-fuzz/make_checkpoint_seeds fuzz/corpus/checkpoint
// keeping the previous seeds under a prefix (format1_*: the disks in input
// order, without ids) while the reader still reads that format.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ratchet/simulation.h"

using namespace ratchet;

static void write_seed(const Simulation& sim, const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name + ".ckpt";
  sim.save_checkpoint(path, {{"cycles.csv.bytes", 100}, {"series.csv.bytes", 200}});
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  const std::string bytes = s.str();
  std::filesystem::remove(path);
  std::ofstream(dir + "/" + name, std::ios::binary) << bytes.substr(0, bytes.size() - 8);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_checkpoint_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir);
  Scene s;
  s.name = "seed";
  s.particles.count = 6;
  s.loading.t0 = 20;
  s.analysis.samples_per_cycle = 16;
  s.output.series_per_cycle = 16;
  {
    Simulation sim(s);
    write_seed(sim, dir, "unprepared");
    sim.skip_preparation();
    write_seed(sim, dir, "loading_start");
  }
  s.output.fields = true;
  s.output.contact_displacements = true;
  {
    Simulation sim(s);
    sim.skip_preparation();
    for (int k = 0; k < 40; ++k) sim.step();
    write_seed(sim, dir, "mid_cycle_fields");
    sim.run_cycle();
    write_seed(sim, dir, "one_cycle");
  }
  s.integration.integrator = Integrator::verlet;
  s.contact.tangential = TangentialLaw::objective;
  {
    Simulation sim(s);
    sim.skip_preparation();
    for (int k = 0; k < 25; ++k) sim.step();
    write_seed(sim, dir, "verlet_objective");
  }
  return 0;
}
