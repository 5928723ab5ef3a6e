// The regime rule (docs/model.md §8.8): shakedown, ratcheting, relaxing or
// collapse from a run's cycle records, over the window of analysis.window
// (ratchet/steady_window.h). A pure function: `ratchet report` applies it to
// the records read back from a run's cycles.csv.
#pragma once

#include <vector>

#include "ratchet/records.h"
#include "ratchet/scene.h"

namespace ratchet {

Regime classify(const std::vector<CycleRecord>& cycles, const AnalysisParams& params);

}  // namespace ratchet
