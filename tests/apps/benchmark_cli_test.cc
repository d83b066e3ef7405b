// `wbmo benchmark` and `wbmo plot` as a user runs them, on the tiny campaign of a stand-in
// problem (g06 with a sleep per evaluation, so that a run takes long enough to be killed):
// kill -9 and resume gives exactly one result per unit and the results of an uninterrupted
// run; 2 MPI ranks give the results of threads; a changed config is refused; plots exist.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

using wbmo::test::CliRun;
using wbmo::test::Quote;
using wbmo::test::ReadFile;
using wbmo::test::Src;

fs::path Scratch(const std::string& tag) { return wbmo::test::ScratchDir("benchmark_cli_" + tag); }

CliRun Wbmo(const std::string& args) { return wbmo::test::RunWbmo(args); }

// The tiny campaign: 2 sets (feasible, infeasible start) x AGS, COBYLA, CCMA-ES x 2 seeds,
// K = 5: 8 units of 5 evaluations of `delay` seconds each.
fs::path TinyConfig(const fs::path& dir, double delay, int budget = 5) {
  const fs::path file = dir / "tiny.yaml";
  std::ofstream(file) << "problem: {name: g06, evaluation_delay: " << delay << "}\n"
                      << "optimization:\n  algorithms:\n"
                      << "    - {name: ags, label: AGS, budget: " << budget << "}\n"
                      << "    - {name: cobyla, label: COBYLA, budget: " << budget << "}\n"
                      << "    - {name: ccmaes, label: CCMA-ES, budget: " << budget
                      << ", runs: 2, initial_step: 0.1}\n";
  return file;
}
constexpr int kUnits = 8;

std::string Args(const fs::path& config, const fs::path& out, int jobs) {
  return "benchmark --config '" + config.string() + "' --out '" + out.string() + "' --jobs " +
         std::to_string(jobs) + " --no-plots --progress plain --json";
}

// Unit files (finished units) and leftover temporaries under out/units.
void CountUnitFiles(const fs::path& out, int* finished, int* temporaries) {
  *finished = *temporaries = 0;
  if (!fs::exists(out / "units")) return;
  for (const auto& e : fs::recursive_directory_iterator(out / "units")) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos)
      ++*temporaries;
    else if (e.path().extension() == ".json")
      ++*finished;
  }
}

std::map<std::string, json> ComparableUnits(const fs::path& results) {
  std::map<std::string, json> out;
  const json j = json::parse(ReadFile(results));
  for (auto u : j.at("units")) {
    u.erase("wall_seconds");
    out[u.at("id").get<std::string>()] = u;
  }
  return out;
}

// Starts wbmo with `args` (no shell) and returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string binary = WBMO_BINARY;
  argv.push_back(binary.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// Starts the campaign, waits until `min_files` unit files exist (or `delay` has passed when
// min_files is 0), then kill -9. Returns the finished unit files at the kill.
int StartAndKill(const fs::path& config, const fs::path& out, int min_files,
                 std::chrono::milliseconds delay) {
  const pid_t pid = Spawn({"benchmark", "--config", config.string(), "--out", out.string(),
                           "--jobs", "2", "--no-plots", "--progress", "none"});
  EXPECT_GT(pid, 0);
  if (pid <= 0) return 0;
  const auto start = std::chrono::steady_clock::now();
  int finished = 0, temporaries = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    CountUnitFiles(out, &finished, &temporaries);
    if (min_files > 0 ? finished >= min_files : std::chrono::steady_clock::now() - start >= delay)
      break;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the campaign ended before it was killed";
  CountUnitFiles(out, &finished, &temporaries);
  return finished;
}

TEST(BenchmarkCli, KillNineAndResumeGivesOneResultPerUnitAndTheSameResults) {
  const fs::path dir = Scratch("kill");
  const fs::path config = TinyConfig(dir, 0.03);

  // Reference: uninterrupted.
  const CliRun ref = Wbmo(Args(config, dir / "ref", 2));
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  EXPECT_EQ(json::parse(ref.out).at("units_run"), kUnits);

  // Killed right after the first unit file appears, then at a later moment of the rerun.
  const fs::path out = dir / "killed";
  const int first = StartAndKill(config, out, 1, {});
  EXPECT_GE(first, 1);
  EXPECT_LT(first, kUnits);
  const int second = StartAndKill(config, out, 0, std::chrono::milliseconds(250));
  EXPECT_GE(second, first);

  const CliRun resumed = Wbmo(Args(config, out, 2));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const json summary = json::parse(resumed.out);
  EXPECT_EQ(summary.at("units_skipped").get<int>(), second);
  EXPECT_EQ(summary.at("units_run").get<int>(), kUnits - second);

  int finished = 0, temporaries = 0;
  CountUnitFiles(out, &finished, &temporaries);
  EXPECT_EQ(finished, kUnits);
  EXPECT_EQ(temporaries, 0);
  const auto a = ComparableUnits(dir / "ref" / "results.json");
  const auto b = ComparableUnits(out / "results.json");
  ASSERT_EQ(b.size(), static_cast<std::size_t>(kUnits));  // exactly one result per unit
  EXPECT_EQ(a, b);

  // A rerun of the finished campaign runs nothing.
  const CliRun again = Wbmo(Args(config, out, 2));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out).at("units_run"), 0);
}

