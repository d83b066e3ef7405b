// Optimizer overhead per evaluation (everything but the Problem itself), to compare with the
// ~0.1 s of one lift-box roll-out: a run of K evaluations on g10 (n = 8, m = 6) and on the
// paper-sized 10-D problem, per algorithm; items = evaluations. The Bayesian optimizer's model
// work at the lift-box size (n = 100 points, d = 10, m = 9 constraints): hyperparameter fit,
// acquisition maximization and one iteration, each on one core.
#include <benchmark/benchmark.h>

#include <cmath>

#include "wbmo/common/rng.h"
#include "wbmo/optim/bayesian_optimizer.h"
#include "wbmo/optim/one_plus_one_cmaes.h"
#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::optim {
namespace {

void BM_OptimizerRun(benchmark::State& state, const std::string& algorithm,
                     const std::string& problem) {
  const int budget = static_cast<int>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto p = MakeTestProblem(problem);
    RunSpec spec;
    spec.algorithm = algorithm;
    spec.x0 = p->x_feasible();
    spec.options.budget = budget;
    spec.options.seed = seed++;
    const RunRecord run = RunOptimizer(*p, spec);
    benchmark::DoNotOptimize(run.result.best_f);
    state.counters["evaluations"] = run.result.evaluations;
  }
  state.SetItemsProcessed(state.iterations() * budget);
}
BENCHMARK_CAPTURE(BM_OptimizerRun, ccmaes_g10, "ccmaes", "g10")->Arg(2000);
BENCHMARK_CAPTURE(BM_OptimizerRun, cobyla_g10, "cobyla", "g10")->Arg(2000);
BENCHMARK_CAPTURE(BM_OptimizerRun, ags_g10, "ags", "g10")->Arg(2000);
BENCHMARK_CAPTURE(BM_OptimizerRun, ccmaes_halfspace10d, "ccmaes", "halfspace10d")->Arg(2000);
BENCHMARK_CAPTURE(BM_OptimizerRun, ags_halfspace10d, "ags", "halfspace10d")->Arg(2000);
BENCHMARK_CAPTURE(BM_OptimizerRun, bo_g07, "bo", "g07")->Arg(100)->Unit(benchmark::kMillisecond);

// One ask/tell iteration of the (1+1)-CMA-ES in 10-D with 8 constraints (LU solves of A).
void BM_CmaesAskTell(benchmark::State& state) {
  auto p = MakeTestProblem("g07");
  OnePlusOneCmaes es(p->lower(), p->upper(), p->num_constraints(), 0.1, 1);
  es.Start(p->x_feasible(), p->Evaluate(p->x_feasible()).f);
  for (auto _ : state) {
    const auto y = es.Ask();
    benchmark::DoNotOptimize(es.Tell(p->Evaluate(*y)));
  }
}
BENCHMARK(BM_CmaesAskTell);

// Synthetic lift-box-sized data: n points in a trust region (0.5 +- 0.2 in u, d = 10), a smooth
// f and m = 9 smooth constraints crossing zero inside the region.
struct BoData {
  Mat U;
  Vec f;
  Mat G;
};
BoData MakeBoData(int n) {
  const int d = 10, m = 9;
  Rng rng(7);
  BoData b{Mat(d, n), Vec(n), Mat(n, m)};
  for (int a = 0; a < n; ++a) {
    for (int i = 0; i < d; ++i) b.U(i, a) = rng.Uniform(0.3, 0.7);
    const Vec u = b.U.col(a);
    b.f[a] = 100.0 + 50.0 * (u.array() - 0.45).square().sum() + 3.0 * std::sin(8.0 * u[0]);
    for (int j = 0; j < m; ++j)
      b.G(a, j) = (u[j] - 0.5) + 0.3 * (u[(j + 1) % d] - 0.5) * (u[(j + 3) % d] - 0.4) +
                  0.05 * std::sin(10.0 * u[(j + 5) % d]);
  }
  return b;
}

// The surrogate after the fit on the first n - 1 points (with restarts), ready for the warm fit
// of iteration n.
struct BoState {
  BoData data = MakeBoData(100);
  ConstrainedSurrogate fitted{10, 9};
  Rng rng{1};
  BoState() {
    const int n = 99;
    fitted.Fit(data.U.leftCols(n), data.f.head(n), data.G.topRows(n), data.f.head(n).minCoeff(),
               true, &rng);
  }
  double Best() const { return data.f.minCoeff(); }
};

void BM_Bo_Fit(benchmark::State& state) {
  const bool restart = state.range(0) != 0;
  BoState s;
  int evaluations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ConstrainedSurrogate model = s.fitted;
    state.ResumeTiming();
    evaluations = model.Fit(s.data.U, s.data.f, s.data.G, s.Best(), restart, &s.rng);
    benchmark::DoNotOptimize(evaluations);
  }
  state.counters["likelihood_evaluations"] = evaluations;
}
BENCHMARK(BM_Bo_Fit)->Arg(0)->Arg(1)->ArgName("restart")->Unit(benchmark::kMillisecond);

void BM_Bo_Acquisition(benchmark::State& state) {
  BoState s;
  ConstrainedSurrogate model = s.fitted;
  model.Fit(s.data.U, s.data.f, s.data.G, s.Best(), false, &s.rng);
  const Vec lo = Vec::Constant(10, 0.3), hi = Vec::Constant(10, 0.7);
  const Vec center = s.data.U.col(0);
  for (auto _ : state) benchmark::DoNotOptimize(MaximizeAcquisition(model, lo, hi, center, &s.rng));
}
BENCHMARK(BM_Bo_Acquisition)->Unit(benchmark::kMillisecond);

// One model iteration at n = 100 as the optimizer runs it between restarts: the warm fit and
// the acquisition maximization (restarts come when n doubles: BM_Bo_Fit/restart:1 once).
void BM_Bo_Iteration(benchmark::State& state) {
  BoState s;
  const Vec lo = Vec::Constant(10, 0.3), hi = Vec::Constant(10, 0.7);
  const Vec center = s.data.U.col(0);
  for (auto _ : state) {
    state.PauseTiming();
    ConstrainedSurrogate model = s.fitted;
    state.ResumeTiming();
    model.Fit(s.data.U, s.data.f, s.data.G, s.Best(), false, &s.rng);
    benchmark::DoNotOptimize(MaximizeAcquisition(model, lo, hi, center, &s.rng));
  }
}
BENCHMARK(BM_Bo_Iteration)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wbmo::optim
