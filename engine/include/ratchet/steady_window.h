// The steady window of a run: the cycles after the post-compaction transient,
// found from the run's own records (docs/model.md §8.11).
//
// A freshly prepared sample compacts under its first cycles: M_R rises, the
// dissipation per cycle falls and gamma_P grows fast, then they level off.
// The rate, M_R and zeta of a run are means over the cycles after that, and
// where that transient ends depends on the sample and the load, so it is found
// from the data: for each of three per-cycle series (M_R, the dissipation
// friction + viscous, the increment of gamma_P) the marginal standard error
// rule (MSER; White, Simulation 69, 323, 1997) picks the truncation d that
// minimises
//     MSER(d) = sum_{k >= d} (y_k - mean_d)^2 / (n - d)^2,
// the squared standard error of the mean of what is kept, over d <= n/2.
// The window starts at the latest of the three, and never at the first cycle
// (whose gamma_P increment is the first loading from the isotropic
// preparation, not a cycle's ratchet). A truncation at the bound
// n/2 means the series was still drifting over the whole first half: the
// window is then the second half but is not called steady, and the run needs
// more cycles.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ratchet/records.h"
#include "ratchet/scene.h"

namespace ratchet {

// The MSER truncation of y: the d in [0, n/2] with the smallest MSER(d).
std::size_t mser_truncation(const std::vector<double>& y);

struct SteadyWindow {
  std::size_t first = 0;          // index of the window's first record
  int first_cycle = 0, last_cycle = 0;  // cycle numbers (1-based, inclusive); 0, 0 with no records
  bool steady = false;            // every series levelled off before the bound n/2
  // The truncations (indices) per series; the window starts at their largest.
  std::size_t cut_m_r = 0, cut_dissipation = 0, cut_increment = 0;
  std::string note;               // which series set the start, or why it is not steady
};

// The window of the records, by the rule. Fewer than 4 records: the second
// half, not steady.
SteadyWindow find_window(const std::vector<CycleRecord>& cycles, WindowRule rule);

}  // namespace ratchet
