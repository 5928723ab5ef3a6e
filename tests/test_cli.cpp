// The ratchet command line end to end: bit-exact resume, bad input, outputs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "test_util.h"

namespace fs = std::filesystem;

namespace {
using ratchet::test::slurp;
using ratchet::test::test_name;
int run(const std::string& args, std::string* output = nullptr) { return ratchet::test::run_cli(args, output, "cli"); }
fs::path scene_file(const std::string& body) {
  const fs::path p = fs::path(::testing::TempDir()) / ("ratchet_cli_" + test_name() + ".json");
  std::ofstream(p) << body;
  return p;
}
const char* kTiny =
    R"({"name": "tiny", "particles": {"count": 60}, "loading": {"t0": 300, "cycles": 4},
        "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20, "checkpoint_every": 1}})";
}  // namespace

TEST(Cli, ResumeIsBitExact) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_resume";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --out " + (tmp / "full").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 2 --out " + (tmp / "split").string()));
  ASSERT_EQ(0, run("resume " + (tmp / "split").string() + " --quiet --cycles 2"));
  const std::string full = slurp(tmp / "full" / "cycles.csv"), split = slurp(tmp / "split" / "cycles.csv");
  EXPECT_EQ(std::count(full.begin(), full.end(), '\n'), 5);  // header + 4 cycles
  EXPECT_EQ(full, split);
  EXPECT_EQ(slurp(tmp / "full" / "series.csv"), slurp(tmp / "split" / "series.csv"));
  const std::string summary = slurp(tmp / "full" / "summary.json");
  for (const char* key : {"\"regime\"", "\"state_hash\"", "\"m_r\"", "\"zeta\"", "\"b_l\"", "\"b_u\"", "\"steps_per_s\"",
                          "\"version\"", "\"k_n\"", "\"fitted_strain_rate\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// A run that a version before the fabric columns wrote (tests/data/run_format4:
// 60 disks, cycle 2 of 3, 32 columns) resumes: its cycles.csv gains today's
// columns, nan in the two old rows, which keep their values; the new row
// has them. Killed right after that row (before its checkpoint, which would
// record the new layout) and resumed again, it ends the same.
TEST(Cli, ResumeUpgradesAnOlderCyclesCsv) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_upgrade";
  fs::remove_all(tmp);
  const fs::path data = fs::path(RATCHET_SOURCE_DIR) / "tests/data/run_format4";
  fs::create_directories(tmp);
  for (const char* d : {"once", "killed"}) fs::copy(data, tmp / d, fs::copy_options::recursive);
  const std::vector<std::string> old = lines_of(slurp(data / "cycles.csv"));
  ASSERT_EQ(old.size(), 3u);
  ASSERT_EQ(std::count(old[0].begin(), old[0].end(), ','), 31);
  ASSERT_EQ(0, run("resume " + (tmp / "once").string() + " --quiet --cycles 1"));
  const std::string once = slurp(tmp / "once" / "cycles.csv");
  const std::vector<std::string> rows = lines_of(once);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], old[0] + ",a_c_peak,a_n_peak,a_c_end,a_n_end");
  for (int k = 1; k <= 2; ++k) EXPECT_EQ(rows[k], old[k] + ",nan,nan,nan,nan");
  EXPECT_EQ(rows[3].find("nan,nan,nan,nan"), std::string::npos) << rows[3];
  EXPECT_EQ(std::count(rows[3].begin(), rows[3].end(), ','), 35);

  ::setenv("RATCHET_TEST_KILL", "row:3", 1);
  const int killed = run("resume " + (tmp / "killed").string() + " --quiet --cycles 1");
  ::unsetenv("RATCHET_TEST_KILL");
  ASSERT_NE(killed, 0);
  EXPECT_EQ(lines_of(slurp(tmp / "killed" / "cycles.csv")).size(), 4u);  // rewritten, the row written, no checkpoint
  ASSERT_EQ(0, run("resume " + (tmp / "killed").string() + " --quiet --cycles 1"));
  EXPECT_EQ(slurp(tmp / "killed" / "cycles.csv"), once);
  EXPECT_EQ(slurp(tmp / "killed" / "series.csv"), slurp(tmp / "once" / "series.csv"));

  // A header this version does not write is named, not appended to.
  fs::copy(data, tmp / "foreign", fs::copy_options::recursive);
  std::string text = slurp(data / "cycles.csv");
  text.replace(text.find("gamma_p"), 7, "gamma_q");
  std::ofstream(tmp / "foreign" / "cycles.csv") << text;
  std::string out;
  EXPECT_EQ(2, run("resume " + (tmp / "foreign").string() + " --quiet", &out));
  EXPECT_NE(out.find("has columns this version does not write"), std::string::npos) << out;
  EXPECT_EQ(slurp(tmp / "foreign" / "cycles.csv"), text);
}

