#include "wbmo/optim/optimizer.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::optim {
namespace {

using ::testing::HasSubstr;

Vec V2(double a, double b) { return (Vec(2) << a, b).finished(); }

TEST(Feasibility, GradedMarginsAndNonFiniteValues) {
  EXPECT_TRUE(IsFeasible({1.0, V2(0.0, -3.0)}));
  EXPECT_FALSE(IsFeasible({1.0, V2(1e-15, -3.0)}));
  EXPECT_TRUE(IsFeasible({1.0, V2(1e-15, -3.0)}, 1e-12));
  EXPECT_FALSE(IsFeasible({std::nan(""), V2(-1.0, -1.0)}));
  EXPECT_FALSE(IsFeasible({1.0, V2(std::numeric_limits<double>::infinity(), -1.0)}));
  EXPECT_DOUBLE_EQ(TotalViolation({1.0, V2(0.5, 2.0)}), 2.5);
  EXPECT_DOUBLE_EQ(TotalViolation({1.0, V2(-0.5, -2.0)}), 0.0);
  EXPECT_TRUE(std::isinf(TotalViolation({1.0, V2(std::nan(""), 0.0)})));
}

TEST(Improvement, IsEquation18) {
  EXPECT_DOUBLE_EQ(RelativeImprovement(121.32, 188.55), 1.0 - 121.32 / 188.55);
  EXPECT_NEAR(RelativeImprovement(121.32, 188.55), 0.3565, 1e-4);  // paper, r1 / COBYLA
  Result r;
  r.evaluations = 10;
  r.initial_feasible = false;
  r.feasible = true;
  EXPECT_FALSE(ImprovementOf(r));  // infeasible start: undefined
  r.initial_feasible = true;
  r.f_initial = 200.0;
  r.best_f = 100.0;
  ASSERT_TRUE(ImprovementOf(r));
  EXPECT_DOUBLE_EQ(*ImprovementOf(r), 0.5);
}

// Known optima and documented start points of every test problem.
TEST(TestProblems, OptimaAndStartPointsAreWhatTheyClaim) {
  for (const auto& name : TestProblemNames()) {
    auto p = MakeTestProblem(name);
    const Evaluation opt = p->Evaluate(p->x_opt());
    EXPECT_NEAR(opt.f, p->f_opt(), 2e-5 * std::max(1.0, std::abs(p->f_opt()))) << name;
    // Optima sit on active constraints; published digits leave tiny violations.
    const double scale = std::max(1.0, opt.g.size() ? opt.g.cwiseAbs().maxCoeff() : 0.0);
    for (Eigen::Index j = 0; j < opt.g.size(); ++j) EXPECT_LE(opt.g[j], 1e-3 * scale) << name;
    EXPECT_TRUE(IsFeasible(p->Evaluate(p->x_feasible()))) << name;
    if (p->x_infeasible().size() > 0) {
      EXPECT_FALSE(IsFeasible(p->Evaluate(p->x_infeasible()))) << name;
      EXPECT_TRUE((p->x_infeasible().array() >= p->lower().array()).all()) << name;
      EXPECT_TRUE((p->x_infeasible().array() <= p->upper().array()).all()) << name;
    }
    EXPECT_EQ(ValidateRun(*p, p->x_feasible(), Options()), "") << name;
  }
  EXPECT_THROW(MakeTestProblem("g99"), Error);
}

TEST(ValidateRun, NamesWhatIsWrong) {
  auto p = MakeTestProblem("g06");
  Options o;
  EXPECT_THAT(ValidateRun(*p, V2(1.0, 5.0), o), HasSubstr("outside the bounds"));
  EXPECT_THAT(ValidateRun(*p, Vec::Zero(3), o), HasSubstr("3 values"));
  o.budget = 0;
  EXPECT_THAT(ValidateRun(*p, p->x_feasible(), o), HasSubstr("budget"));
  TestProblem unbounded(
      "u", V2(0, 0), V2(1, std::numeric_limits<double>::infinity()), {},
      [](const Vec& x) {
        return Evaluation{x.sum(), Vec()};
      },
      0, V2(0, 0), V2(0, 0), Vec());
  EXPECT_THAT(ValidateRun(unbounded, V2(0, 0), Options()), HasSubstr("must be finite"));
  for (const auto& algo : AlgorithmNames()) {
    const Result r = MakeOptimizer(algo)->Minimize(unbounded, V2(0, 0), Options());
    EXPECT_EQ(r.status, Status::kInvalidProblem) << algo;
    EXPECT_EQ(r.evaluations, 0) << algo;
  }
  EXPECT_THROW(MakeOptimizer("nope"), Error);
}

TEST(History, TracksBestFeasibleAndRoundTripsAsCsv) {
  auto p = MakeTestProblem("g06");
  RunSpec spec;
  spec.algorithm = "cobyla";
  spec.x0 = p->x_infeasible();
  spec.options.budget = 60;
  const RunRecord run = RunOptimizer(*p, spec);
  const History& h = run.history;
  ASSERT_EQ(h.size(), run.result.evaluations);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& e : h.entries) {
    if (e.feasible) best = std::min(best, e.f);
    EXPECT_EQ(e.any_feasible, std::isfinite(best));
    if (e.any_feasible) {
      EXPECT_EQ(e.best_feasible_f, best);
    }
  }
  const auto path = std::filesystem::temp_directory_path() / "wbmo_optim_history.csv";
  WriteCsv(path, h.ToTable());
  const Table t = ReadCsv(path);
  EXPECT_EQ(t.data.rows(), h.size());
  EXPECT_EQ(t.Column("x_x1")[7], h.entries[7].x[1]);
  EXPECT_EQ(t.Column("g_g2")[3], h.entries[3].g[1]);
  EXPECT_EQ(t.Column("feasible")[0], 0.0);
}

