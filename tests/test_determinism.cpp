// Determinism: the same scene gives the same bits whatever the thread
// count, through the engine and through the CLI's summary.json. (The golden
// state hashes of the shipped scenes: test_state_hash.cpp.)
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "test_util.h"

using namespace ratchet;
namespace fs = std::filesystem;
using ratchet::test::slurp;

TEST(Determinism, ThreadCountsGiveIdenticalCycles) {
  // A whole cycle of the shipped 400-disk packing (at rest: no preparation),
  // serial and with the OpenMP force loops forced on: the same records and
  // state, bit for bit (forces are gathered per disk in pair order).
  Scene s = load_scene(find_scene("n400", RATCHET_SOURCE_DIR "/assets"));
  s.loading.t0 = 100;
  s.output.energy = true;
  Simulation serial(s), threaded(s);
  threaded.set_threads(2, /*min_pairs=*/0);
  serial.skip_preparation();
  threaded.skip_preparation();
  serial.run_cycle();
  threaded.run_cycle();
  ASSERT_EQ(serial.cycles().size(), 1u);
  EXPECT_EQ(0, std::memcmp(&serial.cycles()[0], &threaded.cycles()[0], sizeof(CycleRecord)));
  EXPECT_EQ(serial.state_hash(), threaded.state_hash());
  EXPECT_NE(serial.cycles()[0].friction, 0.0);  // contacts were sliding: the loops did work
}

namespace {
std::string cli(const std::string& args) {
  std::string out;
  EXPECT_EQ(ratchet::test::run_cli(args, &out, "reliability"), 0) << args << "\n" << out;
  return out;
}
std::string hash_of(const fs::path& run) {
  const std::string s = slurp(run / "summary.json");
  const auto at = s.find("\"state_hash\": \"");
  return at == std::string::npos ? "" : s.substr(at + 15, 16);
}
}  // namespace

TEST(Determinism, IdenticalRunsPrintIdenticalStateHash) {
  // The user's check: summary.json's state_hash is the same for the same
  // scene, seed and build, whatever --threads says, and differs for another seed.
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_reliability_hash";
  fs::remove_all(tmp);
  const std::string scene = "two_disks --quiet --set particles.count=40 --set particles.radius_sd=0.2 "
                            "--set loading.t0=200 --set loading.cycles=2";
  cli("run " + scene + " --threads 1 --out " + (tmp / "a").string());
  cli("run " + scene + " --threads 2 --out " + (tmp / "b").string());
  cli("run " + scene + " --set particles.seed=4 --out " + (tmp / "c").string());
  ASSERT_EQ(hash_of(tmp / "a").size(), 16u);
  EXPECT_EQ(hash_of(tmp / "a"), hash_of(tmp / "b"));
  EXPECT_EQ(slurp(tmp / "a" / "cycles.csv"), slurp(tmp / "b" / "cycles.csv"));
  EXPECT_NE(hash_of(tmp / "a"), hash_of(tmp / "c"));
}
