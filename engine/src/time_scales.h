// The time scales of a scene (docs/model.md §5.3): t_s, the stability bound of
// the integrator, the step, the steps per loading cycle.
#pragma once

#include <vector>

#include "ratchet/simulation.h"

namespace ratchet {

double mean_mass(const std::vector<double>& r, double density);
// Steps between the run checks (check_world): one t_s = sqrt(m / k_n), a
// contact's time scale, so a blow-up is caught within the contact time it
// began in.
long long check_period(const TimeScales& t);
// The scales for these radii (in input order: the sums come out the same
// whatever the internal order); throws std::invalid_argument for a step
// above the bound or a cycle of implausibly many steps.
TimeScales scales_for(const Scene& sc, const std::vector<double>& radii);

}  // namespace ratchet