TEST(Cli, ExistingRunIsNotOverwritten) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_exists";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 1 --out " + tmp.string()));
  const std::string before = slurp(tmp / "cycles.csv");
  std::string out;
  EXPECT_EQ(2, run("run " + scene.string() + " --quiet --cycles 1 --out " + tmp.string(), &out));
  EXPECT_NE(out.find("ratchet resume"), std::string::npos) << out;
  EXPECT_EQ(before, slurp(tmp / "cycles.csv"));
}

TEST(Cli, ARunDirectoryBeingWrittenIsRefusedAndLeftAlone) {
  // Two processes writing one run directory would interleave their rows and
  // checkpoints. This test holds the directory's lock as a running `ratchet
  // run` or sweep would.
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_locked";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 2 --out " + tmp.string()));
  const std::string rows = slurp(tmp / "cycles.csv"), checkpoint = slurp(tmp / "checkpoint.bin");
  const int fd = ::open((tmp / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(0, ::flock(fd, LOCK_EX | LOCK_NB));
  for (const std::string& args :
       {"resume " + tmp.string() + " --quiet --cycles 1", "run " + scene.string() + " --quiet --force --out " + tmp.string(),
        "resume " + tmp.string() + " --quiet --branch " + (tmp.string() + "_b") + " --set contact.mu=0.3"}) {
    SCOPED_TRACE(args);
    std::string out;
    EXPECT_EQ(2, run(args, &out)) << out;
    EXPECT_NE(out.find("is being written already"), std::string::npos) << out;
    EXPECT_EQ(rows, slurp(tmp / "cycles.csv"));
    EXPECT_EQ(checkpoint, slurp(tmp / "checkpoint.bin"));
  }
  EXPECT_FALSE(fs::exists(tmp.string() + "_b")) << "a branch copies its source only when it holds the source's lock";
  ::close(fd);
  ASSERT_EQ(0, run("resume " + tmp.string() + " --quiet --cycles 1"));
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n') + 1, [&] {
    const std::string r = slurp(tmp / "cycles.csv");
    return std::count(r.begin(), r.end(), '\n');
  }());
}

TEST(Cli, BadScenesFailClearlyAndWriteNothing) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_bad";
  struct Case {
    const char* body;
    const char* message;
  } cases[] = {
      {R"({"particles": {"count": 60, "radius_mean": -0.01}})", "particles.radius_mean"},
      {R"({"loading": {"delta_sgma": 0.3}})", "delta_sigma"},
      {R"({"particles": {"count": "many"}})", "particles.count"},
      {R"({"particles": {)", "JSON"},
      {R"({"integration": {"dt": 1.0}})", "stability bound"},
  };
  for (const auto& c : cases) {
    fs::remove_all(tmp);
    std::string out;
    EXPECT_EQ(2, run("run " + scene_file(c.body).string() + " --quiet --out " + tmp.string(), &out)) << c.body;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.body << "\n" << out;
    EXPECT_FALSE(fs::exists(tmp / "cycles.csv")) << c.body;
  }
  std::string out;
  EXPECT_EQ(2, run("run no_such_scene --quiet", &out));
  EXPECT_NE(out.find("shipped"), std::string::npos) << out;
  EXPECT_EQ(2, run("run two_disks --quiet --set loading.cycles=-1", &out));
  EXPECT_NE(out.find("loading.cycles"), std::string::npos) << out;
}

