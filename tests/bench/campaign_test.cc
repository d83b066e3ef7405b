// The tiny campaign end to end on a stand-in problem (g06 of CEC 2006): every output exists and
// parses, the table has the rows and columns of Table II, threads give the results of one
// thread, a rerun runs nothing, a changed config is refused.
#include "wbmo/bench/campaign.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/test_campaign.h"
#include "wbmo/bench/report.h"
#include "wbmo/bench/store.h"
#include "wbmo/bench/test_problem_source.h"
#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"

namespace wbmo::bench {
namespace {

using nlohmann::json;
using testing::ComparableUnits;
using testing::TempDir;
using testing::TinySpec;
namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> ReadCsvCells(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadText(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

CampaignOptions Quiet(const fs::path& out, int jobs) {
  CampaignOptions o;
  o.out = out;
  o.jobs = jobs;
  o.progress = -2;
  o.config_file = "tiny.yaml";
  o.versions = {{"wbmo", "test"}};
  return o;
}

TEST(Campaign, UnitsInTableOrderWithFilters) {
  const CampaignSpec spec = TinySpec();
  const auto units = MakeUnits(spec, {"feasible", "infeasible"});
  ASSERT_EQ(units.size(), 8u);  // 2 sets x (1 + 1 + 2)
  EXPECT_EQ(units[0].Id(), "feasible/ags/seed-1");
  EXPECT_EQ(units[3].Id(), "feasible/ccmaes/seed-2");
  EXPECT_EQ(units[7].Id(), "infeasible/ccmaes/seed-2");
  for (int i = 0; i < 8; ++i) EXPECT_EQ(units[static_cast<std::size_t>(i)].index, i);
  const auto some = MakeUnits(spec, {"feasible", "infeasible"}, {"infeasible"}, {"ccmaes"});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].index, 6);
  EXPECT_THROW(MakeUnits(spec, {"feasible"}, {"nope"}), Error);
  EXPECT_THROW(MakeUnits(spec, {"feasible"}, {}, {"isres"}), Error);
  EXPECT_THROW(MakeUnits(spec, {"a/b"}), Error);
}

TEST(Campaign, SpecErrorsNameTheKey) {
  const auto parse = [](const std::string& text) {
    return ParseCampaignSpec(YamlMap::LoadString(text, "c.yaml"));
  };
  EXPECT_THAT([&] { parse("algorithms:\n  - {name: foo, budget: 5}\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("algorithms")));
  EXPECT_THAT([&] { parse("algorithms:\n  - {name: ags, budget: 0}\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("budget")));
  EXPECT_THAT([&] { parse("algorithms:\n  - {name: ags, budget: 5, runs: 0}\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("runs")));
  EXPECT_THAT([&] { parse("algorithms:\n  - {name: ags, budget: 5, sigma: 1}\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("sigma")));
  EXPECT_THAT(
      [&] { parse("algorithms:\n  - {name: ags, budget: 5}\n  - {name: ags, budget: 6}\n"); },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("twice")));
  EXPECT_THAT([&] { parse("algorithms: []\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("at least one")));
  const CampaignSpec ok = parse(
      "convergence_set: r2\nalgorithms:\n  - {name: ccmaes, label: CCMA-ES, budget: 500, runs: "
      "30, initial_step: 0.1}\n");
  EXPECT_EQ(ok.convergence_set, "r2");
  ASSERT_EQ(ok.algorithms.size(), 1u);
  EXPECT_EQ(ok.algorithms[0].Seeds().size(), 30u);
  EXPECT_EQ(ok.algorithms[0].Seeds().back(), 30u);
  EXPECT_DOUBLE_EQ(*ok.algorithms[0].initial_step, 0.1);
  EXPECT_TRUE(ok.algorithms[0].early_stop);  // the default
  const CampaignSpec off = parse("algorithms:\n  - {name: ccmaes, budget: 5, early_stop: false}\n");
  EXPECT_FALSE(off.algorithms[0].early_stop);
  EXPECT_NE(off.ResultDefiningJson(), ok.ResultDefiningJson());
  EXPECT_THAT([&] { parse("algorithms:\n  - {name: ccmaes, budget: 5, early_stop: maybe}\n"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("early_stop")));
  // Our Bayesian optimizer is accepted by name like the others.
  const CampaignSpec bo = parse("algorithms:\n  - {name: bo, label: BO, budget: 100, runs: 3}\n");
  EXPECT_EQ(bo.algorithms[0].name, "bo");
  EXPECT_EQ(bo.algorithms[0].budget, 100);
}

TEST(Campaign, HashCoversProblemAndAlgorithmsOnly) {
  const TestProblemSource g06("g06"), g07("g07");
  CampaignSpec a = TinySpec(), b = TinySpec(), c = TinySpec(6);
  b.convergence_set = "infeasible";  // figures only: same results
  EXPECT_EQ(ConfigHash(g06, a), ConfigHash(g06, b));
  EXPECT_NE(ConfigHash(g06, a), ConfigHash(g06, c));
  EXPECT_NE(ConfigHash(g06, a), ConfigHash(g07, a));
  EXPECT_EQ(ConfigHash(g06, a).size(), 16u);
}

// A unit record's history (f and feasible per evaluation) rebuilds the run's History as far as
// `wbmo optimize --runs` summarizes it (optim::HistoryOf): feasibility, best feasible f and the
// evaluations to the optimum of the run itself.
TEST(Campaign, RecordHistoryRebuildsTheRunsHistory) {
  const TestProblemSource source("g06");
  CampaignSpec spec = TinySpec(300);
  spec.feasibility_tolerance = 1e-9;
  const Unit unit = MakeUnits(spec, source.SetNames(), {"infeasible"}, {"cobyla"}).at(0);
  const auto problem = source.MakeProblem(unit.set);
  const json record = RunUnit(unit, spec, source, *problem, "hash", json::object());
  std::vector<double> f;
  std::vector<bool> feasible;
  for (const auto& v : record["history"]["f"])  // null: not finite
    f.push_back(v.is_number() ? v.get<double>() : std::nan(""));
  for (const auto& v : record["history"]["feasible"]) feasible.push_back(v.get<int>() != 0);
  const optim::History rebuilt = optim::HistoryOf(f, feasible);

  optim::RunSpec rs;
  rs.algorithm = "cobyla";
  rs.x0 = source.StartPoint("infeasible");
  rs.options.budget = 300;
  rs.options.feasibility_tolerance = 1e-9;
  const auto fresh = source.MakeProblem(unit.set);
  const optim::RunRecord run = optim::RunOptimizer(*fresh, rs);
  ASSERT_EQ(rebuilt.size(), run.history.size());
  EXPECT_FALSE(run.history.entries.front().feasible);  // some infeasible entries first
  for (int i = 0; i < rebuilt.size(); ++i) {
    const auto& a = rebuilt.entries[static_cast<std::size_t>(i)];
    const auto& b = run.history.entries[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.feasible, b.feasible) << i;
    EXPECT_EQ(a.any_feasible, b.any_feasible) << i;
    if (b.any_feasible) {
      EXPECT_EQ(a.best_feasible_f, b.best_feasible_f) << i;
    }
  }
  const double f_opt = -6961.81387558015;
  EXPECT_GE(run.history.FirstIndexWithin(f_opt, 1e-4), 1);
  EXPECT_EQ(rebuilt.FirstIndexWithin(f_opt, 1e-4), run.history.FirstIndexWithin(f_opt, 1e-4));
  EXPECT_THROW(optim::HistoryOf({1.0}, {}), Error);
}

TEST(Campaign, TinyCampaignEndToEnd) {
  TempDir dir("tiny");
  const TestProblemSource source("g06");
  const CampaignSpec spec = TinySpec();
  const CampaignOutcome out = RunCampaign(source, spec, Quiet(dir.path(), 2));
  EXPECT_TRUE(out.is_root);
  EXPECT_EQ(out.units_total, 8);
  EXPECT_EQ(out.units_run, 8);
  EXPECT_EQ(out.units_skipped, 0);

  // Unit files, each with its history.
  for (const Unit& u : MakeUnits(spec, source.SetNames())) {
    const fs::path f = dir.path() / "units" / (u.Id() + ".json");
    ASSERT_TRUE(fs::exists(f)) << f;
    const json rec = ReadJsonFile(f);
    EXPECT_EQ(rec.at("id"), u.Id());
    EXPECT_EQ(rec.at("config_hash"), out.config_hash);
    const json& h = rec.at("history");
    EXPECT_EQ(h.at("f").size(), rec.at("evaluations").get<std::size_t>());
    EXPECT_EQ(h.at("x").size(), h.at("f").size());
    EXPECT_EQ(h.at("constraints").size(), 2u);  // g06
  }

  // results.json: every unit, every documented field.
  const json results = ReadJsonFile(dir.path() / "results.json");
  ASSERT_EQ(results.at("units").size(), 8u);
  EXPECT_EQ(results.at("campaign").at("config_hash"), out.config_hash);
  for (const auto& u : results.at("units")) {
    for (const char* key :
         {"set", "algorithm", "seed", "F_initial", "F_star", "I", "feasible_start", "feasible_end",
          "status", "evaluations", "infeasible_evaluations", "wall_seconds", "best_weights",
          "versions", "config_hash"})
      EXPECT_TRUE(u.contains(key)) << key;
    EXPECT_FALSE(u.contains("history"));
    EXPECT_LE(u.at("evaluations").get<int>(), 5);
    EXPECT_EQ(u.at("versions").at("wbmo"), "test");
    if (u.at("set") == "feasible") {
      EXPECT_TRUE(u.at("feasible_start").get<bool>());
      EXPECT_TRUE(u.at("F_initial").is_number());
      EXPECT_TRUE(u.at("I").is_number());
      // Eq. 18 from the record's own numbers.
      EXPECT_DOUBLE_EQ(u.at("I").get<double>(),
                       1.0 - u.at("F_star").get<double>() / u.at("F_initial").get<double>());
      EXPECT_GE(u.at("I").get<double>(), 0.0);  // F* includes x0
    } else {
      EXPECT_FALSE(u.at("feasible_start").get<bool>());
      EXPECT_TRUE(u.at("F_initial").is_null());
      EXPECT_TRUE(u.at("I").is_null());
      if (u.at("algorithm") == "ccmaes") {
        EXPECT_EQ(u.at("status"), "infeasible_start");
        EXPECT_EQ(u.at("evaluations"), 1);
      }
    }
  }

  // table.csv: header + one row per set, 3 + 13 columns per algorithm.
  const auto csv = ReadCsvCells(dir.path() / "table.csv");
  ASSERT_EQ(csv.size(), 3u);
  ASSERT_EQ(csv[0].size(), 3u + 3u * 13u);
  EXPECT_EQ(csv[0][0], "set");
  EXPECT_EQ(csv[0][3], "ags_runs");
  EXPECT_EQ(csv[0][3 + 2 * 13 + 3], "ccmaes_F_star");
  EXPECT_EQ(csv[1][0], "feasible");
  EXPECT_EQ(csv[2][0], "infeasible");
  for (const auto& row : csv) EXPECT_EQ(row.size(), csv[0].size());
  EXPECT_EQ(csv[2][1], "/");                // infeasible start: no F_initial
  EXPECT_EQ(csv[2][3 + 2 * 13 + 0], "2");   // ccmaes runs
  EXPECT_EQ(csv[2][3 + 2 * 13 + 3], "//");  // ccmaes cannot start
  EXPECT_EQ(csv[2][3 + 13 + 6], "/");       // cobyla I from an infeasible start
  EXPECT_NE(csv[1][1], "/");
  EXPECT_NO_THROW((void)std::stod(csv[1][3 + 2 * 13 + 6]));  // ccmaes median I

  // table.md: one header, one rule, one row per set, 2 + 3 columns per algorithm.
  const std::string md = ReadText(dir.path() / "table.md");
  std::vector<std::string> table_lines;
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '|') table_lines.push_back(line);
  ASSERT_EQ(table_lines.size(), 4u);
  for (const auto& line : table_lines)
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 1 + 2 + 3 * 3) << line;
  EXPECT_THAT(table_lines[0], ::testing::HasSubstr("CCMA-ES F* median (IQR), 2 runs"));
  EXPECT_THAT(table_lines[3], ::testing::HasSubstr("| infeasible | / |"));
  EXPECT_THAT(table_lines[3], ::testing::HasSubstr("//"));

  EXPECT_TRUE(fs::exists(dir.path() / "campaign.json"));
  EXPECT_TRUE(fs::exists(dir.path() / "log.jsonl"));
}

TEST(Campaign, ThreadsGiveTheResultsOfOneThreadAndRerunSkips) {
  TempDir one("one"), two("two");
  const TestProblemSource source("g06");
  const CampaignSpec spec = TinySpec(12);
  RunCampaign(source, spec, Quiet(one.path(), 1));
  RunCampaign(source, spec, Quiet(two.path(), 3));
  const auto a = ComparableUnits(ReadJsonFile(one.path() / "results.json"));
  const auto b = ComparableUnits(ReadJsonFile(two.path() / "results.json"));
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a, b);

  const auto before = fs::last_write_time(one.path() / "units/feasible/ags/seed-1.json");
  const CampaignOutcome again = RunCampaign(source, spec, Quiet(one.path(), 2));
  EXPECT_EQ(again.units_run, 0);
  EXPECT_EQ(again.units_skipped, 8);
  EXPECT_EQ(fs::last_write_time(one.path() / "units/feasible/ags/seed-1.json"), before);
  EXPECT_EQ(ComparableUnits(ReadJsonFile(one.path() / "results.json")), a);
}

TEST(Campaign, FilteredRunsAddUpToTheWholeCampaign) {
  TempDir whole("whole"), parts("parts");
  const TestProblemSource source("g06");
  const CampaignSpec spec = TinySpec();
  RunCampaign(source, spec, Quiet(whole.path(), 2));
  CampaignOptions o = Quiet(parts.path(), 2);
  o.only_sets = {"infeasible"};
  EXPECT_EQ(RunCampaign(source, spec, o).units_run, 4);
  EXPECT_EQ(ReadJsonFile(parts.path() / "results.json").at("units").size(), 4u);
  o.only_sets = {};
  o.only_algorithms = {"ccmaes"};
  EXPECT_EQ(RunCampaign(source, spec, o).units_run, 2);  // feasible/ccmaes x 2 seeds
  o.only_algorithms = {};
  EXPECT_EQ(RunCampaign(source, spec, o).units_run, 2);  // feasible/ags, feasible/cobyla
  EXPECT_EQ(ComparableUnits(ReadJsonFile(parts.path() / "results.json")),
            ComparableUnits(ReadJsonFile(whole.path() / "results.json")));
}

TEST(Campaign, ChangedConfigIsRefused) {
  TempDir dir("changed");
  const TestProblemSource source("g06");
  RunCampaign(source, TinySpec(), Quiet(dir.path(), 1));
  EXPECT_THAT([&] { RunCampaign(source, TinySpec(6), Quiet(dir.path(), 1)); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("config hash")));
  const TestProblemSource other("g07");
  EXPECT_THROW(RunCampaign(other, TinySpec(), Quiet(dir.path(), 1)), Error);
  // Nothing of the first campaign was touched.
  EXPECT_EQ(ReadJsonFile(dir.path() / "results.json").at("units").size(), 8u);
}

TEST(Campaign, StaleTemporariesAndBrokenUnitFilesAreRedone) {
  TempDir dir("broken");
  const TestProblemSource source("g06");
  const CampaignSpec spec = TinySpec();
  RunCampaign(source, spec, Quiet(dir.path(), 1));
  const fs::path unit = dir.path() / "units/feasible/cobyla/seed-1.json";
  const json good = ReadJsonFile(unit);
  // A temporary of this process (as a killed run's would be, whose pid no longer runs).
  const std::string stale = fmt::format(".tmp-{}-1", ::getpid());
  {
    std::ofstream(unit) << "{\"id\": \"trunc";  // not written by us (we rename whole files)
    std::ofstream(unit.string() + stale) << "partial";
  }
  const CampaignOutcome again = RunCampaign(source, spec, Quiet(dir.path(), 1));
  EXPECT_EQ(again.units_run, 1);
  EXPECT_FALSE(fs::exists(unit.string() + stale));
  json redone = ReadJsonFile(unit);
  json expected = good;
  redone.erase("wall_seconds");
  expected.erase("wall_seconds");
  EXPECT_EQ(redone, expected);
}

}  // namespace
}  // namespace wbmo::bench
