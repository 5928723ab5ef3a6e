// One pair's forces (the laws of laws/laws.h: the lens-area normal force, a
// tangential law, damping; the ledger terms) and the loop over a range of
// pairs, shared by the scalar force loop (world.cpp) and its AVX2 version
// (pair_avx2.cpp), which falls back to pair_force() for the lanes it does
// not handle. Law: a tangential law's policy type (laws/laws.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact_law.h"
#include "contacts.h"
#include "disks.h"
#include "laws/laws.h"

namespace ratchet {

// What the pair loop reads. meff = 1 / (1/m_i + 1/m_j) and inv_rs =
// 1 / (r_i + r_j) per pair, inv_r = 1 / r per disk: World's derived arrays;
// dt: the step, from the World's clock.
struct PairArgs {
  Pair* pairs = nullptr;
  const Disks* disks = nullptr;
  const double* inv_r = nullptr;
  const double* meff = nullptr;
  const double* inv_rs = nullptr;
  const ContactLaw* law = nullptr;
  double dt = 0.0;
};

// One pair's forces at the current state; updates the pair's history and
// records. Returns false when the pair does not touch (nothing to add).
template <bool Friction, bool Ledger, class Law>
inline bool pair_force(Pair& p, const Disks& disks, const double* inv_r, double meff, double inv_rs,
                       const ContactLaw& law, double dt, double& fx, double& fy, double& ti, double& tj, double& viscous,
                       double& friction) {
  const int i = p.i, j = p.j;
  const double* x = disks.x.data();
  const double* y = disks.y.data();
  const double* r = disks.r.data();
  const double dx = x[i] - x[j], dy = y[i] - y[j];
  const double d2 = dx * dx + dy * dy;
  const double rs = r[i] + r[j];
  if (d2 >= rs * rs) {
    p.touching = p.sliding = 0;
    p.xi = p.fn = p.ft = 0.0;
    return false;
  }
  const double* vx = disks.vx.data();
  const double* vy = disks.vy.data();
  const double* w = disks.w.data();
  const double kn = law.k_n, kt = law.k_t, mu = law.mu, gn = law.gamma_n, gt = law.gamma_t;
  const double d = std::sqrt(d2);
  // The pair's only division (d = 0 is the "inside" case: lens() does not
  // use inv_d there).
  double nx = 1.0, ny = 0.0, inv_d = 0.0;
  if (d > 0.0) {
    inv_d = 1.0 / d;
    nx = dx * inv_d;
    ny = dy * inv_d;
  }
  const Lens g = lens(r[i], r[j], d, inv_r[i], inv_r[j], 0.5 * inv_d);
  const double fn_e = LensNormal::elastic(kn, g.area, inv_rs);
  const double vrx = vx[i] - vx[j], vry = vy[i] - vy[j];
  const double vn = vrx * nx + vry * ny;
  const double fn = LensNormal::with_damping(fn_e, meff, gn, vn);
  fx = fn * nx;
  fy = fn * ny;
  ti = tj = 0.0;
  double ft = 0.0;
  if constexpr (Ledger) viscous = friction = 0.0;
  if constexpr (Friction) {
    const double tx = -ny, ty = nx;
    // Branch lengths and the centre-line arm (a disk inside the other has no chord).
    double bi, bj;
    Law::branches(g.a_i, g.a_j, r[i], r[j], bi, bj);
    const double s = g.inside ? 1.0 : Law::centre_arm(rs * inv_d);
    const double vt = s * (vrx * tx + vry * ty) - bi * w[i] - bj * w[j];
    if (p.touching) {
      if constexpr (Law::kProjectsHistory) p.xi = Law::carried(p.xi, nx, ny, p.nx, p.ny);
    } else {
      p.xi = 0.0;
    }
    bool sliding;
    double slip;
    const double ft_e = tangential_update(p.xi, vt, dt, kt, mu * fn_e, sliding, slip);
    ft = ft_e - meff * gt * vt;
    p.sliding = sliding;
    p.nx = nx;
    p.ny = ny;
    fx += s * ft * tx;
    fy += s * ft * ty;
    ti = -bi * ft;
    tj = -bj * ft;
    if constexpr (Ledger) {
      viscous += meff * gt * vt * vt * dt;
      friction = std::fabs(ft_e * slip);
    }
  }
  if constexpr (Ledger) viscous += meff * gn * vn * vn * dt;
  p.touching = 1;
  p.fn = fn;
  p.ft = ft;
  return true;
}

// Pairs k in [begin, end), in ascending order;
// sink(k, i, j, fx, fy, ti, tj, viscous, friction) receives each touching
// pair's contribution in that order (the order every sum must keep for
// bit-identical results).
template <bool Friction, bool Ledger, class Law, class Sink>
inline void pair_range(const PairArgs& a, int begin, int end, Sink& sink) {
  for (int k = begin; k < end; ++k) {
    Pair& p = a.pairs[k];
    double f_x, f_y, ti, tj, v, f;
    if (pair_force<Friction, Ledger, Law>(p, *a.disks, a.inv_r, a.meff[k], a.inv_rs[k], *a.law, a.dt, f_x, f_y, ti, tj, v,
                                          f))
      sink(k, p.i, p.j, f_x, f_y, ti, tj, v, f);
  }
}

// The same, four pairs at a time in AVX2 registers (pair_avx2.cpp), lane by
// lane the operations of pair_force() in its order, so bit-identical to
// pair_range(). Only call it where cpu_has_avx2().
template <bool Friction, bool Ledger, class Law, class Sink>
void pair_range_avx2(const PairArgs& a, int begin, int end, Sink& sink);
bool cpu_has_avx2();

// The ledger's per-step sums go by blocks of this many pairs: each block's
// terms summed in pair order from zero, the block sums added in block order.
// Any thread count makes the same sums, and threads can sum blocks in
// parallel (one chain over every pair was the parallel loop's longest serial part).
// The threads' shares of the pairs are cut at whole blocks, so a block is
// also the cuts' resolution: 512 pairs put up to 256 pairs, 6 % of a share
// at 4000 disks, on one thread's side (one share 12 % larger than the other
// when the list's half fell mid-block); 64 keep it below 1 %.
constexpr int kLedgerBlock = 64;

// Adds each pair's forces to its disks as it comes (the serial loop); call
// flush() after the last pair.
template <bool Ledger>
struct SerialSink {
  double *fx, *fy, *tq;
  double *viscous, *friction;  // the ledger's sums
  int block_end = 0;           // of the current ledger block
  double block_v = 0.0, block_f = 0.0;
  void flush() {
    if constexpr (Ledger) {
      *viscous += block_v;
      *friction += block_f;
      block_v = block_f = 0.0;
    }
  }
  void operator()(int k, int i, int j, double f_x, double f_y, double ti, double tj, double v, double f) {
    fx[i] += f_x;
    fy[i] += f_y;
    tq[i] += ti;
    fx[j] -= f_x;
    fy[j] -= f_y;
    tq[j] += tj;
    if constexpr (Ledger) {
      if (k >= block_end) {
        flush();
        block_end = (k / kLedgerBlock + 1) * kLedgerBlock;
      }
      block_v += v;
      block_f += f;
    }
  }
};

// The parallel loop's sink: a disk whose pairs all belong to this thread's
// share ("exclusive") gets its forces added directly, in pair order as in
// the serial loop; the contribution of a pair with a disk shared between
// threads' shares is recorded and summed per disk afterwards, in pair order
// (World::pair_forces_team). Shares are whole ledger blocks, so each block's
// ledger sum is made here exactly as SerialSink makes it; call flush() after
// the share's last pair. Blocks without a touching pair are left alone (the
// caller zeroes them).
struct PairOut {
  double fx, fy, ti, tj;
};
template <bool Ledger>
struct ChunkSink {
  double *fx, *fy, *tq;
  const std::uint8_t* shared;  // per disk
  PairOut* out;                // per pair
  double* block_sums;          // [2 per ledger block]: viscous, friction
  int block = -1;              // the current ledger block
  double block_v = 0.0, block_f = 0.0;
  double scratch[6] = {};      // where a shared disk's terms go (never read)
  void flush() {
    if constexpr (Ledger) {
      if (block >= 0) {
        block_sums[2 * block] = block_v;
        block_sums[2 * block + 1] = block_f;
      }
      block_v = block_f = 0.0;
    }
  }
  void operator()(int k, int i, int j, double f_x, double f_y, double ti, double tj, double v, double f) {
    const bool si = shared[i], sj = shared[j];
    if (si || sj) out[k] = {f_x, f_y, ti, tj};
    // A shared disk's terms go to a scratch slot instead (selects, not
    // branches: the adds stay in the serial loop's straight line).
    double* xi = si ? scratch : fx + i;
    double* yi = si ? scratch + 1 : fy + i;
    double* ti_ = si ? scratch + 2 : tq + i;
    double* xj = sj ? scratch + 3 : fx + j;
    double* yj = sj ? scratch + 4 : fy + j;
    double* tj_ = sj ? scratch + 5 : tq + j;
    *xi += f_x;
    *yi += f_y;
    *ti_ += ti;
    *xj -= f_x;
    *yj -= f_y;
    *tj_ += tj;
    if constexpr (Ledger) {
      if (k / kLedgerBlock != block) {
        flush();
        block = k / kLedgerBlock;
      }
      block_v += v;
      block_f += f;
    }
  }
};

}  // namespace ratchet
