// The classic (the paper's) tangential law, docs/model.md §3.3:
//   v_t = (v_i - v_j) . t - a_i w_i - a_j w_j,
// a_i, a_j the distances from the centres to the common chord (the branch
// lengths to the contact point); the stored spring xi is projected on the
// new tangent each step, xi <- xi (n_old . n_new), then truncated at the
// Coulomb limit (tangential_update, §3.5); torques -a_i f_t, -a_j f_t. At a
// wall (§4.1) the branch length is R - delta. One of the laws of laws.h.
#pragma once

#include "ratchet/scene.h"

namespace ratchet {

struct ClassicTangential {
  static constexpr TangentialLaw kind = TangentialLaw::classic;
  // Branch lengths b_i, b_j from the lens's a_i, a_j or the radii (T: as in normal_lens.h).
  template <class T>
  static void branches(T a_i, T a_j, T /*r_i*/, T /*r_j*/, T& b_i, T& b_j) {
    b_i = a_i;
    b_j = a_j;
  }
  // The factor s on the centres' relative tangential velocity and on the
  // tangential force on the centres, from L_c / d: 1 in this law.
  template <class T>
  static T centre_arm(T /*lc_over_d*/) {
    return T{} + 1.0;
  }
  // The stored spring carried to the new normal (n) from the last one (pn).
  static constexpr bool kProjectsHistory = true;
  template <class T>
  static T carried(T xi, T nx, T ny, T pnx, T pny) {
    return xi * (nx * pnx + ny * pny);
  }
  static double wall_branch(double r, double delta) { return r - delta; }
};

}  // namespace ratchet