TEST(History, FirstIndexWithinRelativeTolerance) {
  History h;
  for (int i = 0; i < 4; ++i) {
    HistoryEntry e;
    e.index = i;
    e.any_feasible = i > 0;
    e.best_feasible_f = 10.0 - 4.0 * i;  // 6, 2, -2
    h.entries.push_back(e);
  }
  EXPECT_EQ(h.FirstIndexWithin(2.0, 1e-4), 2);
  EXPECT_EQ(h.FirstIndexWithin(-2.0002, 1e-4), 3);
  EXPECT_EQ(h.FirstIndexWithin(-2.01, 1e-4), -1);
}

TEST(RunFiles, ResultJsonAndHistoryCsv) {
  auto p = MakeTestProblem("g06");
  RunSpec spec;
  spec.algorithm = "ccmaes";
  spec.x0 = p->x_feasible();
  spec.set = "feasible_start";
  spec.options.budget = 300;
  spec.options.seed = 9;
  const RunRecord run = RunOptimizer(*p, spec);
  const auto dir = std::filesystem::temp_directory_path() / "wbmo_optim_run";
  std::filesystem::remove_all(dir);
  WriteRunFiles(dir, *p, spec, run);
  std::ifstream in(dir / "result.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["problem"], "g06");
  EXPECT_EQ(j["set"], "feasible_start");
  EXPECT_EQ(j["algorithm"], "ccmaes");
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["status"], "budget_exhausted");
  EXPECT_EQ(j["evaluations"], 300);
  EXPECT_EQ(j["infeasible_evaluations"], run.result.infeasible_evaluations);
  EXPECT_DOUBLE_EQ(j["F_initial"].get<double>(), run.result.f_initial);
  EXPECT_DOUBLE_EQ(j["F_star"].get<double>(), run.result.best_f);
  EXPECT_DOUBLE_EQ(j["I"].get<double>(), 1.0 - run.result.best_f / run.result.f_initial);
  EXPECT_TRUE(j["feasible_end"].get<bool>());
  EXPECT_DOUBLE_EQ(j["best_weights"]["x0"].get<double>(), run.result.best_x[0]);
  const Table t = ReadCsv(dir / "history.csv");
  EXPECT_EQ(t.data.rows(), 300);
  EXPECT_EQ(t.Meta("algorithm"), "ccmaes");
  EXPECT_EQ(t.Meta("seed"), "9");
}

TEST(Summary, MedianAndSuccesses) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4, 1, 2, 3}), 2.5);
  std::vector<RunRecord> runs;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto p = MakeTestProblem("tr2");
    RunSpec spec;
    spec.algorithm = "ccmaes";
    spec.x0 = p->x_feasible();
    spec.options.budget = seed == 3 ? 5 : 2000;  // the third run cannot get there
    spec.options.seed = seed;
    runs.push_back(RunOptimizer(*p, spec));
  }
  const RunsSummary s = SummarizeRuns(runs, 2.0, 1e-4);
  EXPECT_EQ(s.runs, 3);
  EXPECT_EQ(s.successes, 2);
  ASSERT_TRUE(s.median_evaluations);
  EXPECT_EQ(*s.median_evaluations, Median({runs[0].history.FirstIndexWithin(2.0, 1e-4) + 1.0,
                                           runs[1].history.FirstIndexWithin(2.0, 1e-4) + 1.0}));
}

// One Problem and one Optimizer per thread give the sequential results.
TEST(Threads, OneProblemPerThreadMatchesSequentialRuns) {
  const std::vector<std::string> algos = {"ccmaes", "cobyla", "isres", "ccmaes"};
  auto run = [](const std::string& algo, std::uint64_t seed) {
    auto p = MakeTestProblem("g09");
    RunSpec spec;
    spec.algorithm = algo;
    spec.x0 = p->x_feasible();
    spec.options.budget = 500;
    spec.options.seed = seed;
    return RunOptimizer(*p, spec).history;
  };
  std::vector<History> sequential, parallel(algos.size());
  for (std::size_t i = 0; i < algos.size(); ++i) sequential.push_back(run(algos[i], i + 1));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < algos.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = run(algos[i], i + 1); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < algos.size(); ++i) {
    ASSERT_EQ(parallel[i].size(), sequential[i].size()) << algos[i];
    for (int k = 0; k < parallel[i].size(); ++k)
      ASSERT_EQ(parallel[i].entries[k].x, sequential[i].entries[k].x) << algos[i] << " " << k;
  }
}

}  // namespace
}  // namespace wbmo::optim
