// Scene: every parameter of a run, as plain data with the defaults a user gets
// when a key is absent. Units are SI (2D: masses per area in kg/m^2, stresses
// and stiffnesses in N/m). Times given "in t_s" are multiples of
// t_s = sqrt(mean disk mass / k_n) (docs/model.md §1.1). Documented key by key in
// docs/scenes.md; parsed and validated by scene_io.h.
#pragma once

#include <cstdint>
#include <string>

namespace ratchet {

enum class Integrator { gear5, verlet };
// docs/model.md §3.3-3.4. classic: the paper (branch vectors to the contact point,
// stored spring projected on the new tangent). objective: constant branch
// vectors R n, spring carried with the pair (an exact function of the state).
enum class TangentialLaw { classic, objective };
// The engine's internal order of the disks (outputs always use the input
// order). spatial: sorted along a Morton curve of their starting centres, so
// that disks close in index are close in space (cache locality, contiguous
// thread shares); input: the order of the packing (the behaviour before the
// sort existed, kept so that older results reproduce bit for bit).
enum class DiskOrder { spatial, input };
// Where cyclic loading starts from (docs/model.md#preparation). compress: the
// isotropic compression of the protocol, from a loose grid or from the
// positions of particles.packing. as_prepared: particles.packing is a
// checkpoint written by `ratchet prepare` (a sample at rest at P0); its whole
// state (positions, velocities, rotations, tangential springs, walls) is
// taken as it is, with no compression, ramp or reset of the springs.
enum class PrepStart { compress, as_prepared };

struct ParticleParams {
  int count = 400;
  double radius_mean = 0.01;      // m
  double radius_sd = 0.2;         // standard deviation / mean (docs/model.md §2: "variance 0.36" is ambiguous)
  double radius_min = 0.5;        // truncation, / mean (resampled outside)
  double radius_max = 1.5;        // truncation, / mean
  double density = 25.0;          // kg/m^2 (glass, 1 cm thick)
  std::uint64_t seed = 1;
  double initial_solid_fraction = 0.35;  // of the loose grid the packing starts from
  std::string packing;            // optional: start from a prepared packing (checkpoint file or "x y r" text)
};

struct ContactParams {
  double k_n = 2.0e6;             // N/m, normal stiffness (force = k_n * lens area / (R_i + R_j))
  double kt_over_kn = 0.33;       // k_t / k_n
  double mu = 0.1;                // Coulomb friction between disks
  double mu_wall = 0.0;           // Coulomb friction between disks and walls (paper: frictionless walls)
  double inv_gamma_n = 400.0;     // 1/gamma_n in t_s: normal viscous damping time
  double inv_gamma_t = 80.0;      // 1/gamma_t in t_s: tangential viscous damping time
  double inv_gamma_b = 400.0;     // 1/gamma_b in t_s: disk-wall normal damping time
  TangentialLaw tangential = TangentialLaw::classic;
};

struct WallParams {
  // Wall mass in units of the mass of one row of mean disks along the wall
  // (L / (2 R_mean) disks). Heavier walls are slower but never ring.
  double mass_rows = 2.0;
  // Wall viscous damping as a damping ratio of the wall on a packing of
  // stiffness ~ k_n (the wall mode of the box); see docs/model.md §4.2.
  double damping_ratio = 1.0;
};

struct PrepParams {
  // Friction between disks during the compression, then switched to
  // contact.mu and relaxed to rest again before loading. -1: contact.mu.
  // The control of the solid fraction: 0 (frictionless) gives the densest
  // random packing, larger values looser ones (docs/model.md#preparation).
  double mu = -1.0;
  PrepStart start = PrepStart::compress;
  // A solid fraction to reach (0: off): the compression is repeated on the
  // same disks with prep.mu chosen by bisection in [0, 1] until Phi is within
  // phi_tolerance of it (at most 10 trials; the closest is kept, and
  // prep.mu in the run's summary is the one chosen). Outside the range the
  // two ends reach, an error names that range.
  double phi_target = 0.0;
  double phi_tolerance = 0.002;
  double p0_ramp = 200.0;         // t_s over which the confining stress is ramped up
  double global_damping = 0.05;   // extra drag on disks during preparation, in 1/t_s
  double rest_ke = 1.0e-8;        // at rest: kinetic energy / (N * P0 * R_mean^2) below this ...
  double rest_stress = 1.0e-3;    // ... and |sigma_wall / P0 - 1| below this for both walls ...
  double rest_hold = 50.0;        // ... continuously for this long, in t_s
  double max_time = 2.0e5;        // give up (error) after this long, in t_s
};

struct LoadingParams {
  double p0 = 6.0e-4;             // confining stress P0 in units of k_n
  double delta_sigma = 0.2;       // maximum deviatoric stress, in units of P0
  double t0 = 2.0e4;              // loading period in t_s
  int cycles = 20;
};

struct IntegrationParams {
  Integrator integrator = Integrator::gear5;
  double dt_fraction = 0.5;       // dt as a fraction of the integrator's stability bound (<= 1)
  double dt = 0.0;                // s; when > 0 it replaces dt_fraction (refused above the bound)
  double skin = 0.05;             // Verlet-list skin, in units of the mean radius (docs/performance.md, "The list's skin")
  int threads = 1;
  DiskOrder disk_order = DiskOrder::spatial;  // fixed when the sample is made (not live)
};

struct OutputParams {
  int series_per_cycle = 100;     // rows of series.csv per loading cycle
  int checkpoint_every = 5;       // cycles between checkpoints (and one at exit)
  bool energy = true;             // energy ledger per cycle
  bool fields = false;            // per-cycle displacement field at disk centres
  bool contact_displacements = false;  // per-cycle embedded-point displacements at contacts
  int vtk_every = 0;              // cycles between VTK files (0 = none)
  bool vtk_ascii = false;         // VTK arrays as text instead of raw binary
};

// How a run's rate, M_R and zeta window is chosen (analysis.window,
// ratchet/steady_window.h).
enum class WindowRule {
  second_half,  // the cycles n/2 .. n, whatever the data
  steady,       // from the data: after the post-compaction transient (MSER)
};

struct AnalysisParams {
  int samples_per_cycle = 400;    // internal samples for A_H and the B_L/B_U fits
  double shakedown_ratio = 2.0e-3;  // shakedown: |d gamma/dN| < ratio * gamma_R
  double collapse_strain = 0.05;  // collapse: gamma_P beyond this, or an accelerating rate (below)
  // Accelerating (also collapse), from 15 cycles on: over the second half, the
  // per-cycle increments d gamma_P grow with N by more than accel_sigmas
  // standard errors of their fitted slope, and the median increment of the
  // last third exceeds accel_ratio times that of the first third. One jump on
  // a steady drift gives at most sqrt(3) standard errors (docs/model.md §8.8).
  double accel_sigmas = 3.0;
  double accel_ratio = 2.0;
  // A rattler has fewer than this many load-bearing contacts once the other
  // rattlers are removed (ratchet/rattlers.h); 3 for a frictionless packing.
  int rattler_contacts = 2;
  // The cycle-to-cycle correlations of the non-affine field and of the
  // vorticity (output.fields) are reported at lags 1..persistence_lags.
  int persistence_lags = 10;
  // The cycles the rate, M_R and zeta are taken over (docs/model.md §8.11).
  WindowRule window = WindowRule::second_half;
  // Ratchet contacts (docs/model.md §8.10): a whole-cycle contact slid in a
  // cycle when its sliding displacement exceeds ratchet_slip mean radii; it
  // is a ratchet contact once it has slid the same way ratchet_cycles cycles
  // in a row.
  int ratchet_cycles = 3;
  double ratchet_slip = 1.0e-6;
};

struct Scene {
  std::string name = "default";
  std::string description;
  ParticleParams particles;
  ContactParams contact;
  WallParams walls;
  PrepParams prep;
  LoadingParams loading;
  IntegrationParams integration;
  OutputParams output;
  AnalysisParams analysis;
};

inline Scene DefaultScene() { return Scene{}; }

const char* to_string(Integrator);
const char* to_string(TangentialLaw);
const char* to_string(DiskOrder);
const char* to_string(PrepStart);
const char* to_string(WindowRule);

}  // namespace ratchet
