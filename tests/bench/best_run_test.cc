// bench/best_run.h: the best feasible run of a set, over records by hand and in a real (tiny)
// campaign folder, from its unit files and from its results.json; the errors.
#include "wbmo/bench/best_run.h"

#include <cmath>
#include <fstream>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"
#include "test_campaign.h"
#include "wbmo/bench/store.h"
#include "wbmo/bench/test_problem_source.h"

namespace wbmo::bench {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;
using testing::TempDir;

json Record(const std::string& set, const std::string& id, bool feasible, json f_star) {
  return {{"set", set},
          {"id", id},
          {"algorithm", "cobyla"},
          {"seed", 1},
          {"feasible_end", feasible},
          {"F_star", f_star},
          {"best_weights", {{"x0", 0.5}}}};
}

TEST(BestRun, TheLowestFeasibleFOfTheSet) {
  const std::vector<json> records = {
      Record("r1", "a", true, 150.0),   Record("r1", "b", false, nullptr),
      Record("r2", "c", true, 10.0),    Record("r1", "d", true, 120.0),
      Record("r1", "e", true, 120.0),   Record("r1", "f", false, 1.0),  // not feasible
      Record("r1", "g", true, nullptr),                                 // no F*
  };
  EXPECT_EQ(BestFeasibleRecord(records, "r1"), std::optional<std::size_t>(3));  // tie: id d < e
  std::vector<json> reversed(records.rbegin(), records.rend());
  EXPECT_EQ(reversed[BestFeasibleRecord(reversed, "r1").value()]["id"], "d");
  EXPECT_EQ(BestFeasibleRecord(records, "r2"), std::optional<std::size_t>(2));
  EXPECT_EQ(BestFeasibleRecord(records, "r3"), std::nullopt);
  EXPECT_EQ(BestFeasibleRecord({Record("r1", "b", false, nullptr)}, "r1"), std::nullopt);
}

// The best run of `set` as the test computes it from results.json, leaving out `skip`: (id, F*),
// or ("", NaN); on a tie the smallest id.
std::pair<std::string, double> Expected(const json& results, const std::string& set,
                                        const std::string& skip = "") {
  std::pair<std::string, double> best{"", NAN};
  for (const auto& u : results.at("units")) {
    if (u.at("set") != set || !u.at("feasible_end").get<bool>() || u.at("id") == skip) continue;
    const double f = u.at("F_star").get<double>();
    const std::string id = u.at("id").get<std::string>();
    if (best.first.empty() || f < best.second || (f == best.second && id < best.first))
      best = {id, f};
  }
  return best;
}

json WeightsOf(const json& results, const std::string& id) {
  for (const auto& u : results.at("units"))
    if (u.at("id") == id) return u.at("best_weights");
  return nullptr;
}

void WriteText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

TEST(BestRun, FromTheUnitFilesAndFromResultsJsonOfACampaign) {
  TempDir dir("best_run");
  const TestProblemSource source("g06");
  CampaignOptions o;
  o.out = dir.path();
  o.jobs = 2;
  o.progress = -2;
  o.versions = {{"wbmo", "test"}};
  RunCampaign(source, testing::TinySpec(), o);
  const json results = ReadJsonFile(dir.path() / "results.json");

  // From the unit files.
  const auto [id, f] = Expected(results, "feasible");
  ASSERT_FALSE(id.empty());
  const BestRun best = FindBestRun(dir.path(), "feasible");
  EXPECT_EQ(best.id, id);
  EXPECT_EQ(best.f_star, f);
  EXPECT_EQ(best.runs, 4);  // ags, cobyla, 2 ccmaes seeds
  EXPECT_EQ(best.file, (dir.path() / "units" / (id + ".json")).string());
  EXPECT_EQ(best.best_weights, WeightsOf(results, id));
  EXPECT_EQ(best.best_weights.size(), 2u);  // g06: x1, x2

  // Without units/: from results.json, the same run.
  fs::rename(dir.path() / "units", dir.path() / "units.moved");
  const BestRun from_results = FindBestRun(dir.path(), "feasible");
  EXPECT_EQ(from_results.id, id);
  EXPECT_EQ(from_results.f_star, f);
  EXPECT_EQ(from_results.file, (dir.path() / "results.json").string());
  EXPECT_EQ(from_results.best_weights, WeightsOf(results, id));
  fs::rename(dir.path() / "units.moved", dir.path() / "units");

  // A broken unit file is left out, as the campaign would rerun it: the next best wins.
  WriteText(dir.path() / "units" / (id + ".json"), "{ broken");
  const auto [second, f2] = Expected(results, "feasible", id);
  if (!second.empty()) {
    const BestRun next = FindBestRun(dir.path(), "feasible");
    EXPECT_EQ(next.id, second);
    EXPECT_EQ(next.f_star, f2);
    EXPECT_EQ(next.runs, 3);
  }

  // A set without runs lists the sets that have.
  EXPECT_THAT(ErrorOf([&] { FindBestRun(dir.path(), "r_all"); }),
              HasSubstr("no finished run of set r_all (sets with runs: feasible, infeasible)"));
}

TEST(BestRun, ErrorsNameTheFolderTheFileAndTheKey) {
  TempDir dir("best_run_errors");
  EXPECT_THAT(ErrorOf([&] { FindBestRun(dir.path(), "r_all"); }),
              HasSubstr(dir.path().string() + ": not a campaign folder"));

  const fs::path results = dir.path() / "results.json";
  json units = json::array({Record("r_all", "r_all/ags/seed-1", false, nullptr),
                            Record("r_all", "r_all/cobyla/seed-1", false, nullptr),
                            Record("s1", "s1/cobyla/seed-1", true, 100.0)});
  WriteText(results, json{{"units", units}}.dump());
  EXPECT_THAT(
      ErrorOf([&] { FindBestRun(dir.path(), "r_all"); }),
      HasSubstr(results.string() + ": no feasible run of set r_all: all 2 runs ended infeasible"));
  EXPECT_EQ(FindBestRun(dir.path(), "s1").id, "s1/cobyla/seed-1");
  EXPECT_THAT(ErrorOf([&] { FindBestRun(dir.path(), "s2"); }),
              HasSubstr("no finished run of set s2 (sets with runs: r_all, s1)"));

  units[1].erase("best_weights");
  WriteText(results, json{{"units", units}}.dump());
  EXPECT_THAT(ErrorOf([&] { FindBestRun(dir.path(), "r_all"); }),
              HasSubstr(results.string() + ": units[1].best_weights: expected an object"));
  WriteText(results, "[1, 2]");
  EXPECT_THAT(ErrorOf([&] { FindBestRun(dir.path(), "r_all"); }),
              HasSubstr(results.string() + ": units: expected a list of unit records"));
}

}  // namespace
}  // namespace wbmo::bench
