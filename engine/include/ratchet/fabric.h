// The anisotropy of the contact network (docs/model.md#fabric), which the
// paper names as the cause of M_R's fall and zeta's rise with Delta sigma.
// In the second-order Fourier reading of Rothenburg & Bathurst
// (Geotechnique 39, 601, 1989) the contact normals' density and the mean
// normal force along a direction theta (from the x axis) are
//   E(theta)   = (1 + a_c cos 2(theta - pi/2)) / 2 pi,
//   f_n(theta) = f_0 (1 + a_n cos 2(theta - pi/2)),
// both aligned with the box: the load is vertical (axis 2), the walls keep
// the principal axes on x and y. a_c > 0: more contacts along the load; a_n > 0:
// larger forces along it (force chains). Their estimators over contacts k:
//   a_c = -2 <cos 2 theta_k>,   a_n = -2 sum f_k cos 2 theta_k / sum f_k - a_c,
// a_c exact for that density, a_n to first order in the anisotropies. With
// equal branch lengths and no tangential forces the stress ratio follows
// exactly: (sigma_2 - sigma_1) / (sigma_1 + sigma_2) = (a_c + a_n) / 2.
#pragma once

#include <limits>
#include <vector>

namespace ratchet {

struct Fabric {
  double a_c = std::numeric_limits<double>::quiet_NaN();  // contact-normal anisotropy
  double a_n = std::numeric_limits<double>::quiet_NaN();  // normal-force anisotropy
};

// Contacts k by their normal (nx[k], ny[k]) (any sign, any length > 0) and
// their normal force fn[k] >= 0. NaN for no contacts, a_n NaN when no force.
Fabric contact_fabric(const std::vector<double>& nx, const std::vector<double>& ny, const std::vector<double>& fn);

}  // namespace ratchet
