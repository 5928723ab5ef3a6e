// Functions shared by the tests that drive the `ratchet` command or read its
// files: ctest runs each test in its own process, concurrently, so every
// temporary name carries the test's name.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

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

}  // namespace ratchet::test
