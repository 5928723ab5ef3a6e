// Ratchet contacts (docs/model.md §8.10): the paper's mechanism of
// ratcheting is a set of contacts that slide by about the same amount in the
// same direction in every cycle. Per cycle, every disk-disk contact that
// touched at all of the cycle's analysis samples gets its sliding
// displacement over the cycle along its own tangent t = (-n_y, n_x) (n from
// j to i): the relative tangential displacement of the two disk surfaces at
// the contact, summed over the samples, minus the change of the stored
// elastic spring xi. A contact whose |slip| exceeds analysis.ratchet_slip
// mean radii slid that cycle, in the direction of the slip's sign; its age
// is the number of consecutive cycles, this one included, it slid in the
// same direction while touching throughout. A ratchet contact has an age of
// at least analysis.ratchet_cycles (K).
#pragma once

#include <vector>

namespace ratchet {

struct VortexCells;  // ratchet/vortex.h

// One contact that slid over the last completed cycle (whole-cycle contacts
// only), in input disk ids i < j, the tangent as the snapshot's contacts
// have it (t = (-n_y, n_x), n from j to i).
struct RatchetContact {
  int i = 0, j = 0;
  double cx = 0.0, cy = 0.0;   // contact point at the cycle's end, m
  double nx = 1.0, ny = 0.0;   // unit normal at the cycle's end
  double slip = 0.0;           // sliding displacement over the cycle along t, m (signed)
  double dissipation = 0.0;    // its Coulomb friction work over the cycle (sample estimate), J
  int age = 0;                 // consecutive cycles sliding the same way (>= 1)
};

// Per cycle, into CycleRecord.
struct RatchetStats {
  int count = 0;               // contacts with age >= K
  double dissipation_share = 0.0;  // their friction work / that of every disk-disk contact (sample estimates)
  double mean_age = 0.0;       // of those contacts, cycles (0 when there are none)
  double friction_estimate = 0.0;  // the sample estimate of the friction work of every disk-disk contact, J
};

// The fraction of the points (x, y) whose grid node, or one of its eight
// neighbours, lies in a vortex cell: inside a cell or at its rim (one grid
// spacing around it). NaN without points.
double fraction_at_cells(const VortexCells& cells, const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ratchet
