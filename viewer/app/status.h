// What the status bar warns about, from the run's series alone (so that it
// can be tested without a window): a time step close to its stability bound,
// walls that do not hold their stress (ringing: too light or too little
// damping), and kinetic energy running away (an instability, or a collapse).
#pragma once

#include <string>
#include <vector>

#include "ratchet/records.h"

namespace ratchet::viewer {

struct StatusInputs {
  double dt = 0.0, dt_bound = 0.0;  // s
  double p0 = 0.0;                  // N/m
  int samples_per_cycle = 100;      // series samples per loading cycle
};

// Thresholds, chosen from the shipped scenes (docs/model.md): settled walls
// hold their stress to ~3e-4 P0 rms, so 5 % is unmistakably wrong; a
// quasi-static cycle changes the kinetic energy at a given phase by far less
// than 10x from one cycle to the next.
struct StatusThresholds {
  double dt_fraction = 0.9;       // warn above this fraction of the bound
  double wall_rms = 0.05;         // rms (sigma_wall - sigma) / P0 over the last cycle
  double kinetic_growth = 10.0;   // kinetic energy now / one cycle earlier at the same phase
};

std::vector<std::string> run_warnings(const std::vector<SeriesSample>& series, const StatusInputs& in,
                                      const StatusThresholds& th = {});

}  // namespace ratchet::viewer
