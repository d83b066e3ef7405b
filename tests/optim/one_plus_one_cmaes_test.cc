#include "wbmo/optim/one_plus_one_cmaes.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::optim {
namespace {

using ::testing::HasSubstr;

TEST(CmaesConstants, UseFloatingPointDivision) {
  const auto k = CmaesConstants::ForDimension(3);
  EXPECT_DOUBLE_EQ(k.d, 2.5);  // 1 + 3/2, not 1 + 1
  EXPECT_DOUBLE_EQ(k.c, 0.4);
  EXPECT_DOUBLE_EQ(k.c_p, 1.0 / 12.0);
  EXPECT_DOUBLE_EQ(k.p_target, 2.0 / 11.0);
  EXPECT_DOUBLE_EQ(k.c_cov_plus, 2.0 / 15.0);
  EXPECT_DOUBLE_EQ(k.c_cov_minus, 0.4 / (std::pow(3.0, 1.6) + 1.0));
  EXPECT_DOUBLE_EQ(k.c_c, 0.2);
  EXPECT_DOUBLE_EQ(k.beta, 0.02);
}

// A feasible offspring better than its parent: C' = (1 - c+) C + c+ s s^T (the Cholesky
// form of the rank-one update), x moves, P_succ rises.
TEST(OnePlusOneCmaes, SuccessUpdateIsRankOneCovarianceUpdate) {
  const int n = 4;
  OnePlusOneCmaes es(Vec::Constant(n, -1.0), Vec::Constant(n, 1.0), 0, 0.1, 7);
  es.Start(Vec::Zero(n), 10.0);
  const Mat C0 = es.A() * es.A().transpose();
  const auto y = es.Ask();
  ASSERT_TRUE(y);
  const double p0 = es.p_succ();
  EXPECT_EQ(es.Tell({1.0, Vec()}), OnePlusOneCmaes::Outcome::kAccepted);
  const auto& k = es.constants();
  // s = sqrt(c (2 - c)) A z with A z = (y - x) / sigma in normalized units (range 2).
  const Vec Az = (*y / 2.0) / 0.1;
  const Vec s = std::sqrt(k.c * (2.0 - k.c)) * Az;
  const Mat expected = (1.0 - k.c_cov_plus) * C0 + k.c_cov_plus * s * s.transpose();
  EXPECT_LT((es.A() * es.A().transpose() - expected).norm(), 1e-12);
  EXPECT_LT((es.parent() - *y).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(es.p_succ(), (1.0 - k.c_p) * p0 + k.c_p);
  EXPECT_DOUBLE_EQ(es.parent_f(), 1.0);
}

// Drives a run to five recorded parents, then returns the state before a failure.
OnePlusOneCmaes FiveSuccesses(int n) {
  OnePlusOneCmaes es(Vec::Constant(n, -100.0), Vec::Constant(n, 100.0), 0, 0.01, 3);
  es.Start(Vec::Zero(n), 100.0);
  for (int i = 1; i <= 4; ++i) {  // parents with f = 100, 99, 98, 97, 96
    EXPECT_TRUE(es.Ask());
    EXPECT_EQ(es.Tell({100.0 - i, Vec()}), OnePlusOneCmaes::Outcome::kAccepted);
  }
  return es;
}

// The active update fires only for offspring WORSE than the fifth-order ancestor (f = 100
// here), and then C' = (1 + c-) C - c- (Az)(Az)^T. A failure between parent (96) and ancestor
// leaves A alone.
TEST(OnePlusOneCmaes, ActiveUpdateOnlyWhenWorseThanFifthOrderAncestor) {
  const int n = 3;
  {
    OnePlusOneCmaes es = FiveSuccesses(n);
    const Mat A0 = es.A();
    ASSERT_TRUE(es.Ask());
    EXPECT_EQ(es.Tell({98.0, Vec()}), OnePlusOneCmaes::Outcome::kRejected);
    EXPECT_EQ(es.A(), A0);
  }
  {
    OnePlusOneCmaes es = FiveSuccesses(n);
    const Mat C0 = es.A() * es.A().transpose();
    const Vec x = es.parent();
    const double sigma = es.sigma();
    const auto y = es.Ask();
    ASSERT_TRUE(y);
    EXPECT_EQ(es.Tell({100.5, Vec()}), OnePlusOneCmaes::Outcome::kRejected);
    const Vec Az = ((*y - x) / 200.0) / sigma;
    const double cm = es.constants().c_cov_minus;
    const Mat expected = (1.0 + cm) * C0 - cm * Az * Az.transpose();
    // Valid when 1 - c- |z|^2 / (1 + c-) > 0, true for n = 3 draws of moderate length.
    EXPECT_LT((es.A() * es.A().transpose() - expected).norm(), 1e-9 * C0.norm());
    EXPECT_NE(es.parent_f(), 100.5);
  }
}

// Infeasible offspring change only A and the violated constraint's vector: the parent, sigma
// and P_succ stay. Repeated violations of x1 <= 0 shrink the variance along e1.
TEST(OnePlusOneCmaes, InfeasibleOffspringOnlyShrinkAAlongConstraint) {
  const int n = 2;
  OnePlusOneCmaes es(Vec::Constant(n, -10.0), Vec::Constant(n, 10.0), 2, 0.1, 11);
  es.Start(Vec::Zero(n), 0.0);
  int infeasible = 0;
  for (int i = 0; i < 400; ++i) {
    const double sigma = es.sigma();
    const double p = es.p_succ();
    const auto y = es.Ask();
    ASSERT_TRUE(y);
    const Vec g = Vec::Unit(2, 0) * (*y)[0] - Vec::Unit(2, 1);  // g0 = x1, g1 = -1
    if ((*y)[0] > 0.0) {
      ++infeasible;
      EXPECT_EQ(es.Tell({0.0, g}), OnePlusOneCmaes::Outcome::kInfeasible);
      EXPECT_EQ(es.sigma(), sigma);
      EXPECT_EQ(es.p_succ(), p);
    } else {
      EXPECT_EQ(es.Tell({1.0, g}), OnePlusOneCmaes::Outcome::kRejected);  // worse than f = 0
    }
    ASSERT_EQ(es.parent(), Vec::Zero(n));
  }
  EXPECT_GT(infeasible, 50);
  EXPECT_EQ(es.constraint_vectors().col(2 * n + 1).norm(), 0.0);
  EXPECT_GT(es.constraint_vectors()(0, 2 * n), 0.0);
  const Mat C = es.A() * es.A().transpose();  // was I
  EXPECT_LT(C(0, 0), 0.5 * C(1, 1));
}

TEST(OnePlusOneCmaes, BoundViolationsAreRejectedWithoutEvaluation) {
  auto p = MakeTestProblem("quadratic");  // optimum on two bounds
  OnePlusOneCmaesOptimizer opt;
  Options o;
  o.budget = 800;
  o.seed = 5;
  History h;
  const Result r = opt.Minimize(*p, p->x_feasible(), o, &h);
  EXPECT_GT(r.bound_rejections, 0);
  EXPECT_EQ(r.evaluations, p->evaluations());
  EXPECT_EQ(h.size(), r.evaluations);
  for (const auto& e : h.entries) {
    EXPECT_TRUE((e.x.array() >= p->lower().array()).all());
    EXPECT_TRUE((e.x.array() <= p->upper().array()).all());
  }
  EXPECT_NEAR(r.best_f, p->f_opt(), 1e-4);
}

// Every parent the strategy adopts is feasible, on problems with tight feasible sets.
TEST(OnePlusOneCmaes, NeverAcceptsAnInfeasiblePoint) {
  for (const std::string name : {"g06", "g10", "tr2"}) {
    auto p = MakeTestProblem(name);
    OnePlusOneCmaes es(p->lower(), p->upper(), p->num_constraints(), 0.1, 21);
    es.Start(p->x_feasible(), p->Evaluate(p->x_feasible()).f);
    int infeasible = 0;
    for (int i = 0; i < 3000; ++i) {
      const auto y = es.Ask();
      ASSERT_TRUE(y);
      const Evaluation e = p->Evaluate(*y);
      if (!IsFeasible(e)) ++infeasible;
      es.Tell(e);
      ASSERT_TRUE(IsFeasible(p->Evaluate(es.parent()))) << name << " iteration " << i;
    }
    EXPECT_GT(infeasible, 100) << name;  // the test did offer infeasible offspring
  }
}

TEST(OnePlusOneCmaesOptimizer, RefusesInfeasibleStart) {
  auto p = MakeTestProblem("g06");
  OnePlusOneCmaesOptimizer opt;
  Options o;
  o.budget = 100;
  History h;
  const Result r = opt.Minimize(*p, p->x_infeasible(), o, &h);
  EXPECT_EQ(r.status, Status::kInfeasibleStart);
  EXPECT_THAT(r.reason, HasSubstr("infeasible"));
  EXPECT_THAT(r.reason, HasSubstr("g2"));
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(h.size(), 1);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.initial_feasible);
}

TEST(OnePlusOneCmaesOptimizer, ReproduciblePerSeed) {
  auto run = [](std::uint64_t seed) {
    auto p = MakeTestProblem("g09");
    OnePlusOneCmaesOptimizer opt;
    Options o;
    o.budget = 400;
    o.seed = seed;
    History h;
    opt.Minimize(*p, p->x_feasible(), o, &h);
    return h;
  };
  const History a = run(4), b = run(4), c = run(5);
  ASSERT_EQ(a.size(), 400);
  ASSERT_EQ(b.size(), 400);
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.entries[i].x, b.entries[i].x);
    EXPECT_EQ(a.entries[i].f, b.entries[i].f);
  }
  EXPECT_NE(a.entries[5].x, c.entries[5].x);
}

