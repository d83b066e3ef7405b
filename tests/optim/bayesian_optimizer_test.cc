#include "wbmo/optim/bayesian_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::optim {
namespace {

using ::testing::HasSubstr;

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double NormalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

TEST(Acquisition, LogExpectedImprovementMatchesClosedFormAndIsContinuousInTheTail) {
  for (double z : {-5.0, -1.0, 0.0, 0.7, 3.0}) {
    const double sd = 0.7, best = 1.0, mean = best - z * sd;
    const double ei = sd * (z * NormalCdf(z) + NormalPdf(z));
    EXPECT_NEAR(LogExpectedImprovement(mean, sd, best, nullptr, nullptr), std::log(ei), 1e-10);
  }
  // Both sides of the switch to the asymptotic series at z = -20 agree.
  const double left = LogExpectedImprovement(20.0 + 1e-9, 1.0, 0.0, nullptr, nullptr);
  const double right = LogExpectedImprovement(20.0 - 1e-9, 1.0, 0.0, nullptr, nullptr);
  EXPECT_NEAR(left, right, 1e-8 * std::abs(left));
  EXPECT_TRUE(std::isfinite(LogExpectedImprovement(1e3, 1.0, 0.0, nullptr, nullptr)));
  // (the slope there is about 20: 2e-9 * 20 = 4e-8 of the difference is the function's own)
  EXPECT_NEAR(LogNormalCdf(-20.0 - 1e-9, nullptr), LogNormalCdf(-20.0 + 1e-9, nullptr), 5e-8);
  EXPECT_NEAR(LogNormalCdf(-3.0, nullptr), std::log(NormalCdf(-3.0)), 1e-12);
}

TEST(Acquisition, LogDerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double mean : {-2.0, 0.3, 4.0, 30.0}) {
    const double sd = 0.9, best = 0.5;
    double dm = 0.0, ds = 0.0;
    LogExpectedImprovement(mean, sd, best, &dm, &ds);
    const auto v = [&](double m, double s) {
      return LogExpectedImprovement(m, s, best, nullptr, nullptr);
    };
    EXPECT_NEAR(dm, (v(mean + h, sd) - v(mean - h, sd)) / (2 * h),
                1e-5 * std::max(1.0, std::abs(dm)));
    EXPECT_NEAR(ds, (v(mean, sd + h) - v(mean, sd - h)) / (2 * h),
                1e-5 * std::max(1.0, std::abs(ds)));
  }
  for (double z : {-30.0, -2.0, 1.0}) {
    double dz = 0.0;
    LogNormalCdf(z, &dz);
    EXPECT_NEAR(dz, (LogNormalCdf(z + h, nullptr) - LogNormalCdf(z - h, nullptr)) / (2 * h),
                1e-5 * std::max(1.0, std::abs(dz)));
  }
}

// A fitted 1-D surrogate of f(u) = (u - 0.3)^2 with the constraint g(u) = 0.6 - u <= 0:
// gradient of the log acquisition by finite differences, and its maximizer lies in the feasible
// part, near the constrained optimum u = 0.6 (EI is largest at the constraint boundary).
TEST(Acquisition, OneDimensionalMaximizerNearConstrainedOptimum) {
  const int n = 9;
  Mat U(1, n);
  Vec f(n);
  Mat G(n, 1);
  for (int a = 0; a < n; ++a) {
    const double u = (a + 0.5) / n;
    U(0, a) = u;
    f[a] = (u - 0.3) * (u - 0.3);
    G(a, 0) = 0.6 - u;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < n; ++a)
    if (G(a, 0) <= 0.0) best = std::min(best, f[a]);
  ConstrainedSurrogate s(1, 1);
  Rng rng(3);
  s.Fit(U, f, G, best, true, &rng);
  const Vec lo = Vec::Zero(1), hi = Vec::Ones(1);
  const Vec u = MaximizeAcquisition(s, lo, hi, Vec::Constant(1, 0.6), &rng);
  // The best feasible sample is at 0.611; the acquisition's maximum lies between the constraint
  // boundary and it.
  EXPECT_GT(u[0], 0.58);
  EXPECT_LT(u[0], 0.64);
  for (double x : {0.2, 0.45, 0.62, 0.9}) {
    Vec grad;
    const Vec p = Vec::Constant(1, x);
    s.LogAcquisition(p, &grad);
    const double h = 1e-6;
    const double fd =
        (s.LogAcquisition(p.array() + h, nullptr) - s.LogAcquisition(p.array() - h, nullptr)) /
        (2 * h);
    // Steep where the constraint model is certain (|grad| ~ 1e6 at 0.45): relative 1e-3.
    EXPECT_NEAR(grad[0], fd, 1e-3 * std::max(1.0, std::abs(fd))) << x;
  }
}

