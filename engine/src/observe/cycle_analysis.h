// The per-cycle measurements of docs/model.md §8.3-8.4 from the samples of one cycle,
// and the regime rule. Pure functions of their inputs: tested on synthetic loops.
#pragma once

#include <vector>

#include "ratchet/records.h"
#include "ratchet/regime.h"
#include "ratchet/scene.h"

namespace ratchet {

struct CycleSample {
  double q = 0.0;        // (sigma2 - sigma1) / P0 from the wall forces
  double gamma = 0.0;
  double sliding = 0.0;
};

struct CycleInput {
  std::vector<CycleSample> samples;  // S + 1 samples: the cycle's start, ..., its end; S even, peak at S/2
  double eps1_peak = 0.0, eps2_peak = 0.0;
  double eps1_end = 0.0, eps2_end = 0.0;
  double gamma0 = 0.0;               // gamma_P at the end of the previous cycle
  double delta_sigma = 0.0;
};

// Fills the strain, resilient, loop and sliding fields of `rec`.
void analyse_cycle(const CycleInput& in, CycleRecord& rec);


}  // namespace ratchet
