#include "ratchet/draw/ratchet_layer.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ratchet::draw {

Rgba ratchet_age_color(int age, int K, int max_age) {
  const int hi = std::max(max_age, K + 1);
  return colormap(ColorMap::viridis, static_cast<double>(age - K) / static_cast<double>(hi - K));
}

RatchetArrows ratchet_arrows(const Snapshot& s, const DrawParams& p, double px_per_m) {
  RatchetArrows a;
  a.K = s.ratchet_cycles;
  if (s.cycle < 1) return a;
  a.valid = true;
  a.sliding = static_cast<int>(s.ratchet.size());
  if (s.ratchet.empty()) return a;
  std::vector<double> len;
  len.reserve(s.ratchet.size());
  for (const RatchetContact& c : s.ratchet) {
    len.push_back(std::fabs(c.slip));
    a.max_age = std::max(a.max_age, c.age);
    a.ratchet += c.age >= a.K;
  }
  a.clip_length = quantile(len, p.vortex_clip);
  const double rm = s.r.empty() ? 0.0 : std::accumulate(s.r.begin(), s.r.end(), 0.0) / static_cast<double>(s.r.size());
  a.magnification = p.ratchet_magnification > 0 ? p.ratchet_magnification
                    : a.clip_length > 0         ? rm / a.clip_length
                                                : 1.0;
  // The young first: the ratchet contacts are drawn over them, the oldest last.
  std::vector<const RatchetContact*> order;
  for (const RatchetContact& c : s.ratchet) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const RatchetContact* x, const RatchetContact* y) { return x->age < y->age; });
  a.segments.reserve(3 * order.size());
  for (const RatchetContact* c : order) {
    double l = std::fabs(c->slip);
    if (a.clip_length > 0 && l > a.clip_length) l = a.clip_length, ++a.clipped;
    // Centred on the contact point, along t = (-n_y, n_x) times the slip's sign.
    const double sg = c->slip > 0 ? 1.0 : -1.0, half = 0.5 * l * a.magnification;
    const double tx = -c->ny * sg, ty = c->nx * sg;
    const bool old = c->age >= a.K;
    const Rgba8 col = to_rgba8(old ? ratchet_age_color(c->age, a.K, a.max_age) : p.ratchet_young_color);
    append_arrow(a.segments, c->cx - half * tx, c->cy - half * ty, c->cx + half * tx, c->cy + half * ty,
                 old ? p.ratchet_width_px : 0.6f * p.ratchet_width_px, col, px_per_m);
  }
  return a;
}

}  // namespace ratchet::draw