TEST(Cli, TruncatedCheckpointIsRefused) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_trunc";
  fs::remove_all(tmp);
  ASSERT_EQ(0, run("run " + scene_file(kTiny).string() + " --quiet --cycles 1 --out " + tmp.string()));
  const auto size = fs::file_size(tmp / "checkpoint.bin");
  fs::resize_file(tmp / "checkpoint.bin", size / 2);
  std::string out;
  EXPECT_NE(0, run("resume " + tmp.string() + " --quiet", &out));
  EXPECT_NE(out.find("truncated"), std::string::npos) << out;
}

TEST(Cli, FieldsAreWrittenOnlyWhenAsked) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_fields";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 1 --out " + (tmp / "off").string()));
  EXPECT_FALSE(fs::exists(tmp / "off" / "fields"));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 1 --out " + (tmp / "on").string() +
                   " --set output.fields=true --set output.contact_displacements=true"));
  const std::string disp = slurp(tmp / "on" / "fields" / "displacement_000001.csv");
  const std::string cont = slurp(tmp / "on" / "fields" / "contacts_000001.csv");
  EXPECT_EQ(std::count(disp.begin(), disp.end(), '\n'), 61);  // header + 60 disks
  EXPECT_GT(std::count(cont.begin(), cont.end(), '\n'), 30);  // header + the contacts alive all cycle
  // The same physics with or without the fields: they are observers only.
  // Only the two columns where the ratchet contacts and all contacts sit
  // against the vortex cells (before the four fabric columns) need the
  // fields: nan without them.
  auto cut = [](const std::string& csv, std::string* tail) {
    std::string out, line;
    std::stringstream ss(csv);
    while (std::getline(ss, line)) {
      std::size_t at = line.size(), end = at;
      for (int k = 0; k < 6; ++k) {
        at = line.rfind(',', at - 1);
        if (k == 3) end = at;
      }
      out += line.substr(0, at) + line.substr(end) + "\n";
      *tail = line.substr(at + 1, end - at - 1);
    }
    return out;
  };
  std::string tail_off, tail_on;
  EXPECT_EQ(cut(slurp(tmp / "off" / "cycles.csv"), &tail_off), cut(slurp(tmp / "on" / "cycles.csv"), &tail_on));
  EXPECT_EQ(tail_off, "nan,nan");
  EXPECT_NE(tail_on.find_first_of("0123456789"), std::string::npos) << tail_on;
}

TEST(Cli, InterruptedRunResumesBitExactly) {
  // SIGINT lands mid-cycle at a moment of the OS's choosing; whatever it is,
  // the checkpoint written at exit must let resume reproduce the full run.
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_sigint";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(
      R"({"name": "tiny", "particles": {"count": 60}, "loading": {"t0": 3000, "cycles": 2},
          "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20, "checkpoint_every": 0}})");
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --out " + (tmp / "full").string()));
  const std::string dir = (tmp / "cut").string();
  const std::string cmd = std::string(RATCHET_CLI) + " run " + scene.string() + " --quiet --out " + dir +
                          " > /dev/null 2>&1 & pid=$!; "
                          "while [ ! -f " + dir + "/checkpoint.bin ]; do sleep 0.05; done; sleep 0.5; "
                          "kill -INT $pid; wait $pid; echo $? > " + dir + "/rc";
  ASSERT_EQ(0, std::system(("bash -c '" + cmd + "'").c_str()));
  const std::string rc = slurp(tmp / "cut" / "rc");
  // 130: interrupted; 0: it finished before the signal (a fast machine).
  ASSERT_TRUE(rc == "130\n" || rc == "0\n") << rc;
  ASSERT_EQ(0, run("resume " + dir + " --quiet"));
  EXPECT_EQ(slurp(tmp / "full" / "cycles.csv"), slurp(tmp / "cut" / "cycles.csv"));
  EXPECT_EQ(slurp(tmp / "full" / "series.csv"), slurp(tmp / "cut" / "series.csv"));
}

TEST(Cli, AFailedRunExitsWithThreeAndSaysWhy) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_failed";
  fs::remove_all(tmp);
  std::string out;
  EXPECT_EQ(3, run("run two_disks --quiet --set prep.max_time=1 --out " + tmp.string(), &out));
  EXPECT_NE(out.find("did not reach rest (compression) within prep.max_time"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(tmp / "checkpoint.bin"));  // nothing pretends to be a prepared sample
}

