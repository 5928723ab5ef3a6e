// The ratchet-contact tracker (ratchet/ratchet_contacts.h, docs/model.md
// §8.10): fed the state at each analysis sample of a cycle, it integrates
// every disk-disk contact's relative tangential displacement from sample to
// sample and, at the cycle's end, finds the contacts that touched throughout,
// their slip and the age of their run of same-direction slips. Works on the
// engine's internal disk order; the output speaks input ids.
#pragma once

#include <cstdint>
#include <vector>

#include "contacts.h"
#include "disks.h"
#include "ratchet/ratchet_contacts.h"
#include "ratchet/scene.h"

namespace ratchet {

class BinaryWriter;
class BinaryReader;
struct Snapshot;

class RatchetTracker {
 public:
  // The law decides the branch lengths of the relative tangential velocity
  // (docs/model.md §3.3-3.4), as the force loop has them; k_t turns the
  // spring into a force for the friction-work estimate.
  struct Law {
    TangentialLaw law = TangentialLaw::classic;
    double k_t = 0.0;
  };
  // The first sample of a cycle (its start): every touching pair starts a
  // whole-cycle candidate.
  void begin_cycle(const Disks& d, const ContactList& c, const Law& law);
  // Every later sample, the cycle's end included.
  void sample(const Disks& d, const ContactList& c, const Law& law);
  // After the end sample: the cycle's stats and its sliding contacts (input
  // ids). slip_min: analysis.ratchet_slip x the mean radius (m); K:
  // analysis.ratchet_cycles. The run lengths carry on to the next cycle.
  RatchetStats end_cycle(const Disks& d, double slip_min, int K);
  bool active() const { return active_; }
  const std::vector<RatchetContact>& last() const { return last_; }

  void save(BinaryWriter& b) const;
  void load(BinaryReader& b, std::size_t disks);

  // A contact of the cycle in progress (internal ids, i < j).
  struct Entry {
    int i = 0, j = 0;
    double xi0 = 0.0;     // spring at the cycle's start (whole-cycle candidates)
    double xi = 0.0;      // spring at the last sample
    double u = 0.0;       // relative tangential displacement summed since the cycle's start, m
    double work = 0.0;    // friction work estimate since the cycle's start, J
    std::int32_t whole = 0;  // touching at every sample of the cycle so far
    std::int32_t pad = 0;
  };
  // A whole-cycle contact that slid in the last completed cycle.
  struct Run {
    int i = 0, j = 0;
    std::int32_t dir = 0;  // +1 / -1
    std::int32_t age = 0;
  };

 private:
  void remember(const Disks& d);
  bool active_ = false;   // begin_cycle() seen for the cycle in progress
  double friction_other_ = 0.0;  // work of the contacts already lost this cycle, J
  std::vector<Entry> now_;
  std::vector<double> px_, py_, pphi_;  // disks at the last sample
  std::vector<Run> runs_;               // sorted by (i, j)
  std::vector<RatchetContact> last_;
};

// Where a cycle's ratchet contacts (age >= K in `last`), and all its touching
// contacts, sit against the vortex cells of its field: the cells found as the
// run's own files find them (RunVortex: the snapshot's input-order arrays,
// the default parameters, its rattlers left out); fraction_at_cells of each.
void ratchet_at_cells(const Snapshot& s, const Disks& d, const ContactList& c, const std::vector<RatchetContact>& last,
                      int K, double& ratchet_fraction, double& contacts_fraction);

}  // namespace ratchet
