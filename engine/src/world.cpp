#include "world.h"

#include "pair_force.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

namespace ratchet {

void World::start(Integrator kind, double dt, bool prime) {
  kind_ = kind;
  law.dt = dt;
  const bool velocity_forces = law.gamma_n > 0 || law.gamma_t > 0 || law.gamma_b > 0 || drag > 0 ||
                               walls.damping[0] > 0 || walls.damping[1] > 0;
  integrator_ = make_integrator(kind, dt, rotations(), velocity_forces);
  integrator_->reset(disks, walls);
  if (!prime) return;
  if (contacts.stale(disks, walls)) contacts.rebuild(disks, walls);
  // Forces for the initial accelerations, leaving the contact history and the
  // ledger as they were: priming is not a step.
  const std::vector<Pair> pairs = contacts.pairs;
  const std::vector<WallContact> wall_contacts = contacts.walls;
  const EnergyAccumulators e = energy;
  compute_forces();
  integrator_->prime(disks, walls);
  contacts.pairs = pairs;
  contacts.walls = wall_contacts;
  energy = e;
}

void World::step() {
  const double L_before[2] = {walls.L[0], walls.L[1]};
  integrator_->predict(disks, walls);
  if (contacts.stale(disks, walls)) contacts.rebuild(disks, walls);
  compute_forces();
  integrator_->correct(disks, walls);
  if (ledger) {
    for (int m = 0; m < 2; ++m) {
      // The load pushes inward: its work is -sigma L_other dL (loads at the step's end).
      energy.boundary_work -= walls.load(m) * (walls.L[m] - L_before[m]);
      energy.viscous += walls.damping[m] * walls.v[m] * walls.v[m] * law.dt;
    }
  }
  time += law.dt;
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
  for (std::size_t a = 0; a < n; ++a) inv_r_[a] = 1.0 / disks.r[a];
  pair_meff_.resize(np);
  pair_inv_rs_.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const int i = contacts.pairs[k].i, j = contacts.pairs[k].j;
    pair_meff_[k] = 1.0 / (disks.inv_m[i] + disks.inv_m[j]);
    pair_inv_rs_[k] = 1.0 / (disks.r[i] + disks.r[j]);
  }
  derived_builds_ = contacts.builds;
}

void World::compute_forces() {
  // Recomputed from the disks after every rebuild and in a fresh World (a
  // loaded checkpoint): never saved, so a resumed run computes the same
  // values as the run that saved it.
  if (derived_builds_ != contacts.builds || pair_meff_.size() != contacts.pairs.size() ||
      inv_r_.size() != disks.size())
    derive();
  const bool fr = law.friction();
  if (ledger) {
    if (!fr) pair_forces<false, true, TangentialLaw::classic>();
    else if (law.law == TangentialLaw::classic) pair_forces<true, true, TangentialLaw::classic>();
    else pair_forces<true, true, TangentialLaw::objective>();
  } else {
    if (!fr) pair_forces<false, false, TangentialLaw::classic>();
    else if (law.law == TangentialLaw::classic) pair_forces<true, false, TangentialLaw::classic>();
    else pair_forces<true, false, TangentialLaw::objective>();
  }
  if (drag > 0.0) drag_forces();
  if (ledger) wall_forces<true>();
  else wall_forces<false>();
}

