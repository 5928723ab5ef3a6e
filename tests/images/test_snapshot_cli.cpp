// The snapshot command as a user runs it, with DISPLAY unset: it writes the
// same picture as the golden, and its errors say what is wrong.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "fixture.h"

namespace ratchet::test {
namespace {

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& env, const std::string& args) {
  const std::string cmd = "env -u DISPLAY " + env + " '" RATCHET_SNAPSHOT_CLI "' " + args + " 2>&1";
  Result r;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Quoted for the shell (built with append: operator+ on a literal trips a false -Wrestrict of GCC 12).
std::string input() {
  std::string s = "'";
  s.append(golden_dir()).append("/input'");
  return s;
}

TEST(SnapshotCli, WritesTheGoldenPictureWithoutADisplay) {
  const std::string out = out_dir() + "/cli_disks.png";
  std::filesystem::remove(out);
  const Result r = run("", input() + " --view disks --size 480x480 --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote"), std::string::npos) << r.output;
  const Image got = read_png(out), want = read_png(golden_dir() + "/disks.png");
  ASSERT_GT(got.w, 0);
  EXPECT_TRUE(within_tolerance(compare(got, want, kThreshold)));
}

TEST(SnapshotCli, SizeOutOfRangeIsRefused) {
  for (const char* size : {"0", "0x0", "100000", "100000x100000", "16x9000"}) {
    const Result r = run("", input() + " --size " + size + " --out '" + out_dir() + "/never.png'");
    EXPECT_EQ(r.status, 2) << size << ": " << r.output;
    EXPECT_NE(r.output.find("each side must be between 16 and 8192 pixels"), std::string::npos) << r.output;
  }
  const Result r = run("", input() + " --size wide --out '" + out_dir() + "/never.png'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expected WxH"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out_dir() + "/never.png"));
}

TEST(SnapshotCli, UnwritableOutputIsRefusedBeforeRendering) {
  Result r = run("", input() + " --out /nonexistent-dir/x.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot write '/nonexistent-dir/x.png': the directory '/nonexistent-dir' does not exist"),
            std::string::npos)
      << r.output;
  r = run("", input() + " --out '" + out_dir() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("it is a directory"), std::string::npos) << r.output;
}

TEST(SnapshotCli, MissingOsmesaIsExplained) {
  const Result r = run("RATCHET_OSMESA_LIBRARY=libOSMesa-not-installed.so.8",
                       input() + " --out '" + out_dir() + "/never.png'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("OSMesa is not available"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("apt-get install libosmesa6"), std::string::npos) << r.output;
}

TEST(SnapshotCli, BadViewAndInputAreNamed) {
  Result r = run("", input() + " --view sideways --out '" + out_dir() + "/never.png'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--view 'sideways'"), std::string::npos) << r.output;
  r = run("", "no-such-scene --out '" + out_dir() + "/never.png'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no-such-scene"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ratchet::test
