// The pair loop four pairs at a time (AVX2, compiled with -mavx2 -mno-fma
// -ffp-contract=off: engine/CMakeLists.txt). Each lane does the IEEE
// operations of pair_force() in the same order, so a lane's results are
// bit-identical to the scalar function's; contributions go to the sink
// serially in pair order, so every sum keeps the scalar loop's order. Lanes
// the vector code does not cover (a disk inside the other, the lens beyond
// its series' range, a degenerate or non-finite geometry) run pair_force()
// itself. The gain is in the arithmetic: one vdivpd and two vsqrtpd serve
// four pairs.
#include "pair_force.h"

#if defined(__x86_64__) && defined(__AVX2__)
#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace ratchet {

namespace {

typedef double V __attribute__((vector_size(32)));
typedef std::int64_t M __attribute__((vector_size(32)));  // lane masks: all ones or zero

inline V sel(M m, V a, V b) { return m ? a : b; }
inline V vsqrt(V v) { return (V)_mm256_sqrt_pd((__m256d)v); }
inline V vabs(V v) { return (V)((M)v & ~(M)V{-0.0, -0.0, -0.0, -0.0}); }
inline V vcopysign(V mag, V sgn) {
  const M s = (M)V{-0.0, -0.0, -0.0, -0.0};
  return (V)(((M)mag & ~s) | ((M)sgn & s));
}
inline int movemask(M m) { return _mm256_movemask_pd((__m256d)m); }

}  // namespace

bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }

template <bool Friction, bool Ledger, class Law, class Sink>
void pair_range_avx2(const PairArgs& a, int begin, int end, Sink& sink) {
  const Disks& ds = *a.disks;
  const double *X = ds.x.data(), *Y = ds.y.data(), *R = ds.r.data(), *VX = ds.vx.data(), *VY = ds.vy.data(),
               *W = ds.w.data(), *IR = a.inv_r;
  const ContactLaw& law = *a.law;
  const double kn = law.k_n, kt = law.k_t, mu = law.mu, gn = law.gamma_n, gt = law.gamma_t, dt = a.dt;
  Pair* pairs = a.pairs;
  int q0 = begin;
  for (; q0 + 4 <= end; q0 += 4) {
    int kk[4];
    for (int l = 0; l < 4; ++l) kk[l] = q0 + l;
    Pair* p[4] = {pairs + kk[0], pairs + kk[1], pairs + kk[2], pairs + kk[3]};
    const int i0 = p[0]->i, i1 = p[1]->i, i2 = p[2]->i, i3 = p[3]->i;
    const int j0 = p[0]->j, j1 = p[1]->j, j2 = p[2]->j, j3 = p[3]->j;
    auto gi = [&](const double* v) { return V{v[i0], v[i1], v[i2], v[i3]}; };
    auto gj = [&](const double* v) { return V{v[j0], v[j1], v[j2], v[j3]}; };
    const V ri = gi(R), rj = gj(R);
    const V dx = gi(X) - gj(X), dy = gi(Y) - gj(Y);
    const V d2 = dx * dx + dy * dy;
    const V rs = ri + rj;
    const M touch = d2 < rs * rs;
    if (movemask(d2 >= rs * rs) == 0xF) {  // none touches: the list's pairs within the skin
      for (int l = 0; l < 4; ++l) {
        p[l]->touching = p[l]->sliding = 0;
        p[l]->xi = p[l]->fn = p[l]->ft = 0.0;
      }
      continue;
    }
    // Geometry and lens, as pair_force() and lens() compute them.
    const V d = vsqrt(d2);
    const V inv_d = 1.0 / d;
    const V nx = dx * inv_d, ny = dy * inv_d;
    const V p4 = (rs - d) * (d + ri - rj) * (d - ri + rj) * (d + rs);
    const V inv_2d = 0.5 * inv_d;
    const V zero = {0.0, 0.0, 0.0, 0.0};
    const V h = vsqrt(sel(p4 > 0.0, p4, zero)) * inv_2d;
    const V a_i = (d * d + ri * ri - rj * rj) * inv_2d;
    const V a_j = d - a_i;
    const V ui = h * gi(IR), uj = h * gj(IR);
    const V umax = sel(ui > uj, ui, uj);
    // Lanes the vector code covers: touching, d < r_i + r_j, neither disk
    // inside the other (so d > 0), chord between the centres, series range.
    const M fast = touch & (d < rs) & (d > vabs(ri - rj)) & (a_i > 0.0) & (a_j > 0.0) & (umax < 0.4);
    const int fmask = movemask(fast);
    // One lane the scalar way (state and contribution).
    auto scalar = [&](int l) {
      Pair& q = *p[l];
      double f_x, f_y, t_i, t_j, v, f;
      if (pair_force<Friction, Ledger, Law>(q, ds, IR, a.meff[kk[l]], a.inv_rs[kk[l]], law, dt, f_x, f_y, t_i, t_j, v,
                                            f))
        sink(kk[l], q.i, q.j, f_x, f_y, t_i, t_j, v, f);
    };
    if (!fmask) {
      for (int l = 0; l < 4; ++l) scalar(l);
      continue;
    }
    const V yi = ui * ui, yj = uj * uj;
    V si, sj;
    const M small = umax < 0.15;
    if ((movemask(small) & fmask) == fmask) {
      si = segment_series_10(yi);
      sj = segment_series_10(yj);
    } else {
      si = sel(small, segment_series_10(yi), segment_series_19(yi));
      sj = sel(small, segment_series_10(yj), segment_series_19(yj));
    }
    const V area = ri * ri * ui * yi * si + rj * rj * uj * yj * sj;
    const V meff = {a.meff[kk[0]], a.meff[kk[1]], a.meff[kk[2]], a.meff[kk[3]]};
    const V inv_rs = {a.inv_rs[kk[0]], a.inv_rs[kk[1]], a.inv_rs[kk[2]], a.inv_rs[kk[3]]};
    const V fn_e = LensNormal::elastic(kn, area, inv_rs);
    const V vrx = gi(VX) - gj(VX), vry = gi(VY) - gj(VY);
    const V vn = vrx * nx + vry * ny;
    const V fn = LensNormal::with_damping(fn_e, meff, gn, vn);
    V fx = fn * nx, fy = fn * ny;
    V ti = zero, tj = zero, ft = zero, visc = zero, fric = zero, xi_new = zero;
    M sliding = {0, 0, 0, 0};
    if constexpr (Friction) {
      const V tx = -ny, ty = nx;
      V bi, bj;
      Law::branches(a_i, a_j, ri, rj, bi, bj);
      const V s = Law::centre_arm(rs * inv_d);  // the lanes have no disk inside the other
      const V vt = s * (vrx * tx + vry * ty) - bi * gi(W) - bj * gj(W);
      const V xi_old = {p[0]->xi, p[1]->xi, p[2]->xi, p[3]->xi};
      const M was = {p[0]->touching ? -1 : 0, p[1]->touching ? -1 : 0, p[2]->touching ? -1 : 0,
                     p[3]->touching ? -1 : 0};
      V xi;
      if constexpr (Law::kProjectsHistory) {
        const V pnx = {p[0]->nx, p[1]->nx, p[2]->nx, p[3]->nx}, pny = {p[0]->ny, p[1]->ny, p[2]->ny, p[3]->ny};
        xi = sel(was, Law::carried(xi_old, nx, ny, pnx, pny), zero);
      } else {
        xi = sel(was, xi_old, zero);
      }
      // tangential_update(), lane by lane.
      const V limit = mu * fn_e;
      const V trial = xi + vt * dt;
      const V f = -kt * trial;
      sliding = vabs(f) > limit;
      const V fs = vcopysign(limit, f);
      xi_new = sel(sliding, -fs / kt, trial);
      const V slip = sel(sliding, trial - xi_new, zero);
      const V ft_e = sel(sliding, fs, f);
      ft = ft_e - meff * gt * vt;
      fx += s * ft * tx;
      fy += s * ft * ty;
      ti = -bi * ft;
      tj = -bj * ft;
      if constexpr (Ledger) {
        visc += meff * gt * vt * vt * dt;
        fric = vabs(ft_e * slip);
      }
    }
    if constexpr (Ledger) visc += meff * gn * vn * vn * dt;
    // In pair order: state, then the contribution (scalar for uncovered lanes).
    for (int l = 0; l < 4; ++l) {
      Pair& q = *p[l];
      if (!(fmask >> l & 1)) {
        scalar(l);
        continue;
      }
      if constexpr (Friction) {
        q.xi = xi_new[l];
        q.sliding = sliding[l] ? 1 : 0;
        q.nx = nx[l];
        q.ny = ny[l];
      }
      q.touching = 1;
      q.fn = fn[l];
      q.ft = ft[l];
      sink(kk[l], q.i, q.j, fx[l], fy[l], ti[l], tj[l], visc[l], fric[l]);
    }
  }
  pair_range<Friction, Ledger, Law>(a, q0, end, sink);
}

}  // namespace ratchet

