// Bad command lines and damaged run directories: exit code 2 and a message
// naming the problem, nothing run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sample_checkpoint.h"
#include "test_util.h"

namespace fs = std::filesystem;
using ratchet::test::checkpoint_bytes;

TEST(CliInput, BadCommandLinesAndDamagedRunsExitTwoWithAMessage) {
  auto rc_of = [](const std::string& args, std::string* err) { return ratchet::test::run_cli(args, err, "reliability"); };
  std::string err;
  EXPECT_EQ(2, rc_of("run n400 --bogus", &err));
  EXPECT_NE(err.find("--bogus"), std::string::npos) << err;
  EXPECT_EQ(2, rc_of("run n400 --threads 0", &err));
  EXPECT_EQ(2, rc_of("run n400 --cycles -3", &err));
  EXPECT_NE(err.find("--cycles: '-3' is out of range: expected an integer in [0, 100000000]"), std::string::npos)
      << err;  // not a 300-digit bound
  EXPECT_EQ(2, rc_of("", &err));
  EXPECT_EQ(0, rc_of("--help", &err));
  EXPECT_EQ(0, rc_of("--version", &err));
  // A checkpoint where a scene is expected is named as such.
  const std::string ckpt = ::testing::TempDir() + "/ratchet_reliability_as_scene.ckpt";
  {
    std::ofstream(ckpt, std::ios::binary) << checkpoint_bytes();
  }
  EXPECT_EQ(2, rc_of("run " + ckpt + " --quiet", &err));
  EXPECT_NE(err.find("is a checkpoint, not a scene"), std::string::npos) << err;
  // A run directory whose checkpoint is damaged: refused, nothing run (2).
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_reliability_damaged";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string bytes = checkpoint_bytes();
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 4);
  std::ofstream(dir / "checkpoint.bin", std::ios::binary) << bytes;
  EXPECT_EQ(2, rc_of("resume " + dir.string() + " --quiet", &err));
  EXPECT_NE(err.find("nothing was loaded"), std::string::npos) << err;
}
