// What the units of Simulation share: its state (Simulation::Impl) and the
// helpers more than one of them calls. The units, one mechanism each:
// simulation.cpp (the sample built from a scene, live updates, snapshots),
// generation.cpp (the disks before anything runs), time_scales.cpp,
// preparation.cpp (docs/model.md §7: compression to rest at P0),
// loading.cpp (the cyclic loading and the per-cycle measurements of §8) and
// io/checkpoint.cpp (the checkpoint format).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "observe/cycle_analysis.h"
#include "observe/ratchet_contacts.h"
#include "ratchet/fabric.h"
#include "ratchet/rattlers.h"
#include "ratchet/simulation.h"
#include "run_checks.h"
#include "world.h"

namespace ratchet {

struct Simulation::Impl {
  World world;
  double density = 0.0;
  double r_mean = 0.0;
  bool prepared = false;
  double L0[2] = {0.0, 0.0};
  int cycle = 0;
  long long cycle_step = 0;
  // The loading counts its steps on the world's clock (clock.h): after
  // restoring or changing the cycle, the count the next step continues.
  void count_loading_steps(long long steps_per_cycle) {
    world.clock.count_from(static_cast<std::int64_t>(cycle) * steps_per_cycle + cycle_step);
  }
  std::vector<CycleRecord> records;
  std::function<void(const SeriesSample&)> sink;

  // The current cycle.
  std::vector<CycleSample> samples;
  double eps_peak[2] = {0.0, 0.0};
  Fabric fabric_peak;           // at the same instant as eps_peak
  double e_kin0 = 0.0, e_el0 = 0.0;
  EnergyAccumulators acc0;
  std::vector<double> x_start, y_start;       // fields
  std::vector<double> field_dx, field_dy;     // last completed cycle
  struct Embedded {
    int i, j;
    double cx, cy, pix, piy, pjx, pjy;
  };
  std::vector<Embedded> embedded;
  std::vector<EmbeddedContactDisplacement> contact_disp;
  // Rattlers (internal order): of the cycle so far (any of its samples), and
  // of the last completed cycle (what its displacement field is read with).
  std::vector<std::uint8_t> cycle_rattler, last_rattler;
  PackingState prep_state;      // at the start of cyclic loading
  RatchetTracker ratchet;       // ratchet contacts (docs/model.md §8.10)
  bool from_prepared = false;   // prep.start = as_prepared: the state is the checkpoint's

  // The rattlers at this instant (internal order).
  std::vector<std::uint8_t> rattlers_now(int min_contacts) const {
    std::vector<int> ci, cj, wall(world.disks.size(), 0);
    for (const Pair& p : world.contacts.pairs)
      if (p.touching && p.fn > 0.0) ci.push_back(p.i), cj.push_back(p.j);
    for (const WallContact& c : world.contacts.walls)
      if (c.touching && c.fn > 0.0) ++wall[static_cast<std::size_t>(c.disk)];
    return find_rattlers(static_cast<int>(world.disks.size()), ci, cj, wall, min_contacts);
  }
  PackingState packing_state(int min_contacts) const {
    const Disks& d = world.disks;
    PackingState st;
    const std::vector<std::uint8_t> rat = rattlers_now(min_contacts);
    double area = 0.0;
    for (double r : d.r) area += M_PI * r * r;
    st.phi = area / (world.walls.L[0] * world.walls.L[1]);
    long long touching = 0, backbone = 0;
    double overlap = 0.0, lens_area = 0.0;
    for (const Pair& p : world.contacts.pairs) {
      if (!p.touching) continue;
      ++touching;
      if (!rat[static_cast<std::size_t>(p.i)] && !rat[static_cast<std::size_t>(p.j)]) ++backbone;
      const double dist = std::hypot(d.x[p.i] - d.x[p.j], d.y[p.i] - d.y[p.j]);
      overlap += d.r[p.i] + d.r[p.j] - dist;
      lens_area += lens(d.r[p.i], d.r[p.j], dist).area;
    }
    // Disk-wall overlaps stay in: the walls' segments are outside the box.
    st.phi_net = (area - lens_area) / (world.walls.L[0] * world.walls.L[1]);
    for (std::uint8_t v : rat) st.rattlers += v;
    const auto n = static_cast<double>(d.size());
    st.z = 2.0 * static_cast<double>(touching) / n;
    const double n_nr = n - st.rattlers;
    st.z_nr = n_nr > 0 ? 2.0 * static_cast<double>(backbone) / n_nr : 0.0;
    st.rattler_fraction = st.rattlers / n;
    st.overlap_mean = touching ? overlap / static_cast<double>(touching) / r_mean : 0.0;
    return st;
  }
  // The contact network's anisotropy now, over the touching disk-disk
  // contacts between disks that are not rattlers at this instant.
  Fabric fabric_now(int min_contacts) const {
    const Disks& d = world.disks;
    const std::vector<std::uint8_t> rat = rattlers_now(min_contacts);
    std::vector<double> nx, ny, fn;
    for (const Pair& p : world.contacts.pairs) {
      if (!p.touching || rat[static_cast<std::size_t>(p.i)] || rat[static_cast<std::size_t>(p.j)]) continue;
      nx.push_back(d.x[p.i] - d.x[p.j]);
      ny.push_back(d.y[p.i] - d.y[p.j]);
      fn.push_back(std::max(p.fn, 0.0));
    }
    return contact_fabric(nx, ny, fn);
  }
  void add_rattlers(const Scene& sc) {
    const std::vector<std::uint8_t> now = rattlers_now(sc.analysis.rattler_contacts);
    if (cycle_rattler.size() != now.size()) cycle_rattler.assign(now.size(), 0);
    for (std::size_t k = 0; k < now.size(); ++k) cycle_rattler[k] |= now[k];
  }

  RatchetTracker::Law ratchet_law() const { return {world.law.law, world.law.k_t}; }
  double eps(int k) const { return (L0[k] - world.walls.L[k]) / L0[k]; }
  double wall_stress(int k) const { return world.walls.f_disks[k] / world.walls.L[1 - k]; }
  double sliding_fraction() const {
    long long touching = 0, sliding = 0;
    for (const Pair& p : world.contacts.pairs) touching += p.touching, sliding += p.sliding;
    return touching ? static_cast<double>(sliding) / static_cast<double>(touching) : 0.0;
  }
};

// A per-disk array in input order (internal disk k is input disk d.id[k]);
// empty unless it has one value per disk (a record not kept).
std::vector<double> input_order(const Disks& d, const std::vector<double>& internal);
// The disks' radii in input order: every sum over them that shapes the run
// (t_s, hence dt; the mean radius) is taken in that order, so that it comes
// out the same whatever the internal order, and equal to the constructor's.
std::vector<double> input_radii(const Disks& d);

// The contact law, skin and threads of a scene on a World.
void configure_world(World& w, const Scene& sc, const TimeScales& ts);

// The failure checks (run_checks.h), every ~t_s of simulated time.
RunLimits run_limits(const Simulation::Impl& m, const Scene& sc);

}  // namespace ratchet