// bench says how a step's time went: per member, the predictor, forces and
// corrector phases; with threads also the members' work as fractions of the
// step's time in the team (each in (0, 1]), the idle share (1 - their mean)
// and the pair shares (summing to 1).
TEST(Cli, BenchReportsTheStepsPhasesAndTheTeamsTimes) {
  std::string out;
  const std::string packing = std::string(RATCHET_SOURCE_DIR) + "/assets/packings/n1000.xyr";
  ASSERT_EQ(0, run("bench n400 --packing " + packing + " --steps 400 --repeats 1 --threads 2 --warmup 50", &out))
      << out;
  const std::size_t at = out.find("ratchet team repeat=1 timed-steps=");
  ASSERT_NE(at, std::string::npos) << out;
  long long steps = 0;
  double w0 = 0, w1 = 0, idle = 0, f0 = 0, f1 = 0;
  ASSERT_EQ(6, std::sscanf(out.c_str() + at,
                           "ratchet team repeat=1 timed-steps=%lld work/step-time=%lf/%lf idle=%lf%% pair-shares=%lf/%lf",
                           &steps, &w0, &w1, &idle, &f0, &f1))
      << out.substr(at);
  EXPECT_GT(steps, 300);  // all but rebuild steps
  EXPECT_LE(steps, 400);
  for (double w : {w0, w1}) {
    EXPECT_GT(w, 0.0);
    EXPECT_LE(w, 1.0);
  }
  EXPECT_NEAR(idle, 100.0 * (1.0 - 0.5 * (w0 + w1)), 0.15);  // printed to 3 digits
  EXPECT_NEAR(f0 + f1, 1.0, 2e-3);
  EXPECT_GE(f0, 0.25);  // rebalance_shares' bounds
  EXPECT_GE(f1, 0.25);
  // The phases per member: positive, and together the member's work.
  const std::size_t ph = out.find("ratchet phases repeat=1");
  ASSERT_NE(ph, std::string::npos) << out;
  // Three repeats: a preemption that lands in one repeat's predictor phase
  // can make it look longer than the forces; the median of three cannot.
  ASSERT_EQ(0, run("bench n400 --packing " + packing + " --steps 50 --repeats 3 --threads 1 --warmup 0", &out));
  EXPECT_EQ(out.find("ratchet team"), std::string::npos) << out;
  // One thread: one member, whose phases make the whole step.
  std::vector<double> predictor, forces;
  for (int k = 1; k <= 3; ++k) {
    const std::string tag = "ratchet phases repeat=" + std::to_string(k) + " timed-steps=";
    const std::size_t p1 = out.find(tag);
    ASSERT_NE(p1, std::string::npos) << out;
    double a = 0, b = 0, c = 0, step = 0;
    ASSERT_EQ(4, std::sscanf(out.c_str() + p1 + tag.size(),
                             "%*[0-9] ticks/step predictor/forces/corrector: member0=%lf/%lf/%lf step=%lf", &a, &b, &c,
                             &step))
        << out.substr(p1);
    EXPECT_GT(a, 0.0);
    EXPECT_GT(b, 0.0);
    EXPECT_GT(c, 0.0);
    EXPECT_NEAR(a + b + c, step, 2.0);  // printed rounded
    predictor.push_back(a);
    forces.push_back(b);
  }
  std::sort(predictor.begin(), predictor.end());
  std::sort(forces.begin(), forces.end());
  EXPECT_GT(forces[1], predictor[1]);  // the forces are most of a step
}

