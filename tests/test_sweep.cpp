// ratchet sweep end to end on a tiny scene: expansion, parallel runs, the
// table, skipping finished runs, resuming after the sweep is killed (the
// resumed run must equal an uninterrupted one bit for bit), the Slurm files
// run by hand as array tasks would run them, and bad sweep files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ratchet/run_dir.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace {
using ratchet::test::slurp;
using ratchet::test::test_name;
fs::path tmpdir() {
  const fs::path p = fs::path(::testing::TempDir()) / ("ratchet_sweep_" + test_name());
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
int run(const std::string& args, std::string* output = nullptr) { return ratchet::test::run_cli(args, output, "sweep"); }
int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A report SVG's legend box (x, y, width, height) and where it starts in the text.
struct Box {
  double x = 0, y = 0, w = 0, h = 0;
  std::size_t at = std::string::npos;
  bool holds(double px, double py) const { return px >= x && px <= x + w && py >= y && py <= y + h; }
};
Box legend_box(const std::string& svg) {
  Box b;
  b.at = svg.find("fill-opacity=\"0.88\"");
  if (b.at == std::string::npos ||
      std::sscanf(svg.c_str() + svg.rfind("<rect", b.at), "<rect x=\"%lf\" y=\"%lf\" width=\"%lf\" height=\"%lf\"", &b.x,
                  &b.y, &b.w, &b.h) != 4)
    b.at = std::string::npos;
  return b;
}

// 60 disks, t0 = 300 t_s: a few seconds per run.
std::string tiny_sweep(int cycles, const std::string& grid) {
  return R"({"name": "tiny",
  "base": {"particles": {"count": 60}, "loading": {"t0": 300, "cycles": )" +
         std::to_string(cycles) + R"(},
           "analysis": {"samples_per_cycle": 60},
           "output": {"series_per_cycle": 20, "checkpoint_every": 1, "fields": true, "energy": false}},
  "set": {"contact.mu": 0.2},
  "grid": )" + grid + "}";
}
}  // namespace

