// The disk-wall law, docs/model.md §4.1: a disk penetrating a wall by
// delta > 0 feels along the wall's inward normal
//   f^b = k_n delta - gamma_b m v_b,
// m the disk's mass, v_b its normal velocity relative to the wall; with
// contact.mu_wall > 0 a tangential spring truncated at mu_wall k_n delta
// (tangential_update, §3.3-3.5) with the tangential law's wall branch length
// (R - delta classic, R objective) and damping -gamma_t m v_t. Used by
// World::wall_forces (world.cpp).
#pragma once

namespace ratchet {

struct WallLaw {
  static double elastic(double k_n, double delta) { return k_n * delta; }
  static double with_damping(double fn_e, double gamma_b, double m, double vn) { return fn_e - gamma_b * m * vn; }
};

}  // namespace ratchet