TEST(Cli, BenchWarmupIsValidatedAndReported) {
  std::string out;
  ASSERT_EQ(0, run("bench n400 --steps 20 --repeats 1 --threads 1 --warmup 30", &out)) << out;
  EXPECT_NE(out.find("warmup steps=30 rebuilds="), std::string::npos) << out;
  EXPECT_NE(out.find("warmup=30\n"), std::string::npos) << out;
  // Without the option: the previous fixed warm-up, min(steps, 200).
  ASSERT_EQ(0, run("bench n400 --steps 20 --repeats 1 --threads 1", &out)) << out;
  EXPECT_NE(out.find("warmup=20\n"), std::string::npos) << out;
  ASSERT_EQ(0, run("bench n400 --steps 20 --repeats 1 --threads 1 --warmup 0", &out)) << out;
  EXPECT_NE(out.find("warmup=0\n"), std::string::npos) << out;
  EXPECT_EQ(2, run("bench n400 --steps 20 --repeats 1 --warmup -5", &out));
  EXPECT_NE(out.find("--warmup"), std::string::npos) << out;
  EXPECT_NE(out.find("'-5' is out of range: expected an integer in [0, 100000000]"), std::string::npos) << out;
  EXPECT_EQ(2, run("bench n400 --steps 20 --repeats 1 --warmup many", &out));
  EXPECT_NE(out.find("--warmup: 'many' is not a whole number"), std::string::npos) << out;
}

namespace {
// 150 disks, 5 short cycles, fields on: a few disks are rattlers every cycle.
const char* kFields =
    R"({"name": "fields", "particles": {"count": 150}, "loading": {"t0": 2000, "cycles": 5},
        "output": {"fields": true, "checkpoint_every": 1}})";

std::vector<std::vector<double>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(Cli, RattlerFreeFieldPersistsMoreThanTheAllDiskOne) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_persistence";
  fs::remove_all(tmp);
  ASSERT_EQ(0, run("run " + scene_file(kFields).string() + " --quiet --out " + tmp.string()));
  const auto cycles = csv_rows(tmp / "cycles.csv");  // rattlers: column 24
  ASSERT_EQ(cycles.size(), 5u);
  for (const auto& c : cycles) EXPECT_GT(c[24], 0) << "no rattler in cycle " << c[0] << ": the test has no teeth";
  // persistence.csv: cycle,lag,disks,c_nonaffine,c_nonaffine_all,nodes,c_vorticity
  const auto rows = csv_rows(tmp / "persistence.csv");
  ASSERT_EQ(rows.size(), 4u + 3u + 2u + 1u);  // lags 1..4 for cycles 2..5
  int lag1 = 0;
  for (const auto& r : rows) {
    if (r[1] != 1) continue;
    ++lag1;
    EXPECT_GT(r[3], r[4]) << "cycle " << r[0];
    EXPECT_GT(r[3], 0.5) << "cycle " << r[0];
    EXPECT_LT(r[2], 150);  // the rattlers of either cycle left out
  }
  EXPECT_EQ(lag1, 4);
  // Every disk's row says whether it was a rattler, and they add up.
  const auto disp = csv_rows(tmp / "fields" / "displacement_000003.csv");
  double flagged = 0;
  for (const auto& r : disp) flagged += r.at(6);
  EXPECT_EQ(flagged, cycles[2][24]);
  const std::string summary = slurp(tmp / "summary.json");
  for (const char* key : {"\"persistence\"", "\"c_nonaffine\"", "\"c_vorticity\"", "\"preparation\"", "\"z_nr\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
}

TEST(Cli, ResumeContinuesTheVortexFilesAndCorrelationsBitExactly) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_resume_fields";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kFields);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --out " + (tmp / "full").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 3 --out " + (tmp / "split").string()));
  ASSERT_EQ(0, run("resume " + (tmp / "split").string() + " --quiet --cycles 2"));
  for (const char* f : {"cycles.csv", "vortex.csv", "vortex_lives.csv", "persistence.csv"})
    EXPECT_EQ(slurp(tmp / "full" / f), slurp(tmp / "split" / f)) << f;
}

TEST(Cli, APreparedCheckpointRunsAsTheDirectRunDoes) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_as_prepared";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path scene = scene_file(kTiny);
  std::string out;
  ASSERT_EQ(0, run("prepare " + scene.string() + " --set prep.mu=0 --out " + (tmp / "s.ckpt").string(), &out));
  EXPECT_NE(out.find("z_nr="), std::string::npos) << out;
  EXPECT_NE(out.find("phi="), std::string::npos) << out;
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --set prep.mu=0 --out " + (tmp / "direct").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --set prep.mu=0 --set particles.packing=" +
                   (tmp / "s.ckpt").string() + " --set prep.start=as_prepared --out " + (tmp / "from").string()));
  EXPECT_EQ(slurp(tmp / "direct" / "cycles.csv"), slurp(tmp / "from" / "cycles.csv"));
  EXPECT_EQ(slurp(tmp / "direct" / "series.csv"), slurp(tmp / "from" / "series.csv"));
  // A text packing cannot be started from as prepared: refused as bad input, naming the fix.
  ASSERT_EQ(0, run("prepare " + scene.string() + " --out " + (tmp / "s.xyr").string()));
  EXPECT_EQ(2, run("run " + scene.string() + " --quiet --set particles.packing=" + (tmp / "s.xyr").string() +
                       " --set prep.start=as_prepared --out " + (tmp / "bad").string(),
                   &out));
  EXPECT_NE(out.find("ratchet prepare SCENE --out FILE.ckpt"), std::string::npos) << out;
}

