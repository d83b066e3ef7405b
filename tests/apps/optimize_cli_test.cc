// `wbmo optimize` on the known problems: one run with --out (result.json, history.csv),
// --runs summary (a campaign: --out is its folder, resumable; without --out nothing is left
// behind), --json, the infeasible-start refusal of the CMA-ES and bad input.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace {

using ::testing::HasSubstr;

using wbmo::test::CliRun;
using wbmo::test::ReadFile;

CliRun Optimize(const std::string& args) { return wbmo::test::RunWbmo("optimize " + args); }

TEST(OptimizeCli, OneRunWritesResultAndHistory) {
  const std::string out = (wbmo::test::ScratchDir("optimize_cli") / "out").string();
  const CliRun r = Optimize("--problem g06 --algorithm ccmaes --budget 1500 --seed 2 --out '" +
                            out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["algorithm"], "ccmaes");
  EXPECT_EQ(j["status"], "budget_exhausted");
  EXPECT_NEAR(j["F_star"].get<double>(), -6961.81387558015, 0.7);
  const auto file = nlohmann::json::parse(ReadFile(out + "/result.json"));
  for (const char* key : {"problem", "set", "algorithm", "seed", "F_initial", "F_star", "I",
                          "feasible_end", "status", "evaluations", "infeasible_evaluations",
                          "best_weights", "initial_weights", "best_margins", "versions"})
    EXPECT_TRUE(file.contains(key)) << key;
  EXPECT_EQ(file["evaluations"], 1500);
  const std::string csv = ReadFile(out + "/history.csv");
  EXPECT_THAT(csv, HasSubstr("evaluation,feasible,any_feasible,f,best_feasible_f"));
  std::istringstream lines(csv);
  int rows = -1;  // the header
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 1500);
}

TEST(OptimizeCli, RunsSummary) {
  // The campaign runs in a temporary folder, removed afterwards.
  const auto tmp = wbmo::test::ScratchDir("optimize_tmp");
  const CliRun r = wbmo::test::RunWbmo(
      "optimize --problem tr2 --algorithm ccmaes --budget 1000 --runs 5 --jobs 2 --json",
      "TMPDIR=" + wbmo::test::Quote(tmp.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(tmp));
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"problem", "algorithm", "start", "budget", "seeds", "rel_tol", "f_opt", "runs", "successes",
        "success_rate", "median_evaluations_to_optimum", "feasible_runs", "median_final_f"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["seeds"], nlohmann::json::parse("[1, 5]"));
  EXPECT_EQ(j["runs"], 5);
  EXPECT_EQ(j["successes"], 5);
  EXPECT_GT(j["median_evaluations_to_optimum"].get<double>(), 10);
  EXPECT_NEAR(j["median_final_f"].get<double>(), 2.0, 1e-4);
  const CliRun text = Optimize("--problem tr2 --algorithm cobyla --budget 300 --runs 2");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("median evaluations to the optimum"));
}

// --runs with --out: a campaign folder (units/, results.json) and summary.json, whose runs are
// the single runs of their seeds; the same command resumes a killed campaign; another
// command is refused rather than mixed in.
TEST(OptimizeCli, RunsWithOutAreAResumableCampaign) {
  const std::string out = (wbmo::test::ScratchDir("optimize_runs") / "out").string();
  const std::string args = "--problem g06 --algorithm ccmaes --budget 1500 --seed 2 --runs 3 ";
  const CliRun r = Optimize(args + "--out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 3);
  EXPECT_EQ(j["runs_finished_before"], 0);
  for (const char* file :
       {"campaign.json", "results.json", "table.md", "summary.json",
        "units/feasible/ccmaes/seed-2.json", "units/feasible/ccmaes/seed-4.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  const auto summary = nlohmann::json::parse(ReadFile(out + "/summary.json"));
  ASSERT_EQ(summary["runs_detail"].size(), 3u);
  EXPECT_EQ(summary["median_final_f"], j["median_final_f"]);

  // The second seed's record is the single run of seed 3.
  const nlohmann::json& detail = summary["runs_detail"][1];
  EXPECT_EQ(detail["seed"], 3);
  EXPECT_FALSE(detail.contains("history"));
  const auto single = nlohmann::json::parse(
      Optimize("--problem g06 --algorithm ccmaes --budget 1500 --seed 3 --json").out);
  for (const char* key : {"F_star", "F_initial", "evaluations", "infeasible_evaluations",
                          "evaluations_to_optimum", "best_weights", "status"})
    EXPECT_EQ(detail[key], single[key]) << key;

  // Killed after two seeds: the rerun runs the third only, with the same summary.
  std::filesystem::remove(out + "/units/feasible/ccmaes/seed-3.json");
  const CliRun again = Optimize(args + "--out '" + out + "' --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  auto k = nlohmann::json::parse(again.out);
  EXPECT_EQ(k["runs_finished_before"], 2);
  for (const char* key : {"successes", "median_evaluations_to_optimum", "median_final_f"})
    EXPECT_EQ(k[key], j[key]) << key;

  const CliRun other = Optimize(
      "--problem g06 --algorithm ccmaes --budget 1000 --seed 2 --runs 3 --out '" + out + "'");
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_THAT(other.err, HasSubstr("config hash"));
}

TEST(OptimizeCli, CmaesRefusesInfeasibleStartAndCobylaDoesNot) {
  const CliRun c = Optimize("--problem g06 --algorithm ccmaes --start infeasible --budget 100");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_THAT(c.out, HasSubstr("infeasible_start"));
  const CliRun n = Optimize(
      "--problem g06 --algorithm LN_COBYLA --start infeasible --budget 300 "
      "--feasibility-tol 1e-9 --json");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_TRUE(nlohmann::json::parse(n.out)["feasible_end"].get<bool>());
}

TEST(OptimizeCli, BadInputIsOneClearError) {
  const CliRun a = Optimize("--problem g99 --budget 10");
  EXPECT_EQ(a.exit_code, 1);
  EXPECT_THAT(a.err, HasSubstr("unknown test problem 'g99'"));
  const CliRun b = Optimize("--problem g06 --algorithm LD_MMA --budget 10");
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_THAT(b.err, HasSubstr("needs gradients"));
  const CliRun c = Optimize("--problem g07 --algorithm ags --budget 10 --start infeasible");
  EXPECT_EQ(c.exit_code, 0) << c.err;  // 10 variables: allowed
}

// Issue #12: "--budget 0" printed DBL_MAX in full; "--initial-step nan" was blamed on --problem.
TEST(OptimizeCli, OptionErrorsNameTheOptionAndAReadableRange) {
  struct Case {
    const char* args;
    const char* expect;
  };
  for (const Case& c : {
           Case{"--budget 0", "--budget: expected an integer in [1, 10000000], got '0'"},
           Case{"--budget 1000000000", "--budget: expected an integer in [1, 10000000]"},
           Case{"--runs 0", "--runs: expected an integer in [1, 10000]"},
           Case{"--initial-step nan",
                "--initial-step: expected a finite number in (0, 1], got "
                "'nan'"},
           Case{"--initial-step 2", "--initial-step: expected a finite number in (0, 1]"},
           Case{"--sigma-tol inf", "--sigma-tol: expected a finite number in (0, 1]"},
           Case{"--rel-tol -1", "--rel-tol: expected a finite number in (0, 1]"},
       }) {
    const CliRun r = Optimize(std::string("--problem g06 ") + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.args;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("--problem"))) << c.args;
    EXPECT_LT(r.err.size(), 200u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