// Counts which of the two evaluations an optimizer asks for (g06 underneath).
class CountingProblem : public Problem {
 public:
  CountingProblem() : p_(MakeTestProblem("g06")) {}
  std::string name() const override { return "counting"; }
  Vec lower() const override { return p_->lower(); }
  Vec upper() const override { return p_->upper(); }
  std::vector<std::string> constraint_names() const override { return p_->constraint_names(); }
  Evaluation Evaluate(const Vec& x) override {
    ++graded;
    return p_->Evaluate(x);
  }
  Evaluation EvaluateVerdict(const Vec& x) override {
    ++verdicts;
    return p_->Evaluate(x);
  }
  const TestProblem& problem() const { return *p_; }
  int graded = 0, verdicts = 0;

 private:
  std::unique_ptr<TestProblem> p_;
};

// The CMA-ES needs F_initial like every algorithm (x0 graded) and only the verdict of its
// offspring; with early_stop off, or for COBYLA, every evaluation is graded.
TEST(OnePlusOneCmaesOptimizer, AsksOnlyForTheVerdictOfItsOffspring) {
  for (const bool early_stop : {true, false}) {
    CountingProblem p;
    Options o;
    o.budget = 50;
    o.early_stop = early_stop;
    const Result r = OnePlusOneCmaesOptimizer().Minimize(p, p.problem().x_feasible(), o);
    EXPECT_EQ(r.evaluations, 50);
    EXPECT_EQ(p.graded, early_stop ? 1 : 50) << early_stop;
    EXPECT_EQ(p.verdicts, early_stop ? 49 : 0) << early_stop;
  }
  CountingProblem p;
  Options o;
  o.budget = 30;
  const Result r = MakeOptimizer("cobyla")->Minimize(p, p.problem().x_feasible(), o);
  EXPECT_EQ(p.verdicts, 0);
  EXPECT_EQ(p.graded, r.evaluations);
  EXPECT_GT(r.evaluations, 1);
}

