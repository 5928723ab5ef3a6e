// World: disks, walls, contacts and the integrator, advanced one time step at
// a time. Knows nothing of the loading protocol or of measurements beyond the
// energy accumulators the ledger needs; Simulation drives it.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>

#include "clock.h"
#include "contact_law.h"
#include "contacts.h"
#include "disks.h"
#include "integrators.h"
#include "pair_force.h"
#include "step_team.h"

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
  Clock clock;                   // dt and time (clock.h); step() ticks it
  std::int64_t steps = 0;
  int threads = 1;
  // Smallest contact list worth a parallel loop: below it the loops' fork and
  // join cost more than they save (and oversubscribed cores make it worse).
  // Results do not depend on it.
  int parallel_min_pairs = 2048;
  // Cut the threads' shares where their measured work times per step say
  // the shares take equal times (step_team.h, rebalance_shares), at each
  // rebuild; else at equal pair counts. Results do not depend on it.
  bool balance_shares = true;
  // The pair loop four pairs at a time in AVX2 registers (bit-identical to
  // the scalar loop; tests switch it off to compare). On where the CPU has
  // AVX2, unless the environment sets RATCHET_SIMD=0.
  bool simd = default_simd();
  static bool default_simd();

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
  // Disks whose pairs span more than one thread's share in the last parallel
  // force evaluation (for tests and benchmarks).
  std::size_t shared_disks() const { return shared_list_.size(); }
  // Totals over the steps timed since the last reset (steps without a
  // rebuild; in a threaded run those the share balance timed): each
  // member's work (ticks, waits left out) and its three phases (predictor
  // and staleness scan; pair forces and walls; the corrector with what
  // precedes it), the steps' whole time (in the team, from member 0), and
  // their count. One member in a serial run.
  struct TeamTimes {
    std::vector<std::uint64_t> work;
    std::vector<std::array<std::uint64_t, 3>> phase;
    std::uint64_t step = 0;
    std::int64_t steps = 0;
  };
  TeamTimes team_times() const;  // from the members' work logs
  void reset_team_times();
  const std::vector<double>& share_fractions() const { return share_f_; }
  // The threads of the parallel step (made for `threads` members when first
  // asked, and again when the count changes); other parallel scans of the
  // World (the run checks) run on it too.
  StepTeam& team() const;
  // Thread t's disks [disk_cut(t), disk_cut(t + 1)) in the parallel step, so
  // that other parallel scans of the disks (the run checks) keep each
  // thread on its own cache lines; an even split before the first step.
  int disk_cut(int t) const {
    const int n = static_cast<int>(disks.size());
    if (static_cast<int>(cut_.size()) == threads + 1 && cut_.back() == n) return cut_[t];
    return static_cast<int>(static_cast<long long>(n) * t / threads);
  }
  // check_world's record (run_checks.cpp) from its last full scan of the
  // pairs of contact list `build`: the smallest d - max(r_i, r_j) over them
  // and the largest displacement since the list's build at that time. A
  // cache of the checks, not state: never saved, and a World without it
  // scans again.
  struct PairClearance {
    std::int64_t build = -1;
    double clearance = 0.0, moved = 0.0;
  };
  mutable PairClearance pair_clearance;
  // The run checks' scan of the disks (check_world, run_checks.cpp) over
  // [begin, end): bad = 1 if any may have a non-finite state or force (also
  // when a disk's values sum past the largest double: the serial scan then
  // decides), their kinetic energy (summed in this range's order), the
  // extent of their centres, and the largest squared displacement since the
  // list's build (-1: no list).
  struct DiskScan {
    int bad = 0;
    double ke = 0.0;
    double x_min = std::numeric_limits<double>::infinity(), x_max = -std::numeric_limits<double>::infinity();
    double y_min = std::numeric_limits<double>::infinity(), y_max = -std::numeric_limits<double>::infinity();
    double moved2 = -1.0;
  };
  DiskScan scan_disks(int begin, int end) const;
  // Set before a step that check_world follows: the parallel step's members
  // then scan their own disks right after the corrector, while the lines
  // are still in their caches, instead of a separate parallel pass after
  // the step, with its own start and cache misses. The step
  // clears it. disk_scan holds the members' parts (together every disk) of
  // the state the step left, the state of step disk_scan_step: check_world
  // uses them when that is still the current step. A cache, never saved.
  bool scan_with_step = false;
  std::vector<DiskScan> disk_scan;
  std::int64_t disk_scan_step = -1;

 private:
  // Law: the tangential law's policy type (laws/laws.h).
  template <bool Friction, bool Ledger, class Law>
  void pair_forces();
  template <bool Friction, bool Ledger, class Law>
  void pair_forces_team(int t, bool owners_sum);
  void sum_shared(int s);
  template <class F>
  void dispatch(F&& f);
  void step_parallel();
  // step_parallel's parts, as each team member t runs them (world_parallel.cpp).
  struct ParallelStep {
    bool built = false;  // the list has a reference state (a first build happened)
    bool setup = false;  // the shares are not those of this list and team
    bool scan = false;   // scan_with_step
    bool timed = false;  // the members' work times go to the share balance
  };
  void member_predict(int t, bool built);
  void member_rebuild(int t, bool stale);
  void member_forces_with_drag(int t, bool scan);
  void member_forces(int t, bool scan, std::array<std::uint64_t, 3>& phase);
  void parallel_setup();
  bool parallel_ready() const;
  bool derived_stale() const;  // the derived arrays are not those of the current disks and pairs
  void add_ledger_blocks();
  template <bool Ledger, bool Record>
  void wall_forces();  // for the scene's tangential law:
  template <bool Ledger, bool Record, class Law>
  void wall_forces_with();
  void add_wall_records(int begin, int end);
  void add_wall_ledger();
  void derive();         // the derived arrays below, for the current disks and pairs
  void derive_shares();  // the parallel loop's shares, for the current pairs and threads
  void drag_forces();
  std::unique_ptr<TimeIntegrator> integrator_;
  mutable std::unique_ptr<StepTeam> team_;
  Integrator kind_ = Integrator::gear5;
  // Per wall contact (same index as contacts.walls), what step_parallel's
  // wall forces add later: force, torque subtracted, ledger terms.
  struct WallOut {
    double fx = 0.0, fy = 0.0, tq = 0.0, viscous_n = 0.0, viscous_t = 0.0, friction = 0.0;
  };
  std::vector<WallOut> wall_out_;
  std::vector<PairOut> pair_out_;  // parallel loop: contributions of pairs with a shared disk
  std::vector<double> block_sums_;        // [2 per ledger block] (parallel loop, ledger only)
  // Derived from the disks and the pair list, so the force loop divides once
  // per pair instead of five times: 1 / r per disk; per pair (same index as
  // contacts.pairs) the effective mass 1 / (1/m_i + 1/m_j) and 1 / (r_i + r_j).
  // Valid for the contact list of build derived_builds_.
  std::vector<double> inv_r_, pair_meff_, pair_inv_rs_;
  std::vector<double> mass_, inertia_;  // 1 / inv_m and 1 / inv_I per disk (scan_disks)
  std::int64_t derived_builds_ = -1;
  // The parallel loop's shares (derive_shares()): thread t's disks
  // [cut_[t], cut_[t+1]) and pairs [pair_cut_[t], pair_cut_[t+1]); per disk
  // whether its pairs span shares; those disks. Valid for derived_threads_
  // threads (0: not made for this contact list).
  std::vector<int> cut_, pair_cut_, shared_cut_;  // shared_cut_: thread t's shared disks, in shared_list_
  std::vector<double> max2_;  // per thread, the largest squared displacement in its disks (step_parallel)
  // Per thread, its share's fraction of the pairs (derive_shares) and the
  // work times (ticks, waits left out) of its last steps with that share.
  struct WorkLog {
    alignas(64) std::vector<std::uint32_t> ticks;
    std::size_t next = 0;
    std::uint64_t total = 0;  // since reset_team_times(), for team_times()
    std::array<std::uint64_t, 3> phase{};
  };
  std::uint64_t timed_step_ticks_ = 0;  // the timed steps' whole time (member 0), for team_times()
  std::int64_t timed_steps_ = 0;
  std::vector<double> share_f_;
  std::vector<WorkLog> work_log_;
  void log_work(int t, const std::array<std::uint64_t, 3>& phase);
  std::vector<std::uint8_t> shared_;
  std::vector<int> shared_list_;
  int derived_threads_ = 0;
};

// The force loop's template for the current law and options (without
// friction the tangential law does not enter: compiled once, as the classic one).
template <class F>
inline void World::dispatch(F&& f) {
  const bool fr = law.friction();
  if (ledger) {
    if (!fr) f.template operator()<false, true, ClassicTangential>();
    else with_tangential_law(law.law, [&]<class Law>() { f.template operator()<true, true, Law>(); });
  } else {
    if (!fr) f.template operator()<false, false, ClassicTangential>();
    else with_tangential_law(law.law, [&]<class Law>() { f.template operator()<true, false, Law>(); });
  }
}

}  // namespace ratchet
