// The objective tangential law, docs/model.md §3.4:
//   v_t = (L_c / d) (v_i - v_j) . t - R_i w_i - R_j w_j,
// branch lengths the radii, the tangential force on the centres scaled by
// the same L_c / d (capped at 2; 1 for a disk inside the other, which has
// no chord), the spring a scalar along the current tangent (turned with the
// pair, magnitude kept), truncated at the Coulomb limit (tangential_update,
// §3.5); torques -R_i f_t, -R_j f_t. At a wall (§4.1) the branch length is
// R. One of the laws of laws.h.
#pragma once

#include "ratchet/scene.h"

namespace ratchet {

struct ObjectiveTangential {
  static constexpr TangentialLaw kind = TangentialLaw::objective;
  template <class T>
  static void branches(T /*a_i*/, T /*a_j*/, T r_i, T r_j, T& b_i, T& b_j) {
    b_i = r_i;
    b_j = r_j;
  }
  // min(L_c / d, 2), as std::min(t, 2.0) compares (T: as in normal_lens.h).
  template <class T>
  static T centre_arm(T lc_over_d) {
    const T two = T{} + 2.0;
    return two < lc_over_d ? two : lc_over_d;
  }
  static constexpr bool kProjectsHistory = false;
  template <class T>
  static T carried(T xi, T, T, T, T) {
    return xi;
  }
  static double wall_branch(double r, double /*delta*/) { return r; }
};

}  // namespace ratchet