// Two loops with the same sums. Serial: each touching pair's forces are
// added to its disks as they are computed, in ascending pair order, and the
// ledger summed in the same order. Parallel: per-pair records, then gathered
// per disk over its touching pairs in ascending pair order (gather()) and the
// ledger summed serially. For any disk both add the same terms in the same
// order from 0, so the results are bit-identical for any thread count; the
// serial loop saves the records' stores and the gather's indirect loads.
template <bool Friction, bool Ledger, TangentialLaw Law>
void World::pair_forces() {
  const int np = static_cast<int>(contacts.pairs.size());
  Pair* pairs = contacts.pairs.data();
  const bool parallel = threads > 1 && np >= parallel_min_pairs;
  const double* inv_r = inv_r_.data();
  const double* meff = pair_meff_.data();
  const double* inv_rs = pair_inv_rs_.data();
  if (!parallel) {
    const std::size_t n = disks.size();
    std::fill_n(disks.fx.data(), n, 0.0);
    std::fill_n(disks.fy.data(), n, 0.0);
    std::fill_n(disks.tq.data(), n, 0.0);
    const PairArgs a{pairs, &disks, inv_r, meff, inv_rs, &law};
    SerialSink<Ledger> sink{disks.fx.data(), disks.fy.data(), disks.tq.data(), &energy.viscous, &energy.friction};
    if (simd) pair_range_avx2<Friction, Ledger, Law>(a, 0, np, sink);
    else pair_range<Friction, Ledger, Law>(a, 0, np, sink);
    return;
  }
  pair_out_.resize(np);
  if (Ledger) pair_diss_.assign(2 * static_cast<std::size_t>(np), 0.0);
  PairOut* out = pair_out_.data();
  double* diss = pair_diss_.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int k = 0; k < np; ++k) {
    double f_x, f_y, ti, tj, v, f;
    if (pair_force<Friction, Ledger, Law>(pairs[k], disks, inv_r, meff[k], inv_rs[k], law, f_x, f_y, ti, tj, v, f)) {
      out[k] = {f_x, f_y, ti, tj};
      if constexpr (Ledger) {
        diss[2 * k] = v;
        diss[2 * k + 1] = f;
      }
    }
  }
  if constexpr (Ledger) {
    for (int k = 0; k < np; ++k) {  // serial, touching pairs only: the serial loop's sum
      if (!pairs[k].touching) continue;
      energy.viscous += diss[2 * k];
      energy.friction += diss[2 * k + 1];
    }
  }
  gather();
}

void World::gather() {
  const int n = static_cast<int>(disks.size());
  const Pair* pairs = contacts.pairs.data();
  const PairOut* out = pair_out_.data();
  const int* start = contacts.incident_start.data();
  const int* inc = contacts.incident.data();
  double* fx = disks.fx.data();
  double* fy = disks.fy.data();
  double* tq = disks.tq.data();
  // Per disk, contributions in ascending pair order: identical sums for any
  // thread count (and the serial loop's).
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int a = 0; a < n; ++a) {
    double sx = 0.0, sy = 0.0, st = 0.0;
    for (int q = start[a]; q < start[a + 1]; ++q) {
      const int k = inc[q];
      if (!pairs[k].touching) continue;
      if (pairs[k].i == a) {
        sx += out[k].fx;
        sy += out[k].fy;
        st += out[k].ti;
      } else {
        sx -= out[k].fx;
        sy -= out[k].fy;
        st += out[k].tj;
      }
    }
    fx[a] = sx;
    fy[a] = sy;
    tq[a] = st;
  }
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
                             I * disks.w[a] * disks.w[a]) * law.dt;
  }
}

template <bool Ledger>
void World::wall_forces() {
  walls.f_disks[0] = walls.f_disks[1] = 0.0;
  const bool fr = law.wall_friction();
  for (WallContact& c : contacts.walls) {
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
    const double m = 1.0 / disks.inv_m[i];
    const double vrx = disks.vx[i] - wvx, vry = disks.vy[i] - wvy;
    const double vn = vrx * nx + vry * ny;
    const double fn_e = law.k_n * delta;
    const double fn = fn_e - law.gamma_b * m * vn;
    double fx = fn * nx, fy = fn * ny, ft = 0.0;
    if (Ledger) energy.viscous += law.gamma_b * m * vn * vn * law.dt;
    if (fr) {
      const double tx = -ny, ty = nx;
      const double b = law.law == TangentialLaw::classic ? disks.r[i] - delta : disks.r[i];
      const double vt = vrx * tx + vry * ty - b * disks.w[i];
      if (!c.touching) c.xi = 0.0;
      bool sliding;
      double slip;
      const double ft_e = tangential_update(c.xi, vt, law.dt, law.k_t, law.mu_wall * fn_e, sliding, slip);
      ft = ft_e - law.gamma_t * m * vt;
      c.sliding = sliding;
      fx += ft * tx;
      fy += ft * ty;
      disks.tq[i] -= b * ft;
      if (Ledger) energy.viscous += law.gamma_t * m * vt * vt * law.dt, energy.friction += std::fabs(ft_e * slip);
    }
    c.touching = 1;
    c.fn = fn;
    c.ft = ft;
    disks.fx[i] += fx;
    disks.fy[i] += fy;
    if (c.wall == kRight) walls.f_disks[0] -= fx;
    if (c.wall == kTop) walls.f_disks[1] -= fy;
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

}  // namespace ratchet
