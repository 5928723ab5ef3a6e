#include "world.h"

#include "pair_force.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <string>

namespace ratchet {

void World::start(Integrator kind, double dt, bool prime) {
  kind_ = kind;
  clock.dt = dt;
  const bool velocity_forces = law.gamma_n > 0 || law.gamma_t > 0 || law.gamma_b > 0 || drag > 0 ||
                               walls.damping[0] > 0 || walls.damping[1] > 0;
  integrator_ = make_integrator(kind, rotations(), velocity_forces);
  integrator_->reset(disks, walls, dt);
  if (!prime) return;
  if (contacts.stale(disks, walls)) contacts.rebuild(disks, walls);
  // Forces for the initial accelerations, leaving the contact history and the
  // ledger as they were: priming is not a step.
  const std::vector<Pair> pairs = contacts.pairs;
  const std::vector<WallContact> wall_contacts = contacts.walls;
  const EnergyAccumulators e = energy;
  compute_forces();
  integrator_->prime(disks, walls, dt);
  contacts.pairs = pairs;
  contacts.walls = wall_contacts;
  energy = e;
}

void World::step() {
  const double L_before[2] = {walls.L[0], walls.L[1]};
  if (threads > 1 && static_cast<int>(contacts.pairs.size()) >= parallel_min_pairs) {
    step_parallel();
  } else {
    // The staleness scan right behind the predictor, a block at a time,
    // while the block's positions are still in cache.
    const std::uint64_t t0 = ticks();
    const std::int64_t builds = contacts.builds;
    const int n = static_cast<int>(disks.size());
    const bool built = contacts.ref_x.size() == disks.size();
    double max2 = 0.0;
    for (int b = 0; b < n; b += 1024) {
      const int e = std::min(n, b + 1024);
      integrator_->predict_disks(disks, b, e, clock.dt);
      if (built) max2 = std::max(max2, contacts.max_displacement2(disks, b, e));
    }
    integrator_->predict_walls(walls, clock.dt);
    const std::uint64_t t1 = ticks();
    if (!built || contacts.stale_given(max2, walls)) contacts.rebuild(disks, walls);
    compute_forces();
    const std::uint64_t t2 = ticks();
    integrator_->correct(disks, walls, clock.dt);
    const std::uint64_t t3 = ticks();
    if (threads == 1 && contacts.builds == builds) {  // a serial step of a threaded World is not timed
      if (work_log_.size() != 1) work_log_.assign(1, WorkLog{});
      log_work(0, {t1 - t0, t2 - t1, t3 - t2});
      timed_step_ticks_ += t3 - t0;
      ++timed_steps_;
    }
  }
  scan_with_step = false;
  if (ledger) {
    for (int m = 0; m < 2; ++m) {
      // The load pushes inward: its work is -sigma L_other dL (loads at the step's end).
      energy.boundary_work -= walls.load(m) * (walls.L[m] - L_before[m]);
      energy.viscous += walls.damping[m] * walls.v[m] * walls.v[m] * clock.dt;
    }
  }
  clock.tick();
  ++steps;
}

bool World::default_simd() {
  static const bool on = [] {
    const char* e = std::getenv("RATCHET_SIMD");
    return cpu_has_avx2() && !(e && std::string(e) == "0");
  }();
  return on;
}

void World::derive() {
  const std::size_t n = disks.size(), np = contacts.pairs.size();
  inv_r_.resize(n);
  mass_.resize(n);
  inertia_.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    inv_r_[a] = 1.0 / disks.r[a];
    mass_[a] = 1.0 / disks.inv_m[a];
    inertia_[a] = 1.0 / disks.inv_I[a];
  }
  pair_meff_.resize(np);
  pair_inv_rs_.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const int i = contacts.pairs[k].i, j = contacts.pairs[k].j;
    pair_meff_[k] = 1.0 / (disks.inv_m[i] + disks.inv_m[j]);
    pair_inv_rs_[k] = 1.0 / (disks.r[i] + disks.r[j]);
  }
  derived_builds_ = contacts.builds;
  derived_threads_ = 0;
}


bool World::derived_stale() const {
  return derived_builds_ != contacts.builds || pair_meff_.size() != contacts.pairs.size() ||
         inv_r_.size() != disks.size();
}


void World::compute_forces() {
  // Recomputed from the disks after every rebuild and in a fresh World (a
  // loaded checkpoint): never saved, so a resumed run computes the same
  // values as the run that saved it.
  if (derived_stale()) derive();
  dispatch([this]<bool Friction, bool Ledger, class Law>() { pair_forces<Friction, Ledger, Law>(); });
  if (drag > 0.0) drag_forces();
  if (ledger) wall_forces<true, false>();
  else wall_forces<false, false>();
}

