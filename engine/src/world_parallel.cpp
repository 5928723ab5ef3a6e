// The threaded step (World::step_parallel) and what it runs on: the
// members' shares of the disks and pairs, the parallel pair loop with the
// sums of the disks the shares share, the team's barriers, the members'
// work times for the share balance. The same operations on the same values
// as the serial step (world.cpp), in the same order, so the same bits.
#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <vector>

#include "pair_force.h"
#include "world.h"

namespace ratchet {

// The parallel loop's shares: thread t owns the disks [cut_[t], cut_[t+1])
// and the pairs whose first disk it owns, which (pairs sorted by (i, j)) are
// the contiguous range [pair_cut_[t], pair_cut_[t+1]); the cuts fall where
// the shares hold about as many pairs each. A disk is shared when its pairs
// fall in more than one share. With the disks in spatial order
// (integration.disk_order) a share is a compact region and only disks along
// its edge are shared; in any order the results are the same, only slower.
// The integrator runs on the same disk ranges, so a thread's disks stay in
// its core's cache from one step to the next.
void World::derive_shares() {
  const int n = static_cast<int>(disks.size()), np = static_cast<int>(contacts.pairs.size());
  const int T = threads;
  cut_.assign(T + 1, n);
  pair_cut_.assign(T + 1, np);
  cut_[0] = pair_cut_[0] = 0;
  // Equal pair counts give the last share more disks (a pair is its lower
  // disk's, so the last disks have few) and its member the shared disks'
  // sums, so its member finished last. So the fractions follow
  // the members' measured work (median per step, robust to a preempted
  // step) since the last cuts.
  if (share_f_.size() != static_cast<std::size_t>(T)) share_f_.assign(T, 1.0 / T);
  if (work_log_.size() != static_cast<std::size_t>(T)) work_log_.assign(T, WorkLog{});
  if (balance_shares) {
    std::vector<double> busy(T, 0.0);
    for (int t = 0; t < T; ++t) {
      std::vector<std::uint32_t> v = work_log_[t].ticks;
      if (v.size() < 16) continue;  // too few steps to say: keep the fractions
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      busy[t] = v[v.size() / 2];
    }
    share_f_ = rebalance_shares(share_f_, busy);
  } else {
    share_f_.assign(T, 1.0 / T);
  }
  for (WorkLog& w : work_log_) w.ticks.clear(), w.next = 0;  // the totals stay
  // Cuts at whole ledger blocks, so each block's ledger sum is one thread's
  // (ChunkSink); a disk whose pairs a cut divides is shared.
  double f_below = 0.0;
  for (int t = 1; t < T; ++t) {
    f_below += share_f_[t - 1];
    const long long target = std::llround(static_cast<double>(np) * f_below);
    const int k = std::max(pair_cut_[t - 1], std::min(np, static_cast<int>((target + kLedgerBlock / 2) / kLedgerBlock) *
                                                               kLedgerBlock));
    pair_cut_[t] = k;
    cut_[t] = std::max(cut_[t - 1], k < np ? contacts.pairs[k].i : n);
  }
  std::vector<int> owner(n, -1);  // -1 no pair, -2 shared, else the thread
  for (int t = 0; t < T; ++t)
    for (int k = pair_cut_[t]; k < pair_cut_[t + 1]; ++k) {
      const Pair& p = contacts.pairs[k];
      for (int a : {p.i, p.j}) owner[a] = owner[a] == -1 || owner[a] == t ? t : -2;
    }
  shared_.assign(n, 0);
  shared_list_.clear();
  for (int a = 0; a < n; ++a)
    if (owner[a] == -2) shared_[a] = 1, shared_list_.push_back(a);
  // Thread t sums the shared disks of its own range (step_parallel).
  shared_cut_.assign(T + 1, 0);
  for (int t = 0; t <= T; ++t)
    shared_cut_[t] = static_cast<int>(std::lower_bound(shared_list_.begin(), shared_list_.end(), cut_[t]) -
                                      shared_list_.begin());
  derived_threads_ = T;
}

// What the parallel loops need for the current contact list and thread
// count (serial: one thread runs it while the others wait).
void World::parallel_setup() {
  if (derived_stale()) derive();
  if (derived_threads_ != threads || cut_.size() != static_cast<std::size_t>(threads) + 1 ||
      cut_.back() != static_cast<int>(disks.size()))
    derive_shares();
  const std::size_t np = contacts.pairs.size();
  pair_out_.resize(np);
  if (ledger) block_sums_.resize(2 * ((np + kLedgerBlock - 1) / kLedgerBlock));
}

// Whether parallel_setup() has nothing to do.
bool World::parallel_ready() const {
  const std::size_t np = contacts.pairs.size();
  return !derived_stale() && derived_threads_ == threads && cut_.size() == static_cast<std::size_t>(threads) + 1 &&
         cut_.back() == static_cast<int>(disks.size()) && pair_out_.size() == np &&
         (!ledger || block_sums_.size() == 2 * ((np + kLedgerBlock - 1) / kLedgerBlock));
}

// The parallel pair loop's part for team member t (after parallel_setup(),
// with the forces zeroed): its share of the pairs; with owners_sum false it
// then returns after a barrier with every disk's pair forces summed.
template <bool Friction, bool Ledger, class Law>
void World::pair_forces_team(int t, bool owners_sum) {
  Pair* pairs = contacts.pairs.data();
  double* fx = disks.fx.data();
  double* fy = disks.fy.data();
  double* tq = disks.tq.data();
  const PairArgs a{pairs, &disks, inv_r_.data(), pair_meff_.data(), pair_inv_rs_.data(), &law, clock.dt};
  ChunkSink<Ledger> sink{fx, fy, tq, shared_.data(), pair_out_.data(), block_sums_.data()};
  const int* pair_cut = pair_cut_.data();
  double* block_sums = block_sums_.data();
  if constexpr (Ledger)  // an empty share may start at np, inside the last block: it has none
    for (int b = pair_cut[t] / kLedgerBlock; pair_cut[t] < pair_cut[t + 1] && b * kLedgerBlock < pair_cut[t + 1]; ++b)
      block_sums[2 * b] = block_sums[2 * b + 1] = 0.0;
  if (simd) pair_range_avx2<Friction, Ledger, Law>(a, pair_cut[t], pair_cut[t + 1], sink);
  else pair_range<Friction, Ledger, Law>(a, pair_cut[t], pair_cut[t + 1], sink);
  sink.flush();
  if (!owners_sum) {
    // Pair forces of the shares' pairs all in, then the shared disks' sums.
    team_->barrier();
    const long long nshared = static_cast<long long>(shared_list_.size()), T = threads;
    for (long long q = nshared * t / T; q < nshared * (t + 1) / T; ++q) sum_shared(shared_list_[q]);
    team_->barrier();
  }
}

// The serial loop's sum for shared disk s: its pairs' recorded
// contributions in ascending pair order.
void World::sum_shared(int s) {
  const Pair* pairs = contacts.pairs.data();
  const PairOut* out = pair_out_.data();
  const int* start = contacts.incident_start.data();
  const int* inc = contacts.incident.data();
  double sx = 0.0, sy = 0.0, st = 0.0;
  for (int q = start[s]; q < start[s + 1]; ++q) {
    const int k = inc[q];
    if (!pairs[k].touching) continue;
    if (pairs[k].i == s) {
      sx += out[k].fx;
      sy += out[k].fy;
      st += out[k].ti;
    } else {
      sx -= out[k].fx;
      sy -= out[k].fy;
      st += out[k].tj;
    }
  }
  disks.fx[s] = sx;
  disks.fy[s] = sy;
  disks.tq[s] = st;
}

void World::add_ledger_blocks() {
  for (std::size_t b = 0; b < block_sums_.size(); b += 2) {
    energy.viscous += block_sums_[b];
    energy.friction += block_sums_[b + 1];
  }
}

// World::step() for several threads: the whole step in one run of the
// team (step_team.h: threads that stay up between steps), with two barriers
// and the run's end (more with a rebuild). Each member predicts and corrects
// its own range of disks (the same ranges as its pair share), scans them for
// the list's staleness, and runs its pair share; the list's rows are shared
// out, and the walls' forces go to the first member done with its share.
// The same operations on the same values as the serial step, in the same
// order, so the same bits.
void World::step_parallel() {
  const int n = static_cast<int>(disks.size());
  if (static_cast<int>(cut_.size()) != threads + 1 || cut_.back() != n) {
    // Ranges until the first derive_shares(): any split gives the same results.
    std::vector<int> even(threads + 1);
    for (int t = 0; t <= threads; ++t) even[t] = disk_cut(t);  // cut_ not valid: the even split
    cut_.swap(even);
    derived_threads_ = 0;
  }
  ParallelStep ps;
  ps.built = contacts.ref_x.size() == disks.size();
  ps.setup = !parallel_ready();
  max2_.assign(threads, 0.0);
  ps.scan = scan_with_step;
  if (ps.scan) disk_scan.assign(threads, DiskScan{}), disk_scan_step = steps + 1;
  StepTeam& team = this->team();
  // Each member's work time in this step (its waits left out), for the
  // share balance; not on steps that rebuild or set up.
  ps.timed = balance_shares && drag == 0.0 && work_log_.size() == static_cast<std::size_t>(threads);
  const std::int64_t builds = contacts.builds;
  const std::uint64_t run_start = ticks();
  team.run([&](int t) {
    std::array<std::uint64_t, 3> phase{};  // predictor, pairs, finish
    std::uint64_t start = ticks();
    member_predict(t, ps.built);
    phase[0] = ticks() - start;
    team.barrier();
    // Every member reaches the same verdict from the same numbers: what
    // they read (max2_, the walls, the list's reference state) changes only
    // in rebuild_end(), after the next barrier.
    const bool stale = !ps.built || contacts.stale_given(*std::max_element(max2_.begin(), max2_.end()), walls);
    if (stale || ps.setup) member_rebuild(t, stale);
    if (drag > 0.0) {
      member_forces_with_drag(t, ps.scan);
    } else {
      member_forces(t, ps.scan, phase);
      if (ps.timed && !stale && !ps.setup) log_work(t, phase);
    }
  });
  if (ps.timed && !ps.setup && contacts.builds == builds) timed_step_ticks_ += ticks() - run_start, ++timed_steps_;
}

// Member t's predictor over its disks (the walls: member 0), its part of the
// list's staleness scan, its disks' forces zeroed.
void World::member_predict(int t, bool built) {
  TimeIntegrator& integ = *integrator_;
  const int b = cut_[t], e = cut_[t + 1];
  integ.predict_disks(disks, b, e, clock.dt);
  if (t == 0) integ.predict_walls(walls, clock.dt);
  if (built) max2_[t] = contacts.max_displacement2(disks, b, e);
  std::fill(disks.fx.begin() + b, disks.fx.begin() + e, 0.0);
  std::fill(disks.fy.begin() + b, disks.fy.begin() + e, 0.0);
  std::fill(disks.tq.begin() + b, disks.tq.begin() + e, 0.0);
}

// A stale list rebuilt, its rows shared out (the same list as one thread's;
// a serial rebuild was the largest part of a threaded step that only one
// thread ran); then the shares for it. Ends at a barrier.
void World::member_rebuild(int t, bool stale) {
  StepTeam& team = *team_;
  if (stale) {
    if (t == 0) contacts.rebuild_begin(disks, walls, threads);
    team.barrier();
    contacts.rebuild_rows(disks, t);
    team.barrier();
  }
  if (t == 0) {
    if (stale) contacts.rebuild_end(disks, walls);
    parallel_setup();
  }
  team.barrier();
}

// Preparation's drag (its ledger sum runs over every disk in order): the
// pair sums complete, then drag and walls on one thread, then each member's
// corrector.
void World::member_forces_with_drag(int t, bool scan) {
  TimeIntegrator& integ = *integrator_;
  dispatch([&]<bool Friction, bool Ledger, class Law>() { pair_forces_team<Friction, Ledger, Law>(t, false); });
  if (t == 0) {
    if (ledger) add_ledger_blocks();
    drag_forces();
    if (ledger) wall_forces<true, false>();
    else wall_forces<false, false>();
    integ.correct_walls(walls, clock.dt);
  }
  team_->barrier();
  integ.correct_disks(disks, cut_[t], cut_[t + 1], clock.dt);
  if (scan) disk_scan[t] = scan_disks(cut_[t], cut_[t + 1]);
}

// The walls' forces into records while the shares run (they need only the
// predicted state), by the first member done with its share; after one
// barrier each member finishes its own disks: the shared ones' pair sums,
// then the wall records, in the serial order, then the corrector. phase[1]
// and phase[2]: the times of the two parts.
void World::member_forces(int t, bool scan, std::array<std::uint64_t, 3>& phase) {
  TimeIntegrator& integ = *integrator_;
  StepTeam& team = *team_;
  std::uint64_t start = ticks();
  dispatch([&]<bool Friction, bool Ledger, class Law>() { pair_forces_team<Friction, Ledger, Law>(t, true); });
  if (team.claim()) {
    if (ledger) wall_forces<true, true>();
    else wall_forces<false, true>();
  }
  phase[1] = ticks() - start;
  team.barrier();
  start = ticks();
  for (int q = shared_cut_[t]; q < shared_cut_[t + 1]; ++q) sum_shared(shared_list_[q]);
  add_wall_records(cut_[t], cut_[t + 1]);
  integ.correct_disks(disks, cut_[t], cut_[t + 1], clock.dt);
  if (scan) disk_scan[t] = scan_disks(cut_[t], cut_[t + 1]);
  if (t == 0) {
    if (ledger) add_ledger_blocks(), add_wall_ledger();
    integ.correct_walls(walls, clock.dt);
  }
  phase[2] = ticks() - start;
}

World::TeamTimes World::team_times() const {
  TeamTimes tt;
  for (const WorkLog& w : work_log_) tt.work.push_back(w.total), tt.phase.push_back(w.phase);
  tt.step = timed_step_ticks_;
  tt.steps = timed_steps_;
  return tt;
}

void World::reset_team_times() {
  timed_step_ticks_ = 0;
  timed_steps_ = 0;
  for (WorkLog& w : work_log_) w.total = 0, w.phase = {};
}

void World::log_work(int t, const std::array<std::uint64_t, 3>& phase) {
  WorkLog& w = work_log_[t];
  const std::uint64_t ticks = phase[0] + phase[1] + phase[2];
  w.total += ticks;
  for (int q = 0; q < 3; ++q) w.phase[q] += phase[q];
  const std::uint32_t v = static_cast<std::uint32_t>(std::min<std::uint64_t>(ticks, UINT32_MAX));
  constexpr std::size_t kSteps = 256;  // the last steps since the cuts
  if (w.ticks.size() < kSteps) w.ticks.push_back(v);
  else w.ticks[w.next] = v, w.next = (w.next + 1) % kSteps;
}

StepTeam& World::team() const {
  if (!team_ || team_->size() != threads) {
    team_.reset();  // its threads joined before new ones start
    team_ = std::make_unique<StepTeam>(threads);
  }
  return *team_;
}

// The parallel pair loop's instances World::pair_forces (world.cpp) runs.
#define RATCHET_PAIR_FORCES_TEAM(FRICTION, LEDGER, LAW) \
  template void World::pair_forces_team<FRICTION, LEDGER, LAW>(int, bool);
#define RATCHET_PAIR_FORCES_TEAM_LAW(LAW) RATCHET_PAIR_FORCES_TEAM(true, false, LAW) RATCHET_PAIR_FORCES_TEAM(true, true, LAW)
RATCHET_TANGENTIAL_LAWS(RATCHET_PAIR_FORCES_TEAM_LAW)
RATCHET_PAIR_FORCES_TEAM(false, false, ClassicTangential)
RATCHET_PAIR_FORCES_TEAM(false, true, ClassicTangential)
#undef RATCHET_PAIR_FORCES_TEAM_LAW
#undef RATCHET_PAIR_FORCES_TEAM

}  // namespace ratchet