TEST(BenchmarkCli, ChangedConfigIsRefused) {
  const fs::path dir = Scratch("changed");
  const CliRun first = Wbmo(Args(TinyConfig(dir, 0.0), dir / "out", 1));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const CliRun changed = Wbmo(Args(TinyConfig(dir, 0.0, 6), dir / "out", 1));
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_THAT(changed.err, HasSubstr("config hash"));
  EXPECT_THAT(changed.err, HasSubstr("--out"));
}

TEST(BenchmarkCli, BadArgumentsAreErrors) {
  const fs::path dir = Scratch("bad");
  const fs::path config = TinyConfig(dir, 0.0);
  CliRun r = Wbmo("benchmark --config '" + config.string() + "' --out '" + (dir / "o").string() +
                  "' --only-sets nope --no-plots");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("unknown set 'nope'"));
  // An unknown set of a figure names the config file, its line and the key.
  std::ofstream(dir / "figure_set.yaml") << "problem: {name: g06}\noptimization:\n"
                                            "  convergence_set: nosuch\n  algorithms:\n"
                                            "    - {name: cobyla, budget: 2}\n";
  r = Wbmo("benchmark --config '" + (dir / "figure_set.yaml").string() + "' --out '" +
           (dir / "o2").string() + "' --no-plots");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("figure_set.yaml:3: optimization.convergence_set: unknown set "
                               "'nosuch'"));
  std::ofstream(dir / "bad.yaml") << "problem: {name: g06}\noptimization:\n  algorithms:\n"
                                     "    - {name: ags, budget: 0}\n";
  r = Wbmo("benchmark --config '" + (dir / "bad.yaml").string() + "' --out '" +
           (dir / "o").string() + "' --no-plots");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4"));
  EXPECT_THAT(r.err, HasSubstr("budget"));
  r = Wbmo("plot '" + (dir / "nothing").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("results.json"));
}

TEST(BenchmarkCli, MpiTwoRanksGiveTheResultsOfThreads) {
#ifndef WBMO_HAVE_MPI
  GTEST_SKIP() << "wbmo was built without MPI (libopenmpi-dev not found)";
#else
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun not found (Debian package openmpi-bin)";
  const fs::path dir = Scratch("mpi");
  const fs::path config = TinyConfig(dir, 0.005, 12);
  const CliRun threads = Wbmo(Args(config, dir / "threads", 2));
  ASSERT_EQ(threads.exit_code, 0) << threads.err;
  // Under AddressSanitizer, OpenMPI's own leaks (its plugins are unloaded at MPI_Finalize,
  // so they cannot even be named) would fail the ranks at exit: leak reports do not change the
  // exit code of the ranks. The threads run above checks the same campaign code for leaks.
  const CliRun mpi = wbmo::test::RunWbmo(
      Args(config, dir / "mpi", 1),
      "mpirun --oversubscribe --allow-run-as-root -x LSAN_OPTIONS=exitcode=0 -np 2");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  // Only rank 0 prints the summary.
  const json summary = json::parse(mpi.out);
  EXPECT_EQ(summary.at("ranks"), 2);
  EXPECT_EQ(summary.at("units_run"), kUnits);
  const auto a = ComparableUnits(dir / "threads" / "results.json");
  const auto b = ComparableUnits(dir / "mpi" / "results.json");
  EXPECT_EQ(a.size(), static_cast<std::size_t>(kUnits));
  EXPECT_EQ(a, b);
#endif
}