TEST(Cli, ABranchContinuesTheStateUnderItsChange) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_cli_branch";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --out " + (tmp / "full").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --cycles 2 --out " + (tmp / "base").string()));
  const std::string base_cycles = slurp(tmp / "base" / "cycles.csv");
  // A branch that changes nothing continues bit-exactly, as resume does.
  ASSERT_EQ(0, run("resume " + (tmp / "base").string() + " --quiet --cycles 2 --branch " + (tmp / "same").string() +
                   " --set contact.tangential=classic"));
  EXPECT_EQ(slurp(tmp / "full" / "cycles.csv"), slurp(tmp / "same" / "cycles.csv"));
  EXPECT_EQ(slurp(tmp / "full" / "series.csv"), slurp(tmp / "same" / "series.csv"));
  // The objective law from cycle 2 on: the first two cycles are the run's,
  // the next two differ; the source run is untouched.
  ASSERT_EQ(0, run("resume " + (tmp / "base").string() + " --quiet --cycles 2 --branch " + (tmp / "obj").string() +
                   " --set contact.tangential=objective"));
  EXPECT_EQ(slurp(tmp / "base" / "cycles.csv"), base_cycles);
  const std::string full = slurp(tmp / "full" / "cycles.csv"), obj = slurp(tmp / "obj" / "cycles.csv");
  ASSERT_EQ(obj.compare(0, base_cycles.size(), base_cycles), 0);
  EXPECT_EQ(std::count(obj.begin(), obj.end(), '\n'), 5);
  EXPECT_NE(full, obj);
  EXPECT_NE(slurp(tmp / "obj" / "scene.json").find("\"objective\""), std::string::npos);
  const std::string branch = slurp(tmp / "obj" / "branch.json");
  EXPECT_NE(branch.find("\"cycle\": 2"), std::string::npos) << branch;
  EXPECT_NE(slurp(tmp / "obj" / "summary.json").find("\"branch\""), std::string::npos);
  // The branch resumes under its own law, bit-exactly.
  ASSERT_EQ(0, run("resume " + (tmp / "base").string() + " --quiet --cycles 1 --branch " + (tmp / "obj2").string() +
                   " --set contact.tangential=objective"));
  ASSERT_EQ(0, run("resume " + (tmp / "obj2").string() + " --quiet --cycles 1"));
  EXPECT_EQ(obj, slurp(tmp / "obj2" / "cycles.csv"));
  // Keys that change the state's meaning or the time step are refused, with
  // nothing written; --set without --branch too; an existing directory too.
  std::string out;
  EXPECT_EQ(2, run("resume " + (tmp / "base").string() + " --quiet --branch " + (tmp / "kn").string() +
                       " --set contact.k_n=1e6",
                   &out));
  EXPECT_NE(out.find("contact.k_n cannot change in a branch"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(tmp / "kn"));
  EXPECT_FALSE(fs::exists(tmp / "kn.branching"));
  EXPECT_EQ(2, run("resume " + (tmp / "base").string() + " --quiet --set contact.mu=0.3", &out));
  EXPECT_NE(out.find("--branch NEWDIR"), std::string::npos) << out;
  EXPECT_EQ(2, run("resume " + (tmp / "base").string() + " --quiet --branch " + (tmp / "obj").string() +
                       " --set contact.mu=0.3",
                   &out));
  EXPECT_NE(out.find("exists"), std::string::npos) << out;
  EXPECT_EQ(slurp(tmp / "base" / "cycles.csv"), base_cycles);
}
