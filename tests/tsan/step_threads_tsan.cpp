// The threaded step (world.cpp, on the team of step_team.h) on a dense
// packing, forced on for every step (min_pairs = 0), under ThreadSanitizer:
// any data race is a TSan report (and, with halt_on_error, a failure). The threaded
// run must also end in the serial run's exact state.
#include <cstdio>

#include "ratchet/simulation.h"

using namespace ratchet;

int main() {
  Scene s;
  s.name = "tsan";
  s.particles.count = 400;
  s.particles.seed = 1;
  s.particles.packing = RATCHET_SOURCE_DIR "/assets/packings/n400.xyr";
  s.contact.k_n = 2.0e6;
  s.contact.kt_over_kn = 0.33;
  s.contact.mu = 0.1;
  s.contact.inv_gamma_n = 400;
  s.contact.inv_gamma_t = 80;
  s.loading.p0 = 6.0e-4;
  s.loading.delta_sigma = 0.2;
  s.loading.t0 = 100;
  Simulation serial(s), threaded(s);
  serial.set_threads(1);
  threaded.set_threads(2, /*min_pairs=*/0);
  serial.skip_preparation();
  threaded.skip_preparation();
  long long contacts = 0;
  for (int k = 0; k < 400; ++k) {
    serial.step();
    threaded.step();
  }
  for (const auto& c : threaded.snapshot(true).contacts) contacts += c.j >= 0;
  const bool same = serial.state_hash() == threaded.state_hash();
  std::printf("%d steps on 2 threads, %lld disk-disk contacts at the end: state %s the serial run's\n", 400, contacts,
              same ? "equals" : "DIFFERS FROM");
  // Preparation: the threaded step's drag branch, and rebuilds shared out
  // as a gas of 60 disks compresses.
  Scene g;
  g.name = "tsan-prep";
  g.particles.count = 60;
  Simulation gs(g), gt(g);
  gt.set_threads(2, /*min_pairs=*/0);
  gs.prepare();
  gt.prepare();
  const bool same_prep = gs.state_hash() == gt.state_hash();
  std::printf("preparation of 60 disks on 2 threads, %lld rebuilds: state %s the serial run's\n",
              static_cast<long long>(gt.contact_rebuilds()), same_prep ? "equals" : "DIFFERS FROM");
  return same && same_prep && contacts > 0 ? 0 : 1;
}