TEST(OnePlusOneCmaesOptimizer, StopsWhenSigmaBelowTolerance) {
  auto p = MakeTestProblem("quadratic");
  OnePlusOneCmaesOptimizer opt;
  Options o;
  o.budget = 100000;
  o.sigma_tolerance = 1e-6;
  const Result r = opt.Minimize(*p, p->x_feasible(), o);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_THAT(r.reason, HasSubstr("sigma"));
  EXPECT_LT(r.evaluations, 100000);
  EXPECT_NEAR(r.best_f, 1.0, 1e-6);
}

struct Case {
  const char* problem;
  int budget;
};

// Arnold & Hansen's problems: >= 90% of 30 seeds reach f* within 1e-4 (relative); every final
// point is feasible when evaluated again.
class CmaesKnownProblems : public ::testing::TestWithParam<Case> {};

TEST_P(CmaesKnownProblems, ReachOptimumInNinetyPercentOfSeeds) {
  const Case c = GetParam();
  std::vector<RunRecord> runs;
  double f_opt = 0.0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    auto p = MakeTestProblem(c.problem);
    f_opt = p->f_opt();
    RunSpec spec;
    spec.algorithm = "ccmaes";
    spec.x0 = p->x_feasible();
    spec.options.budget = c.budget;
    spec.options.seed = seed;
    // Stop once successful (saves time; the evaluations up to there are unchanged).
    spec.options.stop_value = f_opt + 1e-4 * std::abs(f_opt);
    runs.push_back(RunOptimizer(*p, spec));
    const Result& r = runs.back().result;
    ASSERT_TRUE(r.feasible) << c.problem << " seed " << seed;
    EXPECT_TRUE(IsFeasible(p->Evaluate(r.best_x))) << c.problem << " seed " << seed;
    EXPECT_LE(r.evaluations, c.budget);
  }
  const RunsSummary s = SummarizeRuns(runs, f_opt, 1e-4);
  EXPECT_GE(s.successes, 27) << c.problem;
  ASSERT_TRUE(s.median_evaluations);
  RecordProperty("median_evaluations", std::to_string(*s.median_evaluations));
}

INSTANTIATE_TEST_SUITE_P(ArnoldHansen, CmaesKnownProblems,
                         ::testing::Values(Case{"g06", 2000}, Case{"g07", 10000}, Case{"g09", 4000},
                                           Case{"g10", 25000}, Case{"sphere", 4000}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.problem);
                         });

}  // namespace
}  // namespace wbmo::optim
