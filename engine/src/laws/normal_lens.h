// The disk-disk normal force, docs/model.md §3.2 and §3.6:
//   f_n^e = k_n A / L_c,   L_c = R_i + R_j,   A the lens (overlap) area,
//   f_n   = f_n^e - m_eff gamma_n v_n,        v_n = (v_i - v_j) . n,
// repulsive on disk i along +n, not clipped at zero. A comes from lens() in
// contact_law.h. Templates on the value type: T = double in the scalar pair
// loop, four lanes of doubles in the AVX2 loop (pair_avx2.cpp), the same
// IEEE operations in the same order for both.
#pragma once

namespace ratchet {

struct LensNormal {
  // inv_rs = 1 / L_c (World's per-pair derived array).
  template <class T>
  static T elastic(double k_n, T area, T inv_rs) {
    return k_n * area * inv_rs;
  }
  template <class T>
  static T with_damping(T fn_e, T meff, double gamma_n, T vn) {
    return fn_e - meff * gamma_n * vn;
  }
};

}  // namespace ratchet
