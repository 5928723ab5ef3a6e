#include "ratchet/fabric.h"

#include <cmath>
#include <stdexcept>

namespace ratchet {

Fabric contact_fabric(const std::vector<double>& nx, const std::vector<double>& ny, const std::vector<double>& fn) {
  if (nx.size() != ny.size() || nx.size() != fn.size())
    throw std::invalid_argument("contact_fabric: normals and forces of different lengths");
  Fabric out;
  if (nx.empty()) return out;
  // cos 2 theta = (n_x^2 - n_y^2) / |n|^2: no angle, and the normal's sign drops out.
  double c = 0.0, fc = 0.0, f = 0.0;
  for (std::size_t k = 0; k < nx.size(); ++k) {
    const double n2 = nx[k] * nx[k] + ny[k] * ny[k];
    if (!(n2 > 0.0)) throw std::invalid_argument("contact_fabric: a contact without a normal");
    const double cos2 = (nx[k] * nx[k] - ny[k] * ny[k]) / n2;
    c += cos2;
    fc += fn[k] * cos2;
    f += fn[k];
  }
  out.a_c = -2.0 * c / static_cast<double>(nx.size());
  if (f > 0.0) out.a_n = -2.0 * fc / f - out.a_c;
  return out;
}

}  // namespace ratchet
