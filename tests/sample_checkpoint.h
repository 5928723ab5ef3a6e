// The bytes of a small checkpoint for the tests of damaged inputs (engine
// and CLI): 30 disks a few steps into their first cycle, no preparation.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "ratchet/simulation.h"
#include "test_util.h"

namespace ratchet::test {

inline std::string checkpoint_bytes() {
  static const std::string bytes = [] {
    Scene s;
    s.name = "reliability";
    s.particles.count = 30;
    s.loading.t0 = 50;
    s.analysis.samples_per_cycle = 20;
    s.output.series_per_cycle = 10;
    s.output.fields = true;
    s.output.contact_displacements = true;
    Simulation sim(s);
    sim.skip_preparation();
    for (int k = 0; k < 37; ++k) sim.step();
    // One file per process: ctest runs each test of this suite in its own
    // process, concurrently, and they must not write over each other.
    const std::string path =
        ::testing::TempDir() + "/ratchet_reliability_" + std::to_string(::getpid()) + ".ckpt";
    sim.save_checkpoint(path, {{"cycles.csv.bytes", 12}});
    std::string out = slurp(path);
    std::filesystem::remove(path);
    return out;
  }();
  return bytes;
}

}  // namespace ratchet::test