TEST(BenchmarkCli, PlotWritesTheCampaignFigures) {
  if (std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") != 0 &&
      std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib not installed";
  const fs::path dir = Scratch("plot");
  const CliRun run = Wbmo(Args(TinyConfig(dir, 0.0, 20), dir / "out", 2));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CliRun plot = Wbmo("plot '" + (dir / "out").string() + "' --formats png");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  for (const char* f :
       {"fig5_convergence.png", "fig6_infeasible_starts.png", "fig7_feasible_starts.png"}) {
    const fs::path p = dir / "out" / "figures" / f;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
  }
}

TEST(BenchmarkCli, ReportIsOneSelfContainedPage) {
  if (std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") != 0 &&
      std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib not installed";
  const fs::path dir = Scratch("report");
  const CliRun run = Wbmo(Args(TinyConfig(dir, 0.0, 20), dir / "out", 2));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(Wbmo("plot '" + (dir / "out").string() + "' --formats svg").exit_code, 0);
  const CliRun r = Wbmo("report '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = ReadFile(dir / "out" / "report.html");
  EXPECT_THAT(page, HasSubstr("<h2>Table II</h2>"));
  EXPECT_THAT(page, HasSubstr("<figcaption>fig5_convergence</figcaption>"));
  EXPECT_THAT(page, HasSubstr("<svg"));  // inlined, not linked
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  const json results = json::parse(ReadFile(dir / "out" / "results.json"));
  EXPECT_THAT(page, HasSubstr(results.at("campaign").at("config_hash").get<std::string>()));
  // Every unit is listed, and its convergence data is the best feasible F after each improvement.
  const std::string open = "<script type=application/json id=curves>";
  const std::size_t at = page.find(open);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = page.find("</script>", at);
  const json curves = json::parse(page.substr(at + open.size(), end - at - open.size()));
  ASSERT_EQ(curves.size(), static_cast<std::size_t>(kUnits));
  for (const json& c : curves) {
    const json unit = json::parse(ReadFile(dir / "out" / "units" / (c.at("id").get<std::string>() + ".json")));
    const json& f = unit.at("history").at("f");
    const json& ok = unit.at("history").at("feasible");
    double best = 1e300;
    std::size_t k = 0;
    const json& pts = c.at("points");
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (ok[i].get<double>() == 0.0 || f[i].is_null() || f[i].get<double>() >= best) continue;
      best = f[i].get<double>();
      ASSERT_LT(k, pts.size()) << c.at("id");
      EXPECT_EQ(pts[k][0].get<std::size_t>(), i + 1) << c.at("id");
      EXPECT_EQ(pts[k][1].get<double>(), best) << c.at("id");
      ++k;
    }
    EXPECT_GE(pts.size(), k) << c.at("id");  // plus the last roll-out
    EXPECT_THAT(page, HasSubstr("<td>" + c.at("id").get<std::string>() + "</td>"));
  }
  // A lift-box campaign's rollouts.json (bench::LiftBoxSource::WriteArtifacts): the initial and
  // the best roll-out in task::EvaluationJson form, here two real roll-outs of the CLI.
  const CliRun initial = Wbmo("rollout --config " + Quote(Src("configs/lift_box.yaml")) +
                              " --set all --json");
  ASSERT_EQ(initial.exit_code, 0) << initial.err;
  json best = json::parse(initial.out);
  best["unit"] = "all/cobyla/seed-1";
  std::ofstream(dir / "out" / "rollouts.json")
      << json{{"initial", json::parse(initial.out)}, {"best", best}}.dump();
  ASSERT_EQ(Wbmo("report '" + (dir / "out").string() + "'").exit_code, 0);
  const std::string with_rollouts = ReadFile(dir / "out" / "report.html");
  EXPECT_THAT(with_rollouts,
              HasSubstr(fmt::format("<td>{:.3f}</td>", best.at("cost").get<double>())));
  EXPECT_THAT(with_rollouts, HasSubstr("best (all/cobyla/seed-1)"));
  const CliRun none = Wbmo("report '" + (dir / "nothing").string() + "'");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.err, HasSubstr("results.json"));
  const CliRun bad = Wbmo("report '" + (dir / "out").string() + "' --ablation '" +
                          (dir / "nope").string() + "'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--ablation"));
}

TEST(BenchmarkCli, OptimizeRunsTheLiftBoxTaskOfOneSet) {
  const std::string config = std::string(WBMO_SOURCE_DIR) + "/configs/lift_box.yaml";
  const CliRun r = Wbmo("optimize --config '" + config +
                        "' --set r_all --algorithm cobyla --budget 3 --no-progress --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("problem"), "lift_box");
  EXPECT_EQ(j.at("set"), "r_all");
  EXPECT_LE(j.at("evaluations").get<int>(), 3);
  EXPECT_EQ(j.at("initial_weights").size(), 10u);
  EXPECT_TRUE(j.at("initial_weights").contains("com_x[4]"));
  const CliRun bad = Wbmo("optimize --config '" + config + "' --set nope --budget 3");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("r_all"));  // lists the sets
  const CliRun both = Wbmo("optimize --problem g06 --config '" + config + "' --set r_all");
  EXPECT_EQ(both.exit_code, 1);
}

}  // namespace
