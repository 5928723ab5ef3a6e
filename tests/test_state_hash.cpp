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
  EXPECT_GE(b.get<std::uint32_t>(), 3u);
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
  for (const CycleRecord& r : b.get_vec<CycleRecord>()) {
    h.add(r.cycle);
    h.h = fnv1a(&r.t, sizeof(CycleRecord) - offsetof(CycleRecord, t), h.h);  // doubles from t on
  }
  h.add_raw(b.get_vec<CycleSample>());
  for (int k = 0; k < 4; ++k) h.add(b.get<double>());  // eps_peak, e_kin0, e_el0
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
    {"base_n400/classic/gear5", {0xca72fd6e7fd95aabull, 0x221e4b438b1f08c7ull}},
    {"base_n400/classic/verlet", {0x0f1a9f02cb6ad47dull, 0x927a0b85a5cb8c7full}},
    {"base_n400/objective/gear5", {0xca72fd6e7fd95aabull, 0x221e4b438b1f08c7ull}},
    {"base_n400/objective/verlet", {0x0f1a9f02cb6ad47dull, 0x927a0b85a5cb8c7full}},
    {"collapse/classic/gear5", {0x8757b6c2d71fd3e5ull, 0x64d866ae3de8f3d3ull}},
    {"collapse/classic/verlet", {0xe85a0e09e1d4d1e6ull, 0x27d2dd39b5e62addull}},
    {"collapse/objective/gear5", {0x3cb4d1b97bd45009ull, 0x6af807dc5024e443ull}},
    {"collapse/objective/verlet", {0x89ab9173d093b226ull, 0xf531218ca3056159ull}},
    {"n400/classic/gear5", {0x8757b6c2d71fd3e5ull, 0x2d155fcf54282b83ull}},
    {"n400/classic/verlet", {0xe85a0e09e1d4d1e6ull, 0xa6435e33c919a1bcull}},
    {"n400/objective/gear5", {0x3cb4d1b97bd45009ull, 0xbdf6179e64d65f9eull}},
    {"n400/objective/verlet", {0x89ab9173d093b226ull, 0xf6ee4f28320a93b9ull}},
    {"paper/area_vs_ds/classic/gear5", {0x409e62f7e9d3c237ull, 0x29d20b285c2f2c30ull}},
    {"paper/area_vs_ds/classic/verlet", {0xb17d982c78c3c731ull, 0xb8ff7533913a7534ull}},
    {"paper/area_vs_ds/objective/gear5", {0x409e62f7e9d3c237ull, 0x29d20b285c2f2c30ull}},
    {"paper/area_vs_ds/objective/verlet", {0xb17d982c78c3c731ull, 0xb8ff7533913a7534ull}},
    {"paper/rate_vs_kt/classic/gear5", {0xca5629802035765eull, 0xf21682889f50cea4ull}},
    {"paper/rate_vs_kt/classic/verlet", {0xa96f05f0a982c491ull, 0x587028bca909a6feull}},
    {"paper/rate_vs_kt/objective/gear5", {0xca5629802035765eull, 0xf21682889f50cea4ull}},
    {"paper/rate_vs_kt/objective/verlet", {0xa96f05f0a982c491ull, 0x587028bca909a6feull}},
    {"paper/rate_vs_mu/classic/gear5", {0xca5629802035765eull, 0xf82b93a5a615f260ull}},
    {"paper/rate_vs_mu/classic/verlet", {0xa96f05f0a982c491ull, 0xda0af4556c181b3full}},
    {"paper/rate_vs_mu/objective/gear5", {0xca5629802035765eull, 0xf82b93a5a615f260ull}},
    {"paper/rate_vs_mu/objective/verlet", {0xa96f05f0a982c491ull, 0xda0af4556c181b3full}},
    {"paper/rate_vs_p0/classic/gear5", {0xca5629802035765eull, 0xf21682889f50cea4ull}},
    {"paper/rate_vs_p0/classic/verlet", {0xa96f05f0a982c491ull, 0x587028bca909a6feull}},
    {"paper/rate_vs_p0/objective/gear5", {0xca5629802035765eull, 0xf21682889f50cea4ull}},
    {"paper/rate_vs_p0/objective/verlet", {0xa96f05f0a982c491ull, 0x587028bca909a6feull}},
    {"paper/resilient_vs_ds/classic/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"paper/resilient_vs_ds/classic/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"paper/resilient_vs_ds/objective/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"paper/resilient_vs_ds/objective/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"paper/resilient_vs_n/classic/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"paper/resilient_vs_n/classic/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"paper/resilient_vs_n/objective/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"paper/resilient_vs_n/objective/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"paper/shear_limit_loop/classic/gear5", {0x7c373076d4cbcd96ull, 0x78db32ba477d0062ull}},
    {"paper/shear_limit_loop/classic/verlet", {0x02008e2cb853ffc2ull, 0xfbab3bd6bf3f5a94ull}},
    {"paper/shear_limit_loop/objective/gear5", {0x7c373076d4cbcd96ull, 0x78db32ba477d0062ull}},
    {"paper/shear_limit_loop/objective/verlet", {0x02008e2cb853ffc2ull, 0xfbab3bd6bf3f5a94ull}},
    {"ratcheting/classic/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"ratcheting/classic/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"ratcheting/objective/gear5", {0xf2d4c18c68e5c2a7ull, 0xf50cb4d8f0904e2cull}},
    {"ratcheting/objective/verlet", {0xd6c2855da96257daull, 0xb2b40b025c7ebd7aull}},
    {"shakedown/classic/gear5", {0x8757b6c2d71fd3e5ull, 0xa68d7b400fc8ec3dull}},
    {"shakedown/classic/verlet", {0xe85a0e09e1d4d1e6ull, 0x424eb34dc82807c6ull}},
    {"shakedown/objective/gear5", {0x3cb4d1b97bd45009ull, 0x4a424abda2abff72ull}},
    {"shakedown/objective/verlet", {0x89ab9173d093b226ull, 0xb9958dd4a58d623eull}},
    {"two_disks/classic/gear5", {0x051f624099ecef33ull, 0xa01b33429c3fb1ccull}},
    {"two_disks/classic/verlet", {0x0b0a1faea42ef465ull, 0xc6af207a972bf2fbull}},
    {"two_disks/objective/gear5", {0x051f624099ecef33ull, 0xa01b33429c3fb1ccull}},
    {"two_disks/objective/verlet", {0x0b0a1faea42ef465ull, 0xc6af207a972bf2fbull}},
    {"vortex_cells/classic/gear5", {0xf2d4c18c68e5c2a7ull, 0xc7afb1e0164d4797ull}},
    {"vortex_cells/classic/verlet", {0xd6c2855da96257daull, 0x9085958bab0fd789ull}},
    {"vortex_cells/objective/gear5", {0xf2d4c18c68e5c2a7ull, 0xc7afb1e0164d4797ull}},
    {"vortex_cells/objective/verlet", {0xd6c2855da96257daull, 0x9085958bab0fd789ull}},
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