// Serial: each touching pair's forces are added to its disks as they are
// computed, in ascending pair order, and the ledger summed in the same order.
// Parallel (pair_forces_team): each thread runs its share of the pairs
// (derive_shares()) in ascending order and adds forces to the disks only it
// touches, so each of those sums the serial loop's terms in its order; the
// pairs' contributions to the shared disks are recorded and summed per disk
// afterwards, over its pairs in ascending order, and the ledger terms summed
// by blocks in pair order. So the results are bit-identical for any thread count.
template <bool Friction, bool Ledger, class Law>
void World::pair_forces() {
  const int np = static_cast<int>(contacts.pairs.size());
  const std::size_t n = disks.size();
  const bool parallel = threads > 1 && np >= parallel_min_pairs;
  std::fill_n(disks.fx.data(), n, 0.0);
  std::fill_n(disks.fy.data(), n, 0.0);
  std::fill_n(disks.tq.data(), n, 0.0);
  if (!parallel) {
    PairArgs a{contacts.pairs.data(), &disks, inv_r_.data(), pair_meff_.data(), pair_inv_rs_.data(), &law, clock.dt};
    SerialSink<Ledger> sink{disks.fx.data(), disks.fy.data(), disks.tq.data(), &energy.viscous, &energy.friction};
    if (simd) pair_range_avx2<Friction, Ledger, Law>(a, 0, np, sink);
    else pair_range<Friction, Ledger, Law>(a, 0, np, sink);
    sink.flush();
    return;
  }
  parallel_setup();
  team().run([this](int t) { pair_forces_team<Friction, Ledger, Law>(t, false); });
  if constexpr (Ledger) add_ledger_blocks();
}


World::DiskScan World::scan_disks(int begin, int end) const {
  const Disks& d = disks;
  DiskScan s;
  // With the masses at hand (derive()), no division per disk: two of them
  // were most of the scan's cost. m v^2 and v^2 / (1/m) differ in the last
  // bit at most, far inside the margin check_world's verdict allows.
  if (mass_.size() == d.size() && inertia_.size() == d.size()) {
    for (int i = begin; i < end; ++i)
      s.ke += 0.5 * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]) * mass_[i] + 0.5 * d.w[i] * d.w[i] * inertia_[i];
  } else {
    for (int i = begin; i < end; ++i)
      s.ke += 0.5 * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]) / d.inv_m[i] + 0.5 * d.w[i] * d.w[i] / d.inv_I[i];
  }
  // A value that is not finite makes its disk's sum times zero NaN, and the
  // NaN stays: one add per disk where nine tests and branches were. A sum
  // that overflows flags finite values too; check_world's serial scan then
  // clears them.
  double poison = 0.0;
  for (int i = begin; i < end; ++i) {
    poison += (d.x[i] + d.y[i] + d.phi[i] + d.vx[i] + d.vy[i] + d.w[i] + d.fx[i] + d.fy[i] + d.tq[i]) * 0.0;
    s.x_min = std::min(s.x_min, d.x[i]);
    s.x_max = std::max(s.x_max, d.x[i]);
    s.y_min = std::min(s.y_min, d.y[i]);
    s.y_max = std::max(s.y_max, d.y[i]);
  }
  s.bad = !(poison == 0.0);
  s.moved2 = contacts.moved2_since_build(disks, begin, end);
  return s;
}


void World::drag_forces() {
  const int n = static_cast<int>(disks.size());
  double* fx = disks.fx.data();
  double* fy = disks.fy.data();
  double* tq = disks.tq.data();
  for (int a = 0; a < n; ++a) {
    const double m = 1.0 / disks.inv_m[a], I = 1.0 / disks.inv_I[a];
    fx[a] -= drag * m * disks.vx[a];
    fy[a] -= drag * m * disks.vy[a];
    tq[a] -= drag * I * disks.w[a];
    if (ledger)
      energy.drag += drag * (m * (disks.vx[a] * disks.vx[a] + disks.vy[a] * disks.vy[a]) +
                             I * disks.w[a] * disks.w[a]) * clock.dt;
  }
}

// Record = false: the forces are added to the disks and the ledger terms to
// the accumulators as they come. Record = true (step_parallel, alongside the
// pair shares): both go to wall_out_ instead, one record per contact, for
// add_wall_records() and add_wall_ledger() to add later in the same order.
template <bool Ledger, bool Record>
void World::wall_forces() {
  with_tangential_law(law.law, [this]<class Law>() { wall_forces_with<Ledger, Record, Law>(); });
}