TEST(Sweep, RunsMergesAndSkipsFinishedRuns) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(3, R"({"loading.delta_sigma": [0.1, 0.3], "contact.tangential": ["classic", "objective"]})");
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  const auto t = nlohmann::json::parse(slurp(d / "o" / "table.json"));
  ASSERT_EQ(t["runs"].size(), 4u);
  // First grid key slowest.
  const double ds[4] = {0.1, 0.1, 0.3, 0.3};
  double cpu_sum = 0;
  const char* law[4] = {"classic", "objective", "classic", "objective"};
  for (int k = 0; k < 4; ++k) {
    const auto& r = t["runs"][k];
    EXPECT_EQ(r["status"], "finished");
    EXPECT_EQ(r["cycles"], 3);
    EXPECT_DOUBLE_EQ(r["loading.delta_sigma"].get<double>(), ds[k]);
    EXPECT_EQ(r["tangential"], law[k]);
    // The table's numbers are the run's own summary.
    const auto s = nlohmann::json::parse(slurp(d / "o" / r["dir"].get<std::string>() / "summary.json"));
    EXPECT_EQ(r["rate"], s["regime"]["rate"]);
    EXPECT_EQ(r["m_r"], s["late_means"]["m_r"]);
    EXPECT_DOUBLE_EQ(s["scene"]["contact"]["mu"].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(s["scene"]["loading"]["delta_sigma"].get<double>(), ds[k]);
    EXPECT_TRUE(r["vortex_mean_cells"].is_number());
    // What the run cost: its CPU time is positive, in seconds (no more than
    // its threads, and the process's own, could spend in its wall time).
    EXPECT_EQ(r["cpu_s"], s["cpu_s"]);
    EXPECT_GT(s["cpu_s"].get<double>(), 0.0);
    EXPECT_LE(s["cpu_s"].get<double>(),
              s["wall_clock_s"].get<double>() * (s["threads"].get<double>() + 1) + 0.05);
    cpu_sum += s["cpu_s"].get<double>();
  }
  // The sweep's last line sums its runs' whole processes (preparation and
  // start-up included), so at least what their summaries count.
  const std::size_t cpu_at = out.find(" of CPU in the runs it ran");
  ASSERT_NE(cpu_at, std::string::npos) << out;
  const std::size_t from = out.rfind(", ", cpu_at);
  ASSERT_NE(from, std::string::npos) << out;
  // format_duration's "12s", "3m05s" or "1h02m"
  double printed = 0, a = 0, b = 0;
  char unit = 0;
  const char* line = out.c_str() + from + 2;
  ASSERT_EQ(2, std::sscanf(line, "%lf%c", &a, &unit)) << out;
  if (unit == 's') printed = a;
  else ASSERT_EQ(1, std::sscanf(std::strchr(line, unit) + 1, "%lf", &b)) << out;
  if (unit == 'm') printed = 60 * a + b;
  if (unit == 'h') printed = 3600 * a + 60 * b;
  EXPECT_GE(printed + 1.0, cpu_sum) << out;  // it rounds to the second
  const std::string csv = slurp(d / "o" / "table.csv");
  EXPECT_EQ(lines(csv), 5);
  EXPECT_EQ(csv.rfind("run,dir,loading.delta_sigma,contact.tangential,", 0), 0u) << csv;
  // Again: nothing to do, the runs are untouched.
  const auto before = fs::last_write_time(d / "o" / "runs" / "0002" / "cycles.csv");
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string(), &out));
  EXPECT_NE(out.find("4 finished already"), std::string::npos) << out;
  EXPECT_EQ(before, fs::last_write_time(d / "o" / "runs" / "0002" / "cycles.csv"));
  // The report: fits and tables always; the figures when the renderer is built in.
  ASSERT_EQ(0, run("report " + (d / "o").string(), &out)) << out;
  const std::string md = slurp(d / "o" / "report" / "report.md");
  EXPECT_NE(md.find("| objective | 0.3 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("### Fits"), std::string::npos);
  EXPECT_EQ(md.find("### Every condition"), std::string::npos) << "a full grid: every run is on an axis";
  EXPECT_GE(lines(slurp(d / "o" / "report" / "fits.csv")), 9);  // header + rate, m_r, zeta, a_h for 2 curves
  if (out.find(" 0 figure(s)") == std::string::npos) {
    for (const char* png : {"gamma_p.png", "loop.png", "a_h_vs_delta_sigma.png", "rate_vs_delta_sigma.png",
                            "m_r_vs_delta_sigma.png", "zeta_vs_delta_sigma.png", "sliding.png", "vortex.png",
                            "regime_map.png"}) {
      EXPECT_GT(fs::file_size(d / "o" / "report" / png), 5000u) << png;
      EXPECT_NE(md.find(std::string("![](") + png + ")"), std::string::npos) << png;
    }
  }
  // Every plot also as SVG, the paper's law beside ours where it has one.
  for (const char* svg : {"gamma_p.svg", "loop.svg", "rate_vs_delta_sigma.svg", "m_r_vs_delta_sigma.svg",
                          "zeta_vs_delta_sigma.svg", "a_h_vs_delta_sigma.svg", "sliding.svg"}) {
    const std::string text = slurp(d / "o" / "report" / svg);
    EXPECT_EQ(text.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << svg;
    EXPECT_NE(text.find("</svg>"), std::string::npos) << svg;
    EXPECT_EQ(std::count(text.begin(), text.end(), '<'), std::count(text.begin(), text.end(), '>')) << svg;
  }
  // The legend hides no data point: it takes the plot's emptiest corner (the
  // rising A_H and rate plots have their last point in the top right).
  for (const char* svg : {"rate_vs_delta_sigma.svg", "m_r_vs_delta_sigma.svg", "a_h_vs_delta_sigma.svg"}) {
    const std::string text = slurp(d / "o" / "report" / svg);
    const Box box = legend_box(text);
    ASSERT_NE(box.at, std::string::npos) << svg;
    int points = 0;
    for (std::size_t at = text.find("<circle "); at < box.at; at = text.find("<circle ", at + 1)) {
      double cx, cy;
      ASSERT_EQ(2, std::sscanf(text.c_str() + at, "<circle cx=\"%lf\" cy=\"%lf\"", &cx, &cy));
      ++points;
      EXPECT_FALSE(box.holds(cx, cy)) << svg << ": a point under the legend";
    }
    EXPECT_GE(points, 2) << svg;
  }
  // (A_H is positive, so its power law and the paper's slope are drawn;
  // the paper's M_R law whatever ours is.)
  const std::string a_h = slurp(d / "o" / "report" / "a_h_vs_delta_sigma.svg");
  EXPECT_NE(a_h.find("paper: slope 3 (through our mean)"), std::string::npos) << a_h;
  EXPECT_NE(a_h.find("fit classic"), std::string::npos) << a_h;
  EXPECT_NE(slurp(d / "o" / "report" / "m_r_vs_delta_sigma.svg").find("paper, Fig. 13 at its conditions: 335.7 - 316.8 x + 229.1 x^2"),
            std::string::npos);
  // The windows: as run (the second half of 3 cycles: cycles 2..3), or
  // recomputed from cycles.csv; 3 cycles are too few to be steady.
  EXPECT_NE(md.find("| 2 .. 3 (0/1 steady) |"), std::string::npos) << md;
  ASSERT_EQ(0, run("report " + (d / "o").string() + " --window steady --no-figures --out " +
                       (d / "o" / "steady").string(),
                   &out))
      << out;
  const std::string steady = slurp(d / "o" / "steady" / "report.md");
  EXPECT_NE(steady.find("over its steady window"), std::string::npos);
  EXPECT_NE(steady.find("| 2 .. 3 (0/1 steady) |"), std::string::npos) << steady;
  EXPECT_EQ(2, run("report " + (d / "o").string() + " --window late --no-figures", &out));
  // Another sweep into the same directory is refused.
  std::ofstream(d / "other.json") << tiny_sweep(5, R"({"loading.delta_sigma": [0.1, 0.3]})");
  EXPECT_EQ(2, run("sweep " + (d / "other.json").string() + " --out " + (d / "o").string(), &out));
  EXPECT_NE(out.find("holds a different sweep"), std::string::npos) << out;
}

TEST(Sweep, KilledSweepResumesItsRunsBitExactly) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(8, R"({"particles.seed": [1, 2, 3]})");
  const fs::path o = d / "o";
  const std::string log = (d / "first.log").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    execl(RATCHET_CLI, RATCHET_CLI, "sweep", (d / "s.json").c_str(), "--out", o.c_str(), "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it (SIGKILL: no chance to clean up) once run 0 is finished and run 1
  // is at least one cycle in.
  const auto t0 = std::chrono::steady_clock::now();
  bool ready = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    const fs::path c1 = o / "runs" / "0001" / "cycles.csv";
    if (fs::exists(o / "runs" / "0000" / "summary.json") && fs::exists(c1) && lines(slurp(c1)) >= 3) {
      ready = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(ready) << slurp(log);
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + o.string() + " --jobs 2", &out)) << out;
  EXPECT_NE(out.find("1 finished already"), std::string::npos) << out;
  EXPECT_NE(out.find("resume runs/0001"), std::string::npos) << out;
  const auto t = nlohmann::json::parse(slurp(o / "table.json"));
  for (const auto& r : t["runs"]) EXPECT_EQ(r["status"], "finished") << r.dump();
  // The interrupted run against the same scene run in one go.
  ASSERT_EQ(0, run("run " + (o / "runs" / "0001.json").string() + " --quiet --out " + (d / "ref").string()));
  for (const char* f : {"cycles.csv", "series.csv", "vortex.csv", "vortex_lives.csv"})
    EXPECT_EQ(slurp(d / "ref" / f), slurp(o / "runs" / "0001" / f)) << f;
  EXPECT_EQ(lines(slurp(o / "runs" / "0001" / "cycles.csv")), 9);
}

// A sweep directory laid out before integration.disk_order existed (run
// files without the key, runs made in input order) goes on in input order.
TEST(Sweep, OldSweepWithoutDiskOrderContinuesInInputOrder) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(1, R"({"particles.seed": [1, 2]})");
  const fs::path o = d / "o";
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + o.string() + " --task 0", &out)) << out;
  ASSERT_FALSE(fs::exists(o / "runs" / "0001" / "summary.json"));
  for (const char* name : {"0000.json", "0001.json"}) {  // as the older build wrote them
    auto j = nlohmann::ordered_json::parse(slurp(o / "runs" / name));
    ASSERT_EQ(j["integration"]["disk_order"], "spatial");
    j["integration"].erase("disk_order");
    std::ofstream(o / "runs" / name) << j.dump(2) << "\n";
  }
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + o.string(), &out)) << out;
  EXPECT_NE(out.find("1 finished already"), std::string::npos) << out;
  EXPECT_EQ(nlohmann::json::parse(slurp(o / "runs" / "0001.json"))["integration"]["disk_order"], "input");
  const auto sum = nlohmann::json::parse(slurp(o / "runs" / "0001" / "summary.json"));
  EXPECT_EQ(sum["status"], "finished");
  EXPECT_EQ(sum["scene"]["integration"]["disk_order"], "input");
  // A fresh directory for the same sweep file uses the default order.
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "fresh").string() + " --task 1", &out));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "fresh" / "runs" / "0001.json"))["integration"]["disk_order"], "spatial");
}

