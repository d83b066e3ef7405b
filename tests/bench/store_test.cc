// The campaign folder's state: one process per folder (lock), temporaries of live processes are
// never removed, every unit file is checked against the record's schema before it counts as
// finished, and the config hash covers the build.
#include "wbmo/bench/store.h"

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/test_campaign.h"
#include "wbmo/bench/build_info.h"
#include "wbmo/bench/test_problem_source.h"
#include "wbmo/common/error.h"

namespace wbmo::bench {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::TempDir;
using ::testing::ThrowsMessage;
using testing::TinySpec;
namespace fs = std::filesystem;

CampaignOptions Quiet(const fs::path& out) {
  CampaignOptions o;
  o.out = out;
  o.jobs = 1;
  o.progress = -2;
  o.write_report = false;
  o.versions = {{"wbmo", "test"}};
  return o;
}

// A pid that no longer runs: a child that exited and was reaped.
pid_t DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(UnitStore, ASecondOpenerIsRefusedNamingTheFolderAndTheHoldersPid) {
  TempDir dir("lock");
  const json manifest = {{"problem", "g06"}};
  {
    const UnitStore first(dir.path(), "h", manifest);
    EXPECT_THAT([&] { UnitStore second(dir.path(), "h", manifest); },
                ThrowsMessage<Error>(AllOf(HasSubstr(dir.path().string()),
                                           HasSubstr(fmt::format("pid {}", ::getpid())),
                                           HasSubstr("in use"))));
    // A whole campaign in the same folder is refused too, and writes nothing.
    EXPECT_THAT([&] { RunCampaign(TestProblemSource("g06"), TinySpec(), Quiet(dir.path())); },
                ThrowsMessage<Error>(HasSubstr("in use")));
    EXPECT_TRUE(fs::is_empty(dir.path() / "units"));
  }
  // Released with the first store.
  EXPECT_NO_THROW(UnitStore(dir.path(), "h", manifest));
}

TEST(UnitStore, OnlyTemporariesOfDeadProcessesOrOfThisOneAreRemoved) {
  TempDir dir("temps");
  const fs::path units = dir.path() / "units" / "feasible" / "cobyla";
  fs::create_directories(units);
  const fs::path live = units / fmt::format("seed-1.json.tmp-{}-0", ::getppid());
  const fs::path dead = units / fmt::format("seed-1.json.tmp-{}-0", DeadPid());
  const fs::path mine = units / fmt::format("seed-2.json.tmp-{}-7", ::getpid());
  const fs::path foreign = units / "notes.tmp-by-hand";
  for (const auto& f : {live, dead, mine, foreign}) std::ofstream(f) << "partial";
  const UnitStore store(dir.path(), "h", json{{"problem", "g06"}});
  EXPECT_TRUE(fs::exists(live));  // its process may still rename it into place
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(mine));
  EXPECT_TRUE(fs::exists(foreign));  // not a name we make
}

class UnitFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    RunCampaign(source_, spec_, Quiet(dir_.path()));
    good_ = ReadJsonFile(unit_);
  }
  // Runs the campaign again with `text` as one unit file; returns the units run and stderr.
  std::pair<int, std::string> RerunWith(const std::string& text) {
    std::ofstream(unit_) << text;
    ::testing::internal::CaptureStderr();
    int run = -1;
    try {
      run = RunCampaign(source_, spec_, Quiet(dir_.path())).units_run;
    } catch (...) {
      ::testing::internal::GetCapturedStderr();
      throw;
    }
    return {run, ::testing::internal::GetCapturedStderr()};
  }

  TempDir dir_{"unitfiles"};
  TestProblemSource source_{"g06"};
  CampaignSpec spec_ = TinySpec();
  fs::path unit_ = dir_.path() / "units/feasible/cobyla/seed-1.json";
  json good_;
};

TEST_F(UnitFiles, AWellFormedRecordPassesTheSchema) {
  EXPECT_EQ(UnitRecordProblem(good_, nullptr), "");
  Unit u;
  u.set = "feasible";
  u.algorithm = "cobyla";
  u.seed = 1;
  u.budget = 5;
  EXPECT_EQ(UnitRecordProblem(good_, &u), "");
  u.seed = 2;
  EXPECT_THAT(UnitRecordProblem(good_, &u), HasSubstr("seed-2"));
  EXPECT_EQ(RerunWith(good_.dump()).first, 0);
}

TEST_F(UnitFiles, NotAnObjectIsRerunWithAWarningNamingTheFile) {
  const auto [run, err] = RerunWith("[]");
  EXPECT_EQ(run, 1);
  EXPECT_THAT(err, HasSubstr(unit_.string()));
  EXPECT_THAT(err, HasSubstr("expected a JSON object"));
  EXPECT_EQ(UnitRecordProblem(ReadJsonFile(unit_), nullptr), "");
}

TEST_F(UnitFiles, ANumberBeyondDoublesRangeIsRerunWithAWarning) {
  const auto [run, err] = RerunWith("{\"F_star\": -5e030847079154391204}");
  EXPECT_EQ(run, 1);
  EXPECT_THAT(err, AllOf(HasSubstr(unit_.string()), HasSubstr("not valid JSON")));
}

TEST_F(UnitFiles, ARecordWithoutItsResultIsRerun) {
  json stripped = good_;
  stripped.erase("F_star");
  stripped.erase("history");
  const auto [run, err] = RerunWith(stripped.dump());
  EXPECT_EQ(run, 1);
  EXPECT_THAT(err, HasSubstr(unit_.string()));
  EXPECT_THAT(err, HasSubstr("F_star"));
}