template <bool Ledger, bool Record, class Law>
void World::wall_forces_with() {
  walls.f_disks[0] = walls.f_disks[1] = 0.0;
  const bool fr = law.wall_friction();
  if (Record) wall_out_.resize(contacts.walls.size());
  for (std::size_t k = 0; k < contacts.walls.size(); ++k) {
    WallContact& c = contacts.walls[k];
    const int i = c.disk;
    double nx = 0, ny = 0, delta = 0, wvx = 0, wvy = 0;
    switch (c.wall) {
      case kLeft: nx = 1; delta = disks.r[i] - disks.x[i]; break;
      case kBottom: ny = 1; delta = disks.r[i] - disks.y[i]; break;
      case kRight: nx = -1; delta = disks.x[i] + disks.r[i] - walls.L[0]; wvx = walls.v[0]; break;
      default: ny = -1; delta = disks.y[i] + disks.r[i] - walls.L[1]; wvy = walls.v[1]; break;
    }
    if (delta <= 0.0) {
      c.touching = c.sliding = 0;
      c.xi = c.fn = c.ft = 0.0;
      continue;
    }
    WallOut o{};
    const double m = 1.0 / disks.inv_m[i];
    const double vrx = disks.vx[i] - wvx, vry = disks.vy[i] - wvy;
    const double vn = vrx * nx + vry * ny;
    const double fn_e = WallLaw::elastic(law.k_n, delta);
    const double fn = WallLaw::with_damping(fn_e, law.gamma_b, m, vn);
    double fx = fn * nx, fy = fn * ny, ft = 0.0;
    if (Ledger) (Record ? o.viscous_n : energy.viscous) += law.gamma_b * m * vn * vn * clock.dt;
    if (fr) {
      const double tx = -ny, ty = nx;
      const double b = Law::wall_branch(disks.r[i], delta);
      const double vt = vrx * tx + vry * ty - b * disks.w[i];
      if (!c.touching) c.xi = 0.0;
      bool sliding;
      double slip;
      const double ft_e = tangential_update(c.xi, vt, clock.dt, law.k_t, law.mu_wall * fn_e, sliding, slip);
      ft = ft_e - law.gamma_t * m * vt;
      c.sliding = sliding;
      fx += ft * tx;
      fy += ft * ty;
      if (Record) o.tq = b * ft;
      else disks.tq[i] -= b * ft;
      if (Ledger) {
        (Record ? o.viscous_t : energy.viscous) += law.gamma_t * m * vt * vt * clock.dt;
        (Record ? o.friction : energy.friction) += std::fabs(ft_e * slip);
      }
    }
    c.touching = 1;
    c.fn = fn;
    c.ft = ft;
    if (Record) {
      o.fx = fx;
      o.fy = fy;
      wall_out_[k] = o;
    } else {
      disks.fx[i] += fx;
      disks.fy[i] += fy;
    }
    if (c.wall == kRight) walls.f_disks[0] -= fx;
    if (c.wall == kTop) walls.f_disks[1] -= fy;
  }
}

// The recorded wall forces on the disks [begin, end), in contact order.
void World::add_wall_records(int begin, int end) {
  const bool fr = law.wall_friction();
  for (std::size_t k = 0; k < contacts.walls.size(); ++k) {
    const WallContact& c = contacts.walls[k];
    if (!c.touching || c.disk < begin || c.disk >= end) continue;
    const WallOut& o = wall_out_[k];
    if (fr) disks.tq[c.disk] -= o.tq;
    disks.fx[c.disk] += o.fx;
    disks.fy[c.disk] += o.fy;
  }
}

// The recorded wall ledger terms, in the order wall_forces<Ledger, false> adds them.
void World::add_wall_ledger() {
  const bool fr = law.wall_friction();
  for (std::size_t k = 0; k < contacts.walls.size(); ++k) {
    if (!contacts.walls[k].touching) continue;
    const WallOut& o = wall_out_[k];
    energy.viscous += o.viscous_n;
    if (fr) {
      energy.viscous += o.viscous_t;
      energy.friction += o.friction;
    }
  }
}

double World::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < disks.size(); ++i)
    e += 0.5 * (disks.vx[i] * disks.vx[i] + disks.vy[i] * disks.vy[i]) / disks.inv_m[i] +
         0.5 * disks.w[i] * disks.w[i] / disks.inv_I[i];
  for (int m = 0; m < 2; ++m) e += 0.5 * walls.mass[m] * walls.v[m] * walls.v[m];
  return e;
}

double World::elastic_energy() const {
  double e = 0.0;
  for (const Pair& p : contacts.pairs) {
    if (!p.touching) continue;
    const double dx = disks.x[p.i] - disks.x[p.j], dy = disks.y[p.i] - disks.y[p.j];
    e += normal_elastic_energy(disks.r[p.i], disks.r[p.j], std::sqrt(dx * dx + dy * dy), law.k_n);
    e += 0.5 * law.k_t * p.xi * p.xi;
  }
  for (const WallContact& c : contacts.walls) {
    if (!c.touching) continue;
    const int i = c.disk;
    double delta = 0.0;
    switch (c.wall) {
      case kLeft: delta = disks.r[i] - disks.x[i]; break;
      case kBottom: delta = disks.r[i] - disks.y[i]; break;
      case kRight: delta = disks.x[i] + disks.r[i] - walls.L[0]; break;
      default: delta = disks.y[i] + disks.r[i] - walls.L[1]; break;
    }
    if (delta > 0) e += 0.5 * law.k_n * delta * delta;
    e += 0.5 * law.k_t * c.xi * c.xi;
  }
  return e;
}

// The wall loop's instances step_parallel (world_parallel.cpp) runs.
template void World::wall_forces<false, false>();
template void World::wall_forces<true, false>();
template void World::wall_forces<false, true>();
template void World::wall_forces<true, true>();

}  // namespace ratchet