TEST(LatinHypercube, OnePointPerStratumInsideTheBox) {
  Rng rng(2);
  const Vec lo = Vec::Constant(3, -1.0), hi = Vec::Constant(3, 3.0);
  const Mat P = LatinHypercube(lo, hi, 8, &rng);
  for (int i = 0; i < 3; ++i) {
    std::vector<int> count(8, 0);
    for (int k = 0; k < 8; ++k) {
      ASSERT_GE(P(i, k), -1.0);
      ASSERT_LT(P(i, k), 3.0);
      ++count[static_cast<std::size_t>((P(i, k) + 1.0) / 0.5)];
    }
    for (int c : count) EXPECT_EQ(c, 1);
  }
}

Result RunBo(const std::string& problem, int budget, std::uint64_t seed, History* h = nullptr,
             bool infeasible_start = false) {
  auto p = MakeTestProblem(problem);
  BayesianOptimizer bo;
  Options o;
  o.budget = budget;
  o.seed = seed;
  return bo.Minimize(*p, infeasible_start ? p->x_infeasible() : p->x_feasible(), o, h);
}

TEST(BayesianOptimizer, BudgetStartPointAndLedger) {
  auto p = MakeTestProblem("g06");
  BayesianOptimizer bo;
  EXPECT_EQ(bo.name(), "bo");
  Options o;
  o.budget = 25;
  History h;
  const Result r = bo.Minimize(*p, p->x_feasible(), o, &h);
  EXPECT_EQ(r.status, Status::kBudgetExhausted);
  EXPECT_EQ(r.evaluations, 25);
  EXPECT_EQ(p->evaluations(), 25);
  ASSERT_EQ(h.size(), 25);
  EXPECT_EQ(h.entries[0].x, p->x_feasible());
  EXPECT_EQ(r.x_initial, p->x_feasible());
  for (const auto& e : h.entries) {
    EXPECT_TRUE((e.x.array() >= p->lower().array()).all());
    EXPECT_TRUE((e.x.array() <= p->upper().array()).all());
  }
  EXPECT_GT(bo.model_iterations(), 0);
  // A budget of one evaluates x0 only.
  o.budget = 1;
  const Result one = bo.Minimize(*p, p->x_feasible(), o, &h);
  EXPECT_EQ(one.evaluations, 1);
  EXPECT_EQ(h.size(), 1);
}

TEST(BayesianOptimizer, RejectsInvalidProblemsAndStopsOnStopValue) {
  auto p = MakeTestProblem("g06");
  BayesianOptimizer bo;
  Options o;
  const Result bad = bo.Minimize(*p, Vec::Zero(3), o);
  EXPECT_EQ(bad.status, Status::kInvalidProblem);
  EXPECT_EQ(bad.evaluations, 0);
  EXPECT_THAT(bad.reason, HasSubstr("3 values"));
  EXPECT_EQ(p->evaluations(), 0);
  o.budget = 200;
  o.stop_value = 1e9;  // x0 already reaches it
  const Result stop = bo.Minimize(*p, p->x_feasible(), o);
  EXPECT_EQ(stop.status, Status::kConverged);
  EXPECT_EQ(stop.evaluations, 1);
  EXPECT_THAT(stop.reason, HasSubstr("stop value"));
}

// A throwing problem ends the run with kFailed, not an exception.
TEST(BayesianOptimizer, ProblemErrorsBecomeFailedStatus) {
  int calls = 0;
  TestProblem p(
      "throws", Vec::Zero(2), Vec::Ones(2), {"c"},
      [&calls](const Vec& x) {
        if (++calls > 6) throw std::runtime_error("roll-out crashed");
        return Evaluation{x.squaredNorm(), Vec::Constant(1, -1.0)};
      },
      0.0, Vec::Zero(2), Vec::Constant(2, 0.5), Vec());
  BayesianOptimizer bo;
  Options o;
  o.budget = 30;
  const Result r = bo.Minimize(p, Vec::Constant(2, 0.5), o);
  EXPECT_EQ(r.status, Status::kFailed);
  EXPECT_THAT(r.reason, HasSubstr("roll-out crashed"));
  EXPECT_EQ(r.evaluations, 6);
}

