// World: disks, walls, contacts and the integrator, advanced one time step at
// a time. Knows nothing of the loading protocol or of measurements beyond the
// energy accumulators the ledger needs; Simulation drives it.
#pragma once

#include <cstdint>
#include <memory>

#include "contact_law.h"
#include "contacts.h"
#include "disks.h"
#include "integrators.h"

namespace ratchet {

// Running sums since the start, in J (only accumulated when enabled).
struct EnergyAccumulators {
  double boundary_work = 0.0;    // work of the applied wall loads
  double friction = 0.0;         // Coulomb sliding at contacts
  double viscous = 0.0;          // contact, disk-wall and wall damping
  double drag = 0.0;             // preparation drag
};

class World {
 public:
  Disks disks;
  Walls walls;
  ContactList contacts;
  ContactLaw law;
  double drag = 0.0;             // 1/s, preparation-only drag on the disks
  bool ledger = false;           // accumulate EnergyAccumulators
  EnergyAccumulators energy;
  double time = 0.0;             // s
  std::int64_t steps = 0;
  int threads = 1;
  // Smallest contact list worth a parallel loop: below it the loops' fork and
  // join cost more than they save (and oversubscribed cores make it worse).
  // Results do not depend on it.
  int parallel_min_pairs = 2048;

  // (Re)creates the integrator for the current state; call after changing
  // dt, the integrator kind, or the state by hand.
  // prime = false leaves the integrator's derivatives zero (a checkpoint
  // restores them).
  void start(Integrator kind, double dt, bool prime = true);
  void step();
  // Forces at the current state (also updates the tangential history).
  void compute_forces();
  TimeIntegrator& integrator() { return *integrator_; }
  const TimeIntegrator& integrator() const { return *integrator_; }
  Integrator integrator_kind() const { return kind_; }
  bool has_integrator() const { return integrator_ != nullptr; }  // false until the first start()

  // State functions for the ledger and for rest detection.
  double kinetic_energy() const;       // disks (translation + rotation) + walls
  double elastic_energy() const;       // normal (exact lens integral) + tangential springs, disk-disk and wall
  bool rotations() const { return law.friction() || law.wall_friction(); }

 private:
  template <bool Friction, bool Ledger, TangentialLaw Law>
  void pair_forces();
  template <bool Ledger>
  void wall_forces();
  void gather();       // parallel path only
  void drag_forces();
  std::unique_ptr<TimeIntegrator> integrator_;
  Integrator kind_ = Integrator::gear5;
  struct PairOut {
    double fx, fy, ti, tj;
  };
  std::vector<PairOut> pair_out_;
  std::vector<double> pair_diss_;  // [2 per pair]: viscous, friction (ledger only)
};

}  // namespace ratchet