#else
// Not compiled for AVX2 (another target, or a build that does not give this
// file -mavx2): the scalar loop serves, and World::default_simd() is false.
namespace ratchet {
bool cpu_has_avx2() { return false; }
template <bool Friction, bool Ledger, class Law, class Sink>
void pair_range_avx2(const PairArgs& a, int begin, int end, Sink& sink) {
  pair_range<Friction, Ledger, Law>(a, begin, end, sink);
}
}  // namespace ratchet
#endif

namespace ratchet {
// Every tangential law of laws/laws.h for every sink; without friction the
// law does not enter (compiled once, as the classic one).
#define RATCHET_PAIR_AVX2(FRICTION, LEDGER, LAW)                                                                  \
  template void pair_range_avx2<FRICTION, LEDGER, LAW, SerialSink<LEDGER>>(const PairArgs&, int, int,           \
                                                                           SerialSink<LEDGER>&);                \
  template void pair_range_avx2<FRICTION, LEDGER, LAW, ChunkSink<LEDGER>>(const PairArgs&, int, int, ChunkSink<LEDGER>&);
#define RATCHET_PAIR_AVX2_LAW(LAW) RATCHET_PAIR_AVX2(true, false, LAW) RATCHET_PAIR_AVX2(true, true, LAW)
RATCHET_TANGENTIAL_LAWS(RATCHET_PAIR_AVX2_LAW)
RATCHET_PAIR_AVX2(false, false, ClassicTangential)
RATCHET_PAIR_AVX2(false, true, ClassicTangential)
#undef RATCHET_PAIR_AVX2_LAW
#undef RATCHET_PAIR_AVX2

}  // namespace ratchet
