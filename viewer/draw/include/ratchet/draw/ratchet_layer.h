// The ratchet-contact layer (docs/model.md §8.10): the whole-cycle contacts
// that slid over the last cycle (Snapshot::ratchet) as arrows along their
// tangents, length ~ slip, the ratchet contacts coloured by age. GL-free,
// like geometry.h.
#pragma once

#include <vector>

#include "ratchet/draw/geometry.h"

namespace ratchet::draw {

struct RatchetArrows {
  bool valid = false;          // false: no completed cycle yet (nothing tracked)
  double magnification = 1.0;  // drawn length / slip
  double clip_length = 0.0;    // m: longer slips are drawn this long (p.vortex_clip quantile)
  int sliding = 0;             // whole-cycle contacts that slid
  int ratchet = 0;             // of them, age >= K
  int K = 3, max_age = 0;
  int clipped = 0;
  std::vector<SegmentInstance> segments;
};
// Age K is the colour map's start, max(max_age, K + 1) its end (viridis).
Rgba ratchet_age_color(int age, int K, int max_age);
RatchetArrows ratchet_arrows(const Snapshot& s, const DrawParams& p, double px_per_m);

}  // namespace ratchet::draw
