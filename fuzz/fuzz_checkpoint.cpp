// Checkpoint bytes. The input is a checkpoint without its trailing checksum:
// the harness appends the right one, so that mutations reach the decoder
// instead of stopping at the checksum (a bit flip in a real file is caught
// there; tests/test_reliability.cpp checks that). load_checkpoint_data must
// either return a Simulation that can be observed and stepped, or throw
// std::runtime_error / std::invalid_argument; nothing else, no crash.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "io/binary.h"
#include "ratchet/simulation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::uint64_t sum = ratchet::fnv1a(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  std::map<std::string, std::int64_t> meta;
  try {
    ratchet::Simulation sim = ratchet::Simulation::load_checkpoint_data(bytes, "fuzz", &meta);
    // Everything a resume or the viewer does with a loaded state.
    (void)sim.state_hash();
    (void)sim.snapshot(true);
    (void)sim.sample();
    (void)sim.regime();
    // Stepping is cheap for small samples in a box of their size: up to a
    // hundred steps, which reaches the end-of-cycle analysis when the step
    // counter is near it. (A box vastly larger than its disks is legal but
    // makes each contact rebuild fill a grid of up to 4096^2 cells: slow, not
    // wrong, and not what this target looks for.)
    const ratchet::Snapshot snap = sim.snapshot(false);
    double area = 0.0;
    for (double r : snap.r) area += 3.14159 * r * r;
    if (sim.prepared() && snap.r.size() <= 64 && snap.box_w * snap.box_h < 1e3 * area) {
      // A crafted state may blow up at once; check_state stops it at the next
      // sample, but the steps until then rebuild a grid stretched to its cap
      // (slow, not wrong): stop watching as soon as the box runs away.
      auto runaway = [&] {
        const ratchet::SeriesSample q = sim.sample();
        const ratchet::Snapshot b = sim.snapshot(false);
        return !(b.box_w > 1e-2 * snap.box_w && b.box_w < 1e2 * snap.box_w && b.box_h > 1e-2 * snap.box_h &&
                 b.box_h < 1e2 * snap.box_h) || !(q.kinetic < 1e300);
      };
      try {
        for (int k = 0; k < 100 && !runaway(); ++k)
          if (sim.step()) break;
      } catch (const ratchet::RunError&) {
      }
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