// Non-finite f and g (unsafe evaluations) enter the models as bad, infeasible values; the run
// continues and still finds the feasible optimum region.
TEST(BayesianOptimizer, SurvivesNonFiniteEvaluations) {
  TestProblem p(
      "holes", Vec::Zero(2), Vec::Ones(2), {"c"},
      [](const Vec& x) {
        if (x[0] > 0.8)
          return Evaluation{std::numeric_limits<double>::quiet_NaN(),
                            Vec::Constant(1, std::numeric_limits<double>::infinity())};
        return Evaluation{(x - Vec::Constant(2, 0.7)).squaredNorm(), Vec::Constant(1, x[1] - 0.6)};
      },
      0.01, Vec::Constant(2, 0.6) + Vec::Unit(2, 0) * 0.1, Vec::Constant(2, 0.3), Vec());
  BayesianOptimizer bo;
  Options o;
  o.budget = 40;
  const Result r = bo.Minimize(p, Vec::Constant(2, 0.3), o);
  EXPECT_EQ(r.status, Status::kBudgetExhausted);
  ASSERT_TRUE(r.feasible);
  EXPECT_LT(r.best_f, 0.01 + 1e-3);  // f* = 0.01 at (0.7, 0.6)
}

TEST(BayesianOptimizer, DeterministicPerSeed) {
  History a, b, c;
  RunBo("g09", 40, 4, &a);
  RunBo("g09", 40, 4, &b);
  RunBo("g09", 40, 5, &c);
  ASSERT_EQ(a.size(), 40);
  ASSERT_EQ(b.size(), 40);
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.entries[i].x, b.entries[i].x) << i;
    EXPECT_EQ(a.entries[i].f, b.entries[i].f) << i;
  }
  EXPECT_NE(a.entries[5].x, c.entries[5].x);
}

TEST(BayesianOptimizer, RegisteredByName) {
  EXPECT_EQ(MakeOptimizer("bo")->name(), "bo");
  const auto names = AlgorithmNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "bo"), names.end());
}

// Known problems. sphere (n = 10, f* = 1 on the constraint x_1 >= 1; the start (5, ..., 5),
// f = 250, is 15.5 away from x* in a box of range 20): within 5% of f* in K = 100.
TEST(BayesianOptimizer, SphereNearOptimumWithinSmallBudget) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Result r = RunBo("sphere", 100, seed);
    ASSERT_TRUE(r.feasible) << seed;
    EXPECT_LT(r.best_f, 1.05) << seed;
  }
}

// g06 (n = 2, f* = -6961.81, a thin feasible crescent): a feasible point within 1% of f*.
TEST(BayesianOptimizer, G06FeasibleNearOptimum) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto p = MakeTestProblem("g06");
    const Result r = RunBo("g06", 60, seed);
    ASSERT_TRUE(r.feasible) << seed;
    EXPECT_LT(std::abs(r.best_f - p->f_opt()), 0.01 * std::abs(p->f_opt())) << seed;
  }
}

// From g06's infeasible start, the probability of feasibility leads to the feasible set.
TEST(BayesianOptimizer, G06FindsFeasiblePointFromInfeasibleStart) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    History h;
    const Result r = RunBo("g06", 60, seed, &h, true);
    EXPECT_FALSE(r.initial_feasible);
    ASSERT_TRUE(r.feasible) << seed;
    EXPECT_EQ(r.status, Status::kBudgetExhausted);
  }
}

// g07, g09, g10 at K = 200. Measured relative gaps (F* - f*) / |f*| on seeds 1-3: g07 0.67%,
// 1.23%, 0.86%; g09 0.09%, 0.29%, 0.03%; g10 0.32%, 0.04%, 0.10%. Thresholds about 2.5x the
// worst seed: a regression of the model or the search fails them.
// Under the sanitizers the GP algebra runs ~80x slower (9 runs of K = 200 took 8 min): there
// the same code paths run once per problem at K = 40 and only feasibility is checked; the
// thresholds are the release build's business.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

TEST(BayesianOptimizer, HarderKnownProblemsAtTwoHundredEvaluations) {
  struct Case {
    const char* name;
    double max_relative_gap;
  };
  for (const Case c : {Case{"g07", 0.03}, Case{"g09", 0.0075}, Case{"g10", 0.008}}) {
    auto p = MakeTestProblem(c.name);
    for (std::uint64_t seed = 1; seed <= (kSanitized ? 1u : 3u); ++seed) {
      const Result r = RunBo(c.name, kSanitized ? 40 : 200, seed);
      ASSERT_TRUE(r.feasible) << c.name << " seed " << seed;
      EXPECT_EQ(r.evaluations, kSanitized ? 40 : 200) << c.name;
      if (kSanitized) continue;
      EXPECT_LT((r.best_f - p->f_opt()) / std::abs(p->f_opt()), c.max_relative_gap)
          << c.name << " seed " << seed << " F* " << r.best_f;
    }
  }
}

}  // namespace
}  // namespace wbmo::optim
