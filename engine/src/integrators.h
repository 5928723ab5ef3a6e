// Time integrators behind one small interface. A step is
//   predict()  -> positions and velocities at which forces are evaluated,
//   (forces)   -> Disks::fx, fy, tq and Walls::f_disks,
//   correct()  -> the state at the end of the step.
// gear5: fifth-order Gear predictor-corrector (Allen & Tildesley, docs/model.md §5.1).
// verlet: velocity Verlet (docs/model.md §5.2); forces see x(t+dt) and the half-step velocity.
#pragma once

#include <memory>
#include <vector>

#include "disks.h"
#include "ratchet/scene.h"

namespace ratchet {

class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;
  // Every call takes the step dt from the World's clock (clock.h), which
  // owns it; an integrator's state may be scaled by it (the Gear
  // derivatives), so World::start makes a new one whenever dt changes.
  // Starts from the current positions and velocities (higher derivatives zero).
  virtual void reset(const Disks& d, const Walls& w, double dt) = 0;
  // After reset: the accelerations from the forces already in d and w.
  virtual void prime(const Disks& d, const Walls& w, double dt) = 0;
  // A step's two halves, each split into the disks [begin, end) and the
  // walls: the per-disk updates are independent of one another, so threads
  // can run disjoint ranges (World::step_parallel) with the same bits as one
  // call over all disks.
  void predict(Disks& d, Walls& w, double dt) {
    predict_disks(d, 0, static_cast<int>(d.size()), dt);
    predict_walls(w, dt);
  }
  void correct(Disks& d, Walls& w, double dt) {
    correct_disks(d, 0, static_cast<int>(d.size()), dt);
    correct_walls(w, dt);
  }
  virtual void predict_disks(Disks& d, int begin, int end, double dt) = 0;
  virtual void predict_walls(Walls& w, double dt) = 0;
  // After the forces: the disks' forces in d, the walls' in w.f_disks.
  virtual void correct_disks(Disks& d, int begin, int end, double dt) = 0;
  virtual void correct_walls(Walls& w, double dt) = 0;
  // The integrator's private state, for checkpoints (bit-exact resume).
  virtual std::vector<double> save() const = 0;
  virtual void load(const std::vector<double>& blob) = 0;
  // Largest stable omega * dt for an undamped oscillator (docs/model.md §5.3).
  static double stability_limit(Integrator kind);

 protected:
  explicit TimeIntegrator(bool rotations) : rotations_(rotations) {}
  bool rotations_;  // false when nothing can exert a torque (mu = 0): angles are not integrated
};

// velocity_forces: some force depends on velocity (damping), which selects
// Gear's c0 = 3/20 instead of 3/16.
std::unique_ptr<TimeIntegrator> make_gear5(bool rotations, bool velocity_forces);  // gear5.cpp
std::unique_ptr<TimeIntegrator> make_verlet(bool rotations);                        // verlet.cpp
std::unique_ptr<TimeIntegrator> make_integrator(Integrator kind, bool rotations, bool velocity_forces);

}  // namespace ratchet
