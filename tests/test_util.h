// Functions shared by the tests that drive the `ratchet` command or read its
// files: ctest runs each test in its own process, concurrently, so every
// temporary name carries the test's name.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "ratchet/records.h"

namespace ratchet::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

// Runs `ratchet ARGS` with stdout and stderr in a per-test log; returns the
// exit code and, if asked, what it printed. `tag` keeps suites apart.
inline int run_cli(const std::string& args, std::string* output = nullptr, const std::string& tag = "cli") {
  const std::string log = ::testing::TempDir() + "/ratchet_" + tag + "_" + test_name() + ".log";
  const int rc = std::system((std::string(RATCHET_CLI) + " " + args + " > " + log + " 2>&1").c_str());
  if (output) *output = slurp(log);
  return WEXITSTATUS(rc);
}

// The format number a checkpoint's bytes declare (after the 8-byte magic);
// 0 for a file too short to hold one.
inline std::uint32_t checkpoint_format(const std::string& bytes) {
  std::uint32_t format = 0;
  if (bytes.size() >= 12) std::memcpy(&format, bytes.data() + 8, 4);
  return format;
}

// Two cycle records equal bit for bit (NaNs included), padding aside.
inline bool same_record(const CycleRecord& a, const CycleRecord& b) {
  constexpr std::size_t from = offsetof(CycleRecord, t);
  return a.cycle == b.cycle && std::memcmp(reinterpret_cast<const char*>(&a) + from,
                                           reinterpret_cast<const char*>(&b) + from, sizeof(CycleRecord) - from) == 0;
}

}  // namespace ratchet::test
