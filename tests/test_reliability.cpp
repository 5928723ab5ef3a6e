// Damaged inputs are refused whole: checkpoints of another version, truncated
// or bit-flipped; packing files that are malformed; and the regressions the
// fuzzers (fuzz/) found. Nothing half-loaded ever reaches the physics.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "io/binary.h"
#include "sample_checkpoint.h"
#include "test_util.h"
#include "ratchet/scene_io.h"
#include "ratchet/fabric.h"
#include "ratchet/simulation.h"

using namespace ratchet;
namespace fs = std::filesystem;

namespace {

using ratchet::test::slurp;
using ratchet::test::checkpoint_bytes;


void reseal(std::string& bytes) {  // a correct checksum over modified content
  const std::uint64_t h = fnv1a(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

std::string refusal(const std::string& bytes) {
  try {
    Simulation::load_checkpoint_data(bytes, "checkpoint 'x'");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Checkpoint, IntactBytesLoadAndResumeTheSameState) {
  const std::string bytes = checkpoint_bytes();
  std::map<std::string, std::int64_t> meta;
  Simulation a = Simulation::load_checkpoint_data(bytes, "a", &meta);
  Simulation b = Simulation::load_checkpoint_data(bytes, "b");
  EXPECT_EQ(meta.at("cycles.csv.bytes"), 12);
  EXPECT_EQ(a.step_in_cycle(), 37);
  a.run_cycle();
  b.run_cycle();
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

TEST(Checkpoint, EveryTruncationIsRefused) {
  const std::string bytes = checkpoint_bytes();
  // Every length up to the header's end, then a spread of lengths across the file.
  for (std::size_t len = 0; len < bytes.size(); len += (len < 64 ? 1 : 1 + bytes.size() / 97)) {
    const std::string msg = refusal(bytes.substr(0, len));
    EXPECT_TRUE(msg.find("truncated") != std::string::npos) << len << ": " << msg;
    EXPECT_EQ(msg.rfind("checkpoint 'x'", 0), 0u) << msg;
  }
}

TEST(Checkpoint, EveryBitFlipIsRefused) {
  const std::string bytes = checkpoint_bytes();
  // FNV-1a over the whole file catches any single-bit change; the sampled
  // positions include the header, the scene text, the state and the sum.
  for (std::size_t pos = 0; pos < bytes.size(); pos += 1 + bytes.size() / 301) {
    for (int bit : {0, 7}) {
      std::string bad = bytes;
      bad[pos] = static_cast<char>(bad[pos] ^ (1 << bit));
      const std::string msg = refusal(bad);
      const bool named = msg.find("corrupted") != std::string::npos || msg.find("damaged") != std::string::npos ||
                         msg.find("not a Ratchet checkpoint") != std::string::npos;
      EXPECT_TRUE(named) << "byte " << pos << " bit " << bit << ": " << msg;
    }
  }
}

TEST(Checkpoint, AnotherVersionIsRefusedByName) {
  const std::string bytes = checkpoint_bytes();
  const std::string version = RATCHET_VERSION;
  const std::size_t at = bytes.find(version);
  ASSERT_EQ(at, 8u + 4u + 8u);  // magic, format, length, then the version text
  std::string other = bytes;
  other.replace(at, version.size(), std::string(version.size(), '9'));
  reseal(other);
  std::string msg = refusal(other);
  EXPECT_NE(msg.find("written by Ratchet " + std::string(version.size(), '9')), std::string::npos) << msg;
  EXPECT_NE(msg.find("resume it with the version that wrote it"), std::string::npos) << msg;
  // Another format number: named even though the checksum would not match a
  // layout this version does not know.
  std::string format = bytes;
  format[8] = static_cast<char>(format[8] + 1);
  msg = refusal(format);
  EXPECT_NE(msg.find("checkpoint format " + std::to_string(bytes[8] + 1)), std::string::npos) << msg;
  EXPECT_NE(msg.find("damaged"), std::string::npos) << msg;
  reseal(format);
  EXPECT_NE(refusal(format).find("resume it with the version"), std::string::npos);
}

TEST(Checkpoint, ConsistentChecksumButImpossibleStateIsRefused) {
  // A resealed file (hand-edited, or written by a broken build) must still
  // describe a state the engine can continue. Patch the step-in-cycle counter,
  // the last int64 before the cycle records, to lie beyond the cycle.
  Scene s;
  s.particles.count = 30;
  s.loading.t0 = 50;
  s.analysis.samples_per_cycle = 20;
  s.output.series_per_cycle = 10;
  Simulation sim(s);
  sim.skip_preparation();
  for (int k = 0; k < 3; ++k) sim.step();
  const std::string path = ::testing::TempDir() + "/ratchet_reliability_state.ckpt";
  sim.save_checkpoint(path);
  const std::string bytes = slurp(path);
  // The file ends with: ... cycle (int32), cycle_step (int64), records
  // (count 0), samples (count ns, 3 doubles each), 8 doubles of cycle
  // energies and peaks with the peak's fabric among them, six empty arrays (counts 0), the cycle's rattlers
  // (count, one byte per disk), the last cycle's (count 0), the prepared
  // state, the ratchet tracker (its flag, a double, the cycle's m contacts
  // of 56 bytes, three per-disk arrays, no runs, no last list), meta (count
  // 0), checksum.
  std::size_t at = std::string::npos;
  for (std::size_t m = 0; m < 200 && at == std::string::npos; ++m) {
    const std::size_t tracker = 1 + 8 + (8 + 56 * m) + 3 * (8 + 8 * 30) + 8 + 8;
    const std::size_t tail = 8 * 8 + sizeof(Fabric) + 6 * 8 + (8 + 30) + 8 + sizeof(PackingState) + tracker + 8 + 8;
    std::uint64_t tracked;
    std::memcpy(&tracked, bytes.data() + bytes.size() - 8 - 8 - 8 - 8 - 3 * (8 + 8 * 30) - 56 * m - 8, 8);
    if (tracked != m) continue;
    for (std::uint64_t ns = 1; ns < 4; ++ns) {
      const std::size_t samples_at = bytes.size() - tail - 24 * ns - 8;
      std::uint64_t count;
      std::memcpy(&count, bytes.data() + samples_at, 8);
      if (count == ns) at = samples_at - 8 - 8 - 4;
    }
  }
  ASSERT_NE(at, std::string::npos);
  long long step_in_file;
  std::memcpy(&step_in_file, bytes.data() + at + 4, 8);
  ASSERT_EQ(step_in_file, 3);
  for (long long bad_step : {-1LL, sim.scales().steps_per_cycle, 1LL << 40}) {
    std::string bad = bytes;
    std::memcpy(bad.data() + at + 4, &bad_step, 8);
    reseal(bad);
    EXPECT_NE(refusal(bad).find("outside the cycle"), std::string::npos) << bad_step;
  }
  for (int bad_cycle : {-1, 1, 1000}) {  // no records, so the cycle count must be 0
    std::string bad = bytes;
    std::memcpy(bad.data() + at, &bad_cycle, 4);
    reseal(bad);
    EXPECT_NE(refusal(bad).find("cycle count does not match"), std::string::npos) << bad_cycle;
  }
}

TEST(Checkpoint, MissingFileIsNamed) {
  try {
    Simulation::load_checkpoint("/nonexistent/checkpoint.bin");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open checkpoint '/nonexistent/checkpoint.bin'"), std::string::npos);
  }
}

TEST(PackingText, MalformedFilesAreRefusedWithTheLine) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"", "holds no disks"},
      {"# only a comment\n", "holds no disks"},
      {"0.1 0.2\n", "f:1: expected 'x y r'"},
      {"0.1 0.2 zero\n", "f:1: expected 'x y r'"},
      {"box 1 1\n0.1 0.2 nan\n", "f:2: expected 'x y r'"},
      {"0.1 0.2 -0.01\n", "must be positive"},
      {"box -1 1\n0.5 0.5 0.1\n", "f:1: expected 'box Lx Ly'"},
      {"box inf 1\n0.5 0.5 0.1\n", "f:1: expected 'box Lx Ly'"},
      {"box 1e308 1\n0.5 0.5 1e-300\n", ""},  // huge but finite: accepted
      {"-5 -5 0.1\n", "positive finite size"},
      {"1e308 1 1e308\n", "positive finite size"},  // x + r overflows
      {"0.1 0.2 0.01\n0.3 0.4 0.0", "f:2: the last line '0.3 0.4 0.0' has no newline"},  // cut inside a number
      {"0.1 0.2 0.01", "f:1: the last line"},
      {"0.1 0.2 0.01\n# a comment", ""},  // nothing cut: a comment, no disk
      {"0.1 0.2 0.01 0.5\n", "f:1: expected 'x y r' (three numbers and nothing else)"},
      {"0.1 0.2 0.01x\n", "f:1: expected 'x y r'"},
      {"0.1 0.2 0.01 # radius\n", ""},
      {"box 1 1 1\n0.5 0.5 0.1\n", "f:1: expected 'box Lx Ly'"},
  };
  for (const auto& c : cases) {
    std::string msg;
    try {
      read_packing_text(c.text, "f");
    } catch (const std::invalid_argument& e) {
      msg = e.what();
    }
    if (*c.message == 0) EXPECT_EQ(msg, "") << c.text;
    else EXPECT_NE(msg.find(c.message), std::string::npos) << c.text << " -> " << msg;
  }
  // A long bad line is quoted cut short, not whole.
  std::string msg;
  try {
    read_packing_text(std::string(5000, 'x') + "\n", "f");
  } catch (const std::invalid_argument& e) {
    msg = e.what();
  }
  EXPECT_LT(msg.size(), 200u) << msg;
}

TEST(Checkpoint, SampleSavedBeforeItsPreparationLoads) {
  // Found by fuzz/make_checkpoint_seeds under UBSan: saving before prepare()
  // dereferenced the integrator that did not exist yet (the viewer's Save).
  Scene s;
  s.particles.count = 6;
  s.loading.t0 = 20;
  s.analysis.samples_per_cycle = 16;
  s.output.series_per_cycle = 16;
  Simulation sim(s);
  const std::string path = ::testing::TempDir() + "/ratchet_unprepared.ckpt";
  sim.save_checkpoint(path);
  Simulation back = Simulation::load_checkpoint(path);
  EXPECT_FALSE(back.prepared());
  EXPECT_EQ(back.state_hash(), sim.state_hash());
  back.skip_preparation();
  sim.skip_preparation();
  for (int k = 0; k < 50; ++k) {
    back.step();
    sim.step();
  }
  EXPECT_EQ(back.state_hash(), sim.state_hash());
}

TEST(FuzzRegression, StepsPerCycleOverflowIsRefused) {
  // fuzz_checkpoint (UBSan): radii 10^-150 apart made the steps per cycle
  // infinite and its conversion to an integer undefined. The same through a
  // packing file, the path users take.
  std::string bytes = slurp(RATCHET_SOURCE_DIR "/tests/data/fuzz/checkpoint_steps_per_cycle_overflow");
  ASSERT_FALSE(bytes.empty());
  bytes.append(8, '\0');
  reseal(bytes);
  EXPECT_THROW(Simulation::load_checkpoint_data(bytes, "fuzz"), std::exception);
  const std::string packing = ::testing::TempDir() + "/ratchet_tiny_disk.xyr";
  std::ofstream(packing) << "box 1 1\n0.25 0.5 0.2\n0.75 0.5 1e-160\n";
  Scene s;
  s.particles.count = 2;
  s.particles.packing = packing;
  try {
    (void)Simulation::time_scales(s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("far too small against the mean"), std::string::npos) << e.what();
  }
}
