// The integrator interface's shared parts: stability limits and the factory.
#include "integrators.h"

namespace ratchet {

double TimeIntegrator::stability_limit(Integrator kind) {
  // verlet: |omega dt| < 2 exactly. gear5 (c0 = 3/16): the amplification
  // matrix's spectral radius first exceeds 1 at omega dt = 0.313
  // (scripts/gear_stability.py); with c0 = 3/20 the undamped oscillator grows
  // by < 5e-6 per step below 0.3, which the contact damping outweighs
  // (1/gamma_n = 400 t_s takes ~6e-5 of the amplitude per step at dt = 0.05 t_s).
  return kind == Integrator::verlet ? 2.0 : 0.30;
}

std::unique_ptr<TimeIntegrator> make_integrator(Integrator kind, bool rotations, bool velocity_forces) {
  if (kind == Integrator::verlet) return make_verlet(rotations);
  return make_gear5(rotations, velocity_forces);
}

}  // namespace ratchet