TEST_F(UnitFiles, EveryFieldIsCheckedByName) {
  for (const auto& [key, value] : good_.items()) {
    json missing = good_;
    missing.erase(key);
    EXPECT_THAT(UnitRecordProblem(missing, nullptr), HasSubstr("'" + key + "'")) << key;
    json wrong = good_;
    wrong[key] = json::array({"?"});
    EXPECT_THAT(UnitRecordProblem(wrong, nullptr), HasSubstr(key)) << key;
  }
  json short_history = good_;
  short_history["history"]["f"].erase(0);
  EXPECT_THAT(UnitRecordProblem(short_history, nullptr), HasSubstr("history.f"));
  json bad_row = good_;
  bad_row["history"]["x"][0].push_back(1.0);
  EXPECT_THAT(UnitRecordProblem(bad_row, nullptr), HasSubstr("history.x"));
  json too_many = good_;
  too_many["evaluations"] = 99;
  EXPECT_THAT(UnitRecordProblem(too_many, nullptr), HasSubstr("evaluations"));
  EXPECT_THAT([] { ParseUnitRecord("{\"id\": 1", "u.json", nullptr); },
              ThrowsMessage<Error>(AllOf(HasSubstr("u.json"), HasSubstr("not valid JSON"))));
}

TEST(ConfigHash, CoversTheBuild) {
  const TestProblemSource g06("g06");
  const CampaignSpec spec = TinySpec();
  json build = BuildInfo();
  for (const char* key : {"wbmo", "mujoco", "nlopt", "build_type"}) {
    ASSERT_TRUE(build.contains(key)) << key;
    EXPECT_FALSE(build[key].get<std::string>().empty()) << key;
  }
  EXPECT_EQ(ConfigHash(g06, spec), ConfigHash(g06, spec, build));
  for (const char* key : {"wbmo", "mujoco", "nlopt", "build_type"}) {
    json other = build;
    other[key] = "other";
    EXPECT_NE(ConfigHash(g06, spec, other), ConfigHash(g06, spec, build)) << key;
  }
}

TEST(CampaignBounds, CountsBeyondTheirBoundsNameTheKey) {
  const auto parse = [](const std::string& alg) {
    return ParseCampaignSpec(YamlMap::LoadString("algorithms:\n  - " + alg + "\n", "c.yaml"));
  };
  EXPECT_THAT([&] { parse("{name: ccmaes, budget: 5, runs: 1000000000}"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("runs"), HasSubstr("10000"))));
  EXPECT_THAT([&] { parse("{name: ccmaes, budget: 1000000000}"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("budget"), HasSubstr("1000000"))));
  EXPECT_THAT([&] { parse("{name: ccmaes, budget: 1e300}"); },
              ThrowsMessage<Error>(HasSubstr("budget")));
  EXPECT_THAT([&] { parse("{name: ccmaes, budget: 2.5}"); },
              ThrowsMessage<Error>(HasSubstr("budget")));
  EXPECT_THAT([&] { parse("{name: ccmaes, budget: 5, first_seed: 99999999999}"); },
              ThrowsMessage<Error>(HasSubstr("first_seed")));
  EXPECT_EQ(parse("{name: ccmaes, budget: 1000000, runs: 10000}").algorithms[0].runs, kMaxRuns);
}

TEST(CampaignBounds, MemoryIsEstimatedBeforeAllocatingAndNamesTheKey) {
  const auto spec = [](int budget, int runs) {
    CampaignSpec s;
    AlgorithmSpec a;
    a.name = "ccmaes";
    a.budget = budget;
    a.runs = runs;
    AlgorithmSpec b = a;
    b.name = "cobyla";
    b.runs = 1;
    s.algorithms = {b, a};
    return s;
  };
  // The paper's full campaign fits in well under 1 GB.
  const MemoryEstimate paper = EstimateCampaignMemory(spec(2000, 30), 8, 10, 12, 2);
  EXPECT_LT(paper.bytes, 1e9);
  EXPECT_NO_THROW(CheckCampaignMemory(paper, 1e9));
  const MemoryEstimate many = EstimateCampaignMemory(spec(5, kMaxRuns), 100000, 10, 12, 2);
  EXPECT_EQ(many.key, "optimization.algorithms[1].runs");
  EXPECT_THAT([&] { CheckCampaignMemory(many, 1e9); },
              ThrowsMessage<Error>(AllOf(HasSubstr("algorithms[1].runs"), HasSubstr("GB"))));
  const MemoryEstimate long_runs = EstimateCampaignMemory(spec(kMaxBudget, 1), 8, 10, 12, 64);
  EXPECT_EQ(long_runs.key, "optimization.algorithms[1].budget");
  EXPECT_THROW(CheckCampaignMemory(long_runs, 1e9), Error);
  EXPECT_GT(CampaignMemoryLimit(), 1e8);
}

TEST(CampaignBounds, JobsBeyondTheBoundAreRefused) {
  TempDir dir("jobs");
  CampaignOptions o = Quiet(dir.path());
  o.jobs = 1000000;
  EXPECT_THAT([&] { RunCampaign(TestProblemSource("g06"), TinySpec(), o); },
              ThrowsMessage<Error>(HasSubstr("--jobs")));
}

}  // namespace
}  // namespace wbmo::bench
