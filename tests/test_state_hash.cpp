// Golden hashes of the whole dynamic state of every shipped scene
// (assets/scenes/, the paper's included), shortened: a few hundred steps of
// preparation (then aborted), then a few hundred steps of loading from that
// state with a cycle of 5 t_s (two full cycles and part of a third),
// under both tangential laws, both integrators, one and two threads. A
// refactoring of the engine must leave every bit as it was: the values
// below were recorded from the code before it. A change that means to
// change results (a new law, a fixed bug) records them again:
//   RATCHET_RECORD_STATE_HASHES=1 build/tests/ratchet_tests --gtest_filter='StateHash.*'
// prints the table to paste here.
//
// The state is read back from a checkpoint, field by field (struct padding
// left out): positions, rotations, velocities, the integrator's higher
// derivatives, the walls, the contact list with its tangential springs, the
// energy sums, time and step, the cycle records and the cycle in progress.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "contacts.h"
#include "disks.h"
#include "io/binary.h"
#include "observe/cycle_analysis.h"
#include "ratchet/fabric.h"
#include "ratchet/records.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "test_util.h"
#include "world.h"

namespace ratchet {
namespace {

struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  template <class T>
  void add(const T& v) {
    h = fnv1a(&v, sizeof v, h);
  }
  template <class T>
  void add_raw(const std::vector<T>& v) {  // T without padding
    add(v.size());
    if (!v.empty()) h = fnv1a(v.data(), v.size() * sizeof(T), h);
  }
};

// The dynamic state of `sim` through its checkpoint (format 3 and any later
// one that keeps this prefix).
std::uint64_t full_state_hash(const Simulation& sim, const std::string& file) {
  sim.save_checkpoint(file);
  const std::string data = test::slurp(file);
  std::filesystem::remove(file);
  BinaryReader b(data, file);
  for (int k = 0; k < 8; ++k) b.get<char>();
  const std::uint32_t format = b.get<std::uint32_t>();
  EXPECT_GE(format, 3u);
  b.get_str();  // version
  b.get_str();  // scene
  Hash h;
  for (int k = 0; k < 9; ++k) h.add_raw(b.get_vec<double>());  // r, inv_m, inv_I, x, y, phi, vx, vy, w
  h.add_raw(b.get_vec<int>());                                  // ids
  h.add(b.get<Walls>());                                        // doubles only
  for (const Pair& p : b.get_vec<Pair>()) {
    h.add(p.i), h.add(p.j), h.add(p.xi), h.add(p.nx), h.add(p.ny), h.add(p.fn), h.add(p.ft);
    h.add(p.touching), h.add(p.sliding);
  }
  for (const WallContact& c : b.get_vec<WallContact>()) {
    h.add(c.wall), h.add(c.disk), h.add(c.xi), h.add(c.fn), h.add(c.ft), h.add(c.touching), h.add(c.sliding);
  }
  h.add_raw(b.get_vec<double>());  // ref_x
  h.add_raw(b.get_vec<double>());  // ref_y
  h.add(b.get<double>());
  h.add(b.get<double>());
  h.add(b.get<std::int64_t>());    // builds
  h.add_raw(b.get_vec<int>());     // incident_start
  h.add_raw(b.get_vec<int>());     // incident
  h.add(b.get<std::int32_t>());    // integrator
  h.add(b.get<double>());          // dt
  h.add_raw(b.get_vec<double>());  // the integrator's state (the Gear derivatives)
  h.add(b.get<double>());          // drag
  h.add(b.get<EnergyAccumulators>());
  h.add(b.get<double>());          // time
  h.add(b.get<std::int64_t>());    // steps
  h.add(b.get<std::uint8_t>());    // prepared
  h.add(b.get<double>());
  h.add(b.get<double>());          // L0
  h.add(b.get<int>());             // cycle
  h.add(b.get<long long>());       // step in the cycle
  // By name: a column added to the records (or a field to the samples) adds
  // to the output, not to these results.
  for (const CycleRecord& r : b.get_vec<CycleRecord>()) {
    h.add(r.cycle);
    for (double v : {r.t, r.gamma_p, r.rate, r.eps1, r.eps2, r.eps1_r, r.eps2_r, r.gamma_r, r.m_r, r.zeta, r.a_h, r.b_l,
                     r.b_u, r.sliding_mean, r.sliding_peak, r.phi, r.z, r.work, r.d_kinetic, r.d_elastic, r.friction,
                     r.viscous, r.imbalance, r.rattlers, r.z_nr, r.overlap_mean})
      h.add(v);
  }
  for (const CycleSample& c : b.get_vec<CycleSample>()) h.add(c.q), h.add(c.gamma), h.add(c.sliding);
  for (int k = 0; k < 2; ++k) h.add(b.get<double>());  // eps_peak
  if (format >= 5) b.get<Fabric>();                      // the peak's fabric: an observer, as the columns
  for (int k = 0; k < 2; ++k) h.add(b.get<double>());  // e_kin0, e_el0
  h.add(b.get<EnergyAccumulators>());
  for (int k = 0; k < 4; ++k) h.add_raw(b.get_vec<double>());  // x_start, y_start, field_dx, field_dy
  struct Embedded {
    int i, j;
    double c[6];
  };
  h.add_raw(b.get_vec<Embedded>());
  h.add_raw(b.get_vec<EmbeddedContactDisplacement>());
  h.add_raw(b.get_vec<std::uint8_t>());  // rattlers of the cycle so far
  h.add_raw(b.get_vec<std::uint8_t>());  // and of the last one
  const PackingState st = b.get<PackingState>();
  for (double v : {st.phi, st.phi_net, st.z, st.z_nr, st.rattler_fraction, st.overlap_mean}) h.add(v);
  h.add(st.rattlers);
  return h.h;
}

std::vector<std::filesystem::path> shipped_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(RATCHET_SOURCE_DIR "/assets/scenes"))
    if (e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// scene/law/integrator -> {after the preparation's steps, after the loading's}.
const std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> kGolden = {
    {"base_n400/classic/gear5", {0xea111f443058434bull, 0x3081049e12aa0436ull}},
    {"base_n400/classic/verlet", {0x494add54655916ddull, 0x402726219e6db5eaull}},
    {"base_n400/objective/gear5", {0xea111f443058434bull, 0x3081049e12aa0436ull}},
    {"base_n400/objective/verlet", {0x494add54655916ddull, 0x402726219e6db5eaull}},
    {"collapse/classic/gear5", {0xc7f393a9dc2fb945ull, 0xe8285c768a73a8e2ull}},
    {"collapse/classic/verlet", {0xb6af3f75b42fb126ull, 0x4cd7e10277b084bcull}},
    {"collapse/objective/gear5", {0x7453cc49fdbed8e9ull, 0x63134e6cced959beull}},
    {"collapse/objective/verlet", {0x001b262691810966ull, 0xf4e9dab1bfac8928ull}},
    {"n400/classic/gear5", {0xc7f393a9dc2fb945ull, 0xaf55661092642512ull}},
    {"n400/classic/verlet", {0xb6af3f75b42fb126ull, 0x174dba05f736c511ull}},
    {"n400/objective/gear5", {0x7453cc49fdbed8e9ull, 0x55173b202367f4f3ull}},
    {"n400/objective/verlet", {0x001b262691810966ull, 0x65b3e7fec6d9dc58ull}},
    {"paper/area_vs_ds/classic/gear5", {0xfde3e05343a97157ull, 0xad49ab33139a0981ull}},
    {"paper/area_vs_ds/classic/verlet", {0xfac6b260f2027b11ull, 0x919da73571631775ull}},
    {"paper/area_vs_ds/objective/gear5", {0xfde3e05343a97157ull, 0xad49ab33139a0981ull}},
    {"paper/area_vs_ds/objective/verlet", {0xfac6b260f2027b11ull, 0x919da73571631775ull}},
    {"paper/rate_vs_kt/classic/gear5", {0x6cc862434a0af69eull, 0xf6fed1bd7c19c1d1ull}},
    {"paper/rate_vs_kt/classic/verlet", {0xd0a5dad178398c71ull, 0x89e9a1e7a62914b7ull}},
    {"paper/rate_vs_kt/objective/gear5", {0x6cc862434a0af69eull, 0xf6fed1bd7c19c1d1ull}},
    {"paper/rate_vs_kt/objective/verlet", {0xd0a5dad178398c71ull, 0x89e9a1e7a62914b7ull}},
    {"paper/rate_vs_mu/classic/gear5", {0x6cc862434a0af69eull, 0x60042e62aa945965ull}},
    {"paper/rate_vs_mu/classic/verlet", {0xd0a5dad178398c71ull, 0x5ce49b7518367c32ull}},
    {"paper/rate_vs_mu/objective/gear5", {0x6cc862434a0af69eull, 0x60042e62aa945965ull}},
    {"paper/rate_vs_mu/objective/verlet", {0xd0a5dad178398c71ull, 0x5ce49b7518367c32ull}},
    {"paper/rate_vs_p0/classic/gear5", {0x6cc862434a0af69eull, 0xf6fed1bd7c19c1d1ull}},
    {"paper/rate_vs_p0/classic/verlet", {0xd0a5dad178398c71ull, 0x89e9a1e7a62914b7ull}},
    {"paper/rate_vs_p0/objective/gear5", {0x6cc862434a0af69eull, 0xf6fed1bd7c19c1d1ull}},
    {"paper/rate_vs_p0/objective/verlet", {0xd0a5dad178398c71ull, 0x89e9a1e7a62914b7ull}},
    {"paper/resilient_vs_ds/classic/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"paper/resilient_vs_ds/classic/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"paper/resilient_vs_ds/objective/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"paper/resilient_vs_ds/objective/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"paper/resilient_vs_n/classic/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"paper/resilient_vs_n/classic/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"paper/resilient_vs_n/objective/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"paper/resilient_vs_n/objective/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"paper/shear_limit_loop/classic/gear5", {0x84e8f6b275c516d6ull, 0x10c3fd30a4aab7b7ull}},
    {"paper/shear_limit_loop/classic/verlet", {0x330991519ce2fb82ull, 0x2a2f308400152bb9ull}},
    {"paper/shear_limit_loop/objective/gear5", {0x84e8f6b275c516d6ull, 0x10c3fd30a4aab7b7ull}},
    {"paper/shear_limit_loop/objective/verlet", {0x330991519ce2fb82ull, 0x2a2f308400152bb9ull}},
    {"ratcheting/classic/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"ratcheting/classic/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"ratcheting/objective/gear5", {0x33f7cc80adecc3c7ull, 0x63adc7c07f2c9a45ull}},
    {"ratcheting/objective/verlet", {0x089c652618f7c09aull, 0xfeb4b957f691c1cfull}},
    {"shakedown/classic/gear5", {0xc7f393a9dc2fb945ull, 0x7acc3f4ff59a1aa8ull}},
    {"shakedown/classic/verlet", {0xb6af3f75b42fb126ull, 0x8f8c50956213a7ffull}},
    {"shakedown/objective/gear5", {0x7453cc49fdbed8e9ull, 0x7b37363b5e5ba9d3ull}},
    {"shakedown/objective/verlet", {0x001b262691810966ull, 0x578cc54bd9366b33ull}},
    {"two_disks/classic/gear5", {0x61bc0ecc43d416d3ull, 0xb27aa55ad0f667c9ull}},
    {"two_disks/classic/verlet", {0x2d926e3673f7c9c5ull, 0x9b924049916bff46ull}},
    {"two_disks/objective/gear5", {0x61bc0ecc43d416d3ull, 0xb27aa55ad0f667c9ull}},
    {"two_disks/objective/verlet", {0x2d926e3673f7c9c5ull, 0x9b924049916bff46ull}},
    {"vortex_cells/classic/gear5", {0x33f7cc80adecc3c7ull, 0xa9a433f2c7ae3f32ull}},
    {"vortex_cells/classic/verlet", {0x089c652618f7c09aull, 0x3ed8c915d63bb670ull}},
    {"vortex_cells/objective/gear5", {0x33f7cc80adecc3c7ull, 0xa9a433f2c7ae3f32ull}},
    {"vortex_cells/objective/verlet", {0x089c652618f7c09aull, 0x3ed8c915d63bb670ull}},
};

TEST(StateHash, ShippedScenesMatchTheRecordedHashes) {
  const bool record = std::getenv("RATCHET_RECORD_STATE_HASHES") != nullptr;
  const std::string file = ::testing::TempDir() + "/ratchet_state_hash.ckpt";
  const auto scenes = shipped_scenes();
  ASSERT_GE(scenes.size(), 7u);
  int compared = 0;
  std::map<std::string, std::uint64_t> classic;
  for (const auto& path : scenes) {
    const std::string name = std::filesystem::relative(path, RATCHET_SOURCE_DIR "/assets/scenes").replace_extension().string();
    for (TangentialLaw law : {TangentialLaw::classic, TangentialLaw::objective}) {
      for (Integrator integ : {Integrator::gear5, Integrator::verlet}) {
        const std::string key = name + "/" + to_string(law) + "/" + to_string(integ);
        Scene sc = load_scene(path.string());
        const bool packed = !sc.particles.packing.empty();
        sc.contact.tangential = law;
        sc.integration.integrator = integ;
        sc.analysis.samples_per_cycle = 40;
        sc.output.series_per_cycle = 20;
        sc.loading.t0 = 5.0;  // t_s: a cycle of a few hundred steps
        std::uint64_t hash[2][2] = {};
        for (int threads : {1, 2}) {
          Simulation sim(sc);
          sim.set_threads(threads, 0);  // the threaded step even on small packings
          int checks = 0;
          try {
            sim.prepare([&](double) { return ++checks < 12; });
          } catch (const RunError&) {
          }
          hash[threads - 1][0] = full_state_hash(sim, file);
          sim.skip_preparation();
          const long long steps = 5 * sim.scales().steps_per_cycle / 2;
          int cycles = 0;
          for (long long s = 0; s < steps; ++s) cycles += sim.step();
          EXPECT_EQ(cycles, 2) << key;
          hash[threads - 1][1] = full_state_hash(sim, file);
        }
        EXPECT_EQ(hash[1][0], hash[0][0]) << key << ": two threads, preparation";
        EXPECT_EQ(hash[1][1], hash[0][1]) << key << ": two threads, loading";
        // From a packing file the disks touch from the first step, the walls
        // too, with friction: the tangential law must show (from a loose grid
        // they meet no contact in so few steps).
        if (packed) {
          if (law == TangentialLaw::classic) classic[name + to_string(integ)] = hash[0][1];
          else EXPECT_NE(hash[0][1], classic[name + to_string(integ)]) << key << ": the law left no trace";
        }
        if (record) {
          std::printf("    {\"%s\", {0x%016llxull, 0x%016llxull}},\n", key.c_str(),
                      static_cast<unsigned long long>(hash[0][0]), static_cast<unsigned long long>(hash[0][1]));
          continue;
        }
        const auto it = kGolden.find(key);
        ASSERT_NE(it, kGolden.end()) << key << " has no recorded hash (a new scene: record them, see the top)";
        EXPECT_EQ(hash[0][0], it->second.first) << key << ": after the preparation's steps";
        EXPECT_EQ(hash[0][1], it->second.second) << key << ": after the loading's steps";
        ++compared;
      }
    }
  }
  if (!record) {
    EXPECT_EQ(compared, static_cast<int>(kGolden.size())) << "a recorded scene is no longer shipped";
  }
}

}  // namespace
}  // namespace ratchet