TEST(Sweep, SlurmFilesRunAsArrayTasks) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(2, R"({"loading.delta_sigma": [0.1, 0.2, 0.3]})");
  const fs::path o = d / "o";
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + o.string() +
                       " --emit slurm --slurm-option=--partition=debug", &out)) << out;
  const std::string arr = slurp(o / "slurm" / "array.sbatch");
  EXPECT_NE(arr.find("#SBATCH --array=0-2\n"), std::string::npos) << arr;
  EXPECT_NE(arr.find("#SBATCH --partition=debug\n"), std::string::npos) << arr;
  EXPECT_NE(arr.find("--task \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << arr;
  EXPECT_NE(slurp(o / "slurm" / "submit.sh").find("--dependency=afterany"), std::string::npos);
  EXPECT_FALSE(fs::exists(o / "runs" / "0000" / "summary.json"));  // nothing ran
  // What the scheduler does: run the script once per task id, then collect.
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(0, std::system(("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " sh " + (o / "slurm" / "array.sbatch").string() +
                              " > /dev/null 2>&1").c_str()));
  ASSERT_EQ(0, std::system(("sh " + (o / "slurm" / "collect.sbatch").string() + " > /dev/null 2>&1").c_str()));
  const auto t = nlohmann::json::parse(slurp(o / "table.json"));
  ASSERT_EQ(t["runs"].size(), 3u);
  for (const auto& r : t["runs"]) EXPECT_EQ(r["status"], "finished");
  // --collect on an unfinished sweep says so in its exit code and the table.
  std::ofstream(d / "s2.json") << tiny_sweep(2, R"({"loading.delta_sigma": [0.1, 0.2]})");
  EXPECT_EQ(3, run("sweep " + (d / "s2.json").string() + " --out " + (d / "o2").string() + " --collect"));
  EXPECT_NE(slurp(d / "o2" / "table.csv").find("not run"), std::string::npos);
}

TEST(Sweep, BadSweepFilesAreRefusedWithTheProblemNamed) {
  const fs::path d = tmpdir();
  auto check = [&](const std::string& body, const std::string& expect) {
    std::ofstream(d / "bad.json") << body;
    std::string out;
    EXPECT_EQ(2, run("sweep " + (d / "bad.json").string() + " --out " + (d / "o").string(), &out)) << body;
    EXPECT_NE(out.find(expect), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(d / "o" / "runs" / "0000"));
  };
  check(R"({"grid": {"loading.delta_sigma": 0.1}})", "needs a non-empty array");
  check(R"({"grid": {"loading.nope": [1]}})", "nope");
  check(R"({"grid": {"loading.delta_sigma": [-1]}})", "delta_sigma");
  check(R"({"runs": []})", "unknown key 'runs'");
  check(R"({"list": [{"contact.mu": 0.1}], "grid": {"contact.mu": [0.2]}})", "in both list and grid");
  check(R"({"base": "no_such_scene"})", "no_such_scene");
  check(R"({"grid": )", "not valid JSON");
  check(R"({"grid": {"s": [{"particles.seed": 1}, 2]}})", "mixes objects and plain values");
  check(R"({"grid": {"particles.seed": [1], "s": [{"particles.seed": 2}]}})", "set by two grid axes");
  check(R"({"samples": "new"})", "must be \"fresh\"");
  check(R"({"samples": "fresh", "grid": {"particles.packing": ["a.xyr"]}})", "'samples' is \"fresh\"");
}

TEST(Sweep, FreshSamplesArePreparedPerRunAtTheirOwnConditions) {
  // Each run compresses its own sample of its own seed at its own P0 and
  // prep.mu; the base's packing file is not used.
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << R"({"name": "fresh", "samples": "fresh",
    "base": {"particles": {"count": 150, "packing": "/nonexistent.xyr"}, "loading": {"t0": 300, "cycles": 1},
             "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20, "energy": false}},
    "grid": {"prep.mu": [0, 1], "particles.seed": [1, 2]}})";
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  const auto t = nlohmann::json::parse(slurp(d / "o" / "table.json"));
  ASSERT_EQ(t["runs"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const auto& r = t["runs"][k];
    EXPECT_EQ(r["status"], "finished");
    const auto scene = nlohmann::json::parse(slurp(d / "o" / "runs" / (r["dir"].get<std::string>().substr(5) + ".json")));
    EXPECT_EQ(scene["particles"]["packing"], "");
    EXPECT_GT(r["prep_phi"].get<double>(), 0.7);
  }
  // Different seeds, different samples; frictionless compression the denser.
  EXPECT_NE(t["runs"][0]["prep_phi"], t["runs"][1]["prep_phi"]);
  EXPECT_GT(t["runs"][0]["prep_phi"].get<double>(), t["runs"][2]["prep_phi"].get<double>());
  EXPECT_GT(t["runs"][1]["prep_phi"].get<double>(), t["runs"][3]["prep_phi"].get<double>());
}

TEST(Sweep, ReportListsConditionsThatMakeNoCurve) {
  // One setting changed at a time: the two values of mu come with two
  // preparations, so no curve has two points of one axis, and the runs would
  // be in no table but for "Every condition".
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(2, R"({"particles.seed": [1, 2]}, "list": [{}, {"contact.mu": 0.3, "prep.mu": 0.2}, {"prep.mu": 0.0}])");
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  ASSERT_EQ(0, run("report " + (d / "o").string() + " --no-figures", &out)) << out;
  const std::string md = slurp(d / "o" / "report" / "report.md");
  const std::size_t at = md.find("### Every condition");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string table = md.substr(at, md.find("\n###", at + 1) - at);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n') - 6, 3) << table;  // heading, text, header: three conditions
  // The preparation's mu is named by its whole key beside the loading's.
  EXPECT_NE(table.find("| classic, mu=0.2, prep.mu=0 | 2 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| classic, mu=0.3, prep.mu=0.2 | 2 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| classic, mu=0.2 | 2 |"), std::string::npos) << table;
  // mu has two values but no curve along it: no empty table or figure for it.
  EXPECT_EQ(md.find("### Against mu"), std::string::npos) << md;
  EXPECT_EQ(md.find("m_r_vs_mu"), std::string::npos) << md;
}

TEST(Sweep, TheKtRowDrawsThePapersLawsBesideOurs) {
  // Figs. 11 and 15: the rate's slope -0.3, M_R's -0.28 and the zeta = 0.35
  // its Fig. 15 marks, in the figures; the power laws in the fits too.
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(2, R"({"contact.kt_over_kn": [0.1, 1.0]})");
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  ASSERT_EQ(0, run("report " + (d / "o").string(), &out)) << out;
  const fs::path r = d / "o" / "report";
  const std::string zeta = slurp(r / "zeta_vs_kt_over_kn.svg");
  EXPECT_NE(zeta.find("paper: zeta = 0.35"), std::string::npos) << zeta;
  // On the log10 k_t/k_n axis the rate and M_R are drawn on, zeta itself linear.
  EXPECT_NE(zeta.find(">log10 k_t / k_n<"), std::string::npos) << zeta;
  EXPECT_EQ(zeta.find("log10 zeta"), std::string::npos) << zeta;
  EXPECT_NE(slurp(r / "m_r_vs_kt_over_kn.svg").find("paper: slope -0.28"), std::string::npos);
  const std::string fits = slurp(r / "fits.csv");
  EXPECT_NE(fits.find("exponent -0.3"), std::string::npos) << fits;
  EXPECT_NE(fits.find("exponent -0.28"), std::string::npos) << fits;
}

// The fabric table (docs/model.md §8.12): per run the mean over the cycles
// of its window (the second half: 4-6 of 6) that have the columns, then
// over the runs that have any. The runs' fabric is replaced by known values:
// run k has a_c_peak 0.1 + 0.01 k, a_n_peak 0.3 + 0.02 k, a_c_end 0.05,
// a_n_end 0.1 in the window but nan at cycle 5 (a cycle without them), 5 before
// it; run 2 (delta sigma 0.3, seed 1) has none (a run of an earlier version).
TEST(Sweep, ReportTablesTheFabric) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(6, R"({"loading.delta_sigma": [0.1, 0.3], "particles.seed": [1, 2]})");
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  for (int run_k = 0; run_k < 4; ++run_k) {
    const fs::path csv = d / "o" / "runs" / ("000" + std::to_string(run_k)) / "cycles.csv";
    std::stringstream in(slurp(csv));
    std::string header, line, cell;
    std::getline(in, header);
    std::vector<std::string> names;
    for (std::stringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
    std::string text = header + "\n";
    for (int cycle = 1; std::getline(in, line); ++cycle) {
      std::vector<std::string> cells;
      for (std::stringstream c(line); std::getline(c, cell, ',');) cells.push_back(cell);
      const auto set = [&](const char* n, double v) {
        const auto at = std::find(names.begin(), names.end(), n) - names.begin();
        ASSERT_LT(at, static_cast<long>(cells.size())) << n;
        cells[at] = run_k == 2 || cycle == 5 ? "nan" : std::to_string(cycle < 4 ? 5.0 : v);
      };
      set("a_c_peak", 0.1 + 0.01 * run_k);
      set("a_n_peak", 0.3 + 0.02 * run_k);
      set("a_c_end", 0.05);
      set("a_n_end", 0.1);
      for (std::size_t c = 0; c < cells.size(); ++c) text += (c ? "," : "") + cells[c];
      text += "\n";
    }
    std::ofstream(csv) << text;
  }
  ASSERT_EQ(0, run("report " + (d / "o").string(), &out)) << out;
  const std::string md = slurp(d / "o" / "report" / "report.md");
  const std::size_t at = md.find("### Fabric against");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string table = md.substr(at, md.find("\n###", at + 1) - at);
  // 0.1: runs 0 and 1, a_c peak 0.105 +- 0.005, a_n peak 0.31 +- 0.01; the
  // rise (0.105 + 0.31) - (0.05 + 0.1).
  EXPECT_NE(table.find("| classic | 0.1 | 2 | 4–6 | 0.105 ± 0.005 | 0.05 | 0.31 ± 0.01 | 0.1 | 0.265 |"),
            std::string::npos) << table;
  // 0.3: run 3 alone.
  EXPECT_NE(table.find("| classic | 0.3 | 1 | 4–6 | 0.13 | 0.05 | 0.36 | 0.1 | 0.34 |"), std::string::npos) << table;
  // Runs without the columns give no table.
  for (int run_k = 0; run_k < 4; ++run_k) {
    const fs::path csv = d / "o" / "runs" / ("000" + std::to_string(run_k)) / "cycles.csv";
    std::string text = slurp(csv);
    for (std::size_t p = text.find("a_c_peak"); p != std::string::npos; p = text.find("a_c_peak")) text.replace(p, 8, "x_c_peak");
    std::ofstream(csv) << text;
  }
  ASSERT_EQ(0, run("report " + (d / "o").string(), &out)) << out;
  EXPECT_EQ(slurp(d / "o" / "report" / "report.md").find("### Fabric against"), std::string::npos);
}

TEST(Sweep, ReportFollowsMRAndZetaOverTheCycles) {
  // The paper's Fig. 6: M_R and zeta against N, a curve per condition. The
  // runs' M_R and zeta are replaced by known curves: at delta sigma = 0.1
  // the two samples' mean M_R is 140, 110, then 100 (the samples 5 above and
  // below it from cycle 2 on, 0.2 from cycle 3), zeta 0.30, 0.25, 0.22,
  // 0.21, then 0.2; at 0.3 M_R swings between 230 and 110 from cycle to
  // cycle, across the whole plot (no corner free for the legend). The end value is the
  // mean of the last 10 cycles; "level from" the first cycle from which the
  // mean stays within 1 % of it (M_R) or 0.01 (zeta).
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << tiny_sweep(12, R"({"loading.delta_sigma": [0.1, 0.3], "particles.seed": [1, 2]})");
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --jobs 2", &out)) << out;
  const double level_m[12] = {140, 110, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100};
  const double level_z[12] = {0.30, 0.25, 0.22, 0.21, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
  for (int run_k = 0; run_k < 4; ++run_k) {
    const fs::path csv = d / "o" / "runs" / ("000" + std::to_string(run_k)) / "cycles.csv";
    std::stringstream in(slurp(csv));
    std::string header, line, text;
    std::getline(in, header);
    std::vector<std::string> names;
    for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
    const auto col = [&](const char* n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
    const long m_col = col("m_r"), z_col = col("zeta");
    ASSERT_LT(m_col, static_cast<long>(names.size()));
    ASSERT_LT(z_col, static_cast<long>(names.size()));
    text = header + "\n";
    const double sign = run_k % 2 == 0 ? 1.0 : -1.0;  // seeds 1 and 2 either side of the mean
    for (int k = 0; std::getline(in, line); ++k) {
      std::vector<std::string> cells;
      for (std::stringstream c(line); std::getline(c, header, ',');) cells.push_back(header);
      const double spread = k == 0 ? 10.0 : k == 1 ? 5.0 : 0.2;
      const double m = (run_k < 2 ? level_m[k] : k % 2 == 0 ? 230.0 : 110.0) + sign * spread;
      cells[m_col] = std::to_string(m);
      cells[z_col] = std::to_string(level_z[k] + sign * 0.01);
      for (std::size_t c = 0; c < cells.size(); ++c) text += (c ? "," : "") + cells[c];
      text += "\n";
    }
    std::ofstream(csv) << text;
  }
  ASSERT_EQ(0, run("report " + (d / "o").string(), &out)) << out;
  const fs::path r = d / "o" / "report";
  const std::string md = slurp(r / "report.md");
  const std::size_t at = md.find("### M_R and ζ against N");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string table = md.substr(at, md.find("\n###", at + 1) - at);
  // 140 ± 10 at N = 1 (two samples 10 either side: s.e. 10); the end 100 and
  // 0.203 (cycles 3-12); M_R level from cycle 3, zeta (0.22 is 0.017 off) from 4.
  EXPECT_NE(table.find("| classic, delta_sigma=0.1 | 2 | 12 | 140 ± 10 | 100 | 3 | 0.3 ± 0.01 | 0.203 | 4 |"),
            std::string::npos) << table;
  // M_R swinging 230, 110, ...: the end is 170, and no cycle is within 1 % of it.
  EXPECT_NE(table.find("| classic, delta_sigma=0.3 | 2 | 12 | 230 ± 10 | 170 | not level | 0.3 ± 0.01 | 0.203 | 4 |"),
            std::string::npos) << table;
  // Both figures, with what the paper's Fig. 6 says beside ours; the curves
  // run the whole width, so the legend gets room above them and hides none
  // of their points.
  for (const char* svg : {"m_r_vs_cycle.svg", "zeta_vs_cycle.svg"}) {
    const std::string text = slurp(r / svg);
    EXPECT_NE(text.find("paper (Fig. 6)"), std::string::npos) << svg;
    EXPECT_NE(text.find("classic, delta_sigma=0.3"), std::string::npos) << svg;
    const Box box = legend_box(text);
    ASSERT_NE(box.at, std::string::npos) << svg;
    int points = 0;
    for (std::size_t line = text.find("<polyline "); line < box.at; line = text.find("<polyline ", line + 1)) {
      const std::size_t from = text.find("points=\"", line) + 8;
      std::stringstream pts(text.substr(from, text.find('"', from) - from));
      double px, py;
      char comma;
      while (pts >> px >> comma >> py) {
        ++points;
        EXPECT_FALSE(box.holds(px, py)) << svg << ": a point under the legend";
      }
    }
    EXPECT_EQ(points, 24) << svg;  // two conditions, 12 cycles
  }
  // Every cycle's means, as drawn: 12 cycles of each condition.
  const std::string csv = slurp(r / "resilience_vs_cycle.csv");
  EXPECT_EQ(csv.rfind("condition,runs,cycle,m_r,m_r_error,zeta,zeta_error\n", 0), 0u) << csv;
  EXPECT_EQ(lines(csv), 25) << csv;
  EXPECT_NE(csv.find("\"classic, delta_sigma=0.1\",2,1,140,10,0.3,0.01\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"classic, delta_sigma=0.1\",2,2,110,5,0.25,0.01\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"classic, delta_sigma=0.3\",2,2,110,5,0.25,0.01\n"), std::string::npos) << csv;
}

TEST(Sweep, BundleAxisSetsKeysTogether) {
  const fs::path d = tmpdir();
  std::ofstream(d / "s.json") << R"({"base": {"particles": {"count": 60}},
    "grid": {"loading.delta_sigma": [0.1, 0.2],
             "sample": [{"particles.seed": 3, "contact.mu": 0.3}, {"particles.seed": 4, "contact.mu": 0.4}]}})";
  std::string out;
  ASSERT_EQ(0, run("sweep " + (d / "s.json").string() + " --out " + (d / "o").string() + " --dry-run", &out));
  // The bundle is the innermost axis, its keys move together.
  EXPECT_NE(out.find("runs/0001 {\"loading.delta_sigma\":0.1,\"particles.seed\":4,\"contact.mu\":0.4}"),
            std::string::npos) << out;
  EXPECT_NE(out.find("runs/0002 {\"loading.delta_sigma\":0.2,\"particles.seed\":3,\"contact.mu\":0.3}"),
            std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4);
}

// The shipped sweeps (docs/reproduction.md) expand, and every packing they
// name is a shipped file: a sweep that fails after hours on a cluster because
// of a typo or a missing packing is what this guards against.
TEST(Sweep, ShippedSweepsExpandAndTheirPackingsExist) {
  const fs::path dir = fs::path(RATCHET_SOURCE_DIR) / "assets" / "sweeps";
  const fs::path out = tmpdir();
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++files;
    std::string msg;
    ASSERT_EQ(0, run("sweep " + e.path().string() + " --out " + (out / e.path().stem()).string() + " --dry-run", &msg))
        << e.path() << ": " << msg;
    // One line per run: "runs/NNNN {swept keys}"; packings relative to the sweep file.
    std::stringstream lines_in(msg);
    std::string line;
    int runs = 0;
    while (std::getline(lines_in, line)) {
      if (line.rfind("runs/", 0) != 0) continue;
      ++runs;
      const auto keys = nlohmann::json::parse(line.substr(line.find(' ') + 1));
      if (keys.contains("particles.packing") && !keys["particles.packing"].get<std::string>().empty()) {
        EXPECT_TRUE(fs::exists(dir / keys["particles.packing"].get<std::string>())) << e.path() << ": " << line;
      }
    }
    EXPECT_GT(runs, 0) << e.path();
  }
  EXPECT_GE(files, 5);  // quick, full, ensemble, rows, dtcheck
}
