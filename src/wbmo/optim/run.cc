#include "wbmo/optim/run.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/common/json.h"
#include "wbmo/optim/bayesian_optimizer.h"
#include "wbmo/optim/nlopt_optimizer.h"
#include "wbmo/optim/one_plus_one_cmaes.h"

namespace wbmo::optim {

std::vector<std::string> AlgorithmNames() {
  std::vector<std::string> out{"ccmaes", "bo"};
  for (const auto& n : NloptOptimizer::SupportedNames()) out.push_back(n);
  return out;
}

std::unique_ptr<Optimizer> MakeOptimizer(const std::string& name) {
  if (name == "ccmaes") return std::make_unique<OnePlusOneCmaesOptimizer>();
  if (name == "bo") return std::make_unique<BayesianOptimizer>();
  return std::make_unique<NloptOptimizer>(name);
}

RunRecord RunOptimizer(Problem& problem, const RunSpec& spec) {
  auto optimizer = MakeOptimizer(spec.algorithm);
  RunRecord run;
  run.result = optimizer->Minimize(problem, spec.x0, spec.options, &run.history);
  return run;
}

std::optional<double> ImprovementOf(const Result& r) {
  if (r.evaluations < 1 || !r.initial_feasible || !r.feasible || r.f_initial == 0.0)
    return std::nullopt;
  return RelativeImprovement(r.best_f, r.f_initial);
}

namespace {

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json ResultJson(const Problem& problem, const RunSpec& spec, const RunRecord& run) {
  const Result& r = run.result;
  // The constraint values at best_x, from the history.
  nlohmann::json margins = nlohmann::json::object();
  for (const auto& e : run.history.entries) {
    if (e.x.size() == r.best_x.size() && e.x == r.best_x) {
      margins = NamedValues(problem.constraint_names(), e.g);
      break;
    }
  }
  const bool feasible_start = r.evaluations > 0 && r.initial_feasible;
  const auto improvement = ImprovementOf(r);
  nlohmann::json j;
  j["problem"] = problem.name();
  j["set"] = spec.set;
  j["algorithm"] = spec.algorithm;
  j["seed"] = spec.options.seed;
  j["budget"] = spec.options.budget;
  j["F_initial"] = feasible_start ? Finite(r.f_initial) : nlohmann::json(nullptr);
  j["F_star"] = r.feasible ? Finite(r.best_f) : nlohmann::json(nullptr);
  j["I"] = improvement ? Finite(*improvement) : nlohmann::json(nullptr);
  j["feasible_start"] = feasible_start;
  j["feasible_end"] = r.feasible;
  j["status"] = StatusName(r.status);
  j["reason"] = r.reason;
  j["evaluations"] = r.evaluations;
  j["infeasible_evaluations"] = r.infeasible_evaluations;
  j["bound_rejections"] = r.bound_rejections;
  j["best_weights"] = NamedValues(problem.variable_names(), r.best_x);
  j["initial_weights"] = NamedValues(problem.variable_names(), spec.x0);
  j["best_margins"] = margins;
  return j;
}

void WriteRunFiles(const std::filesystem::path& dir, const Problem& problem, const RunSpec& spec,
                   const RunRecord& run) {
  std::filesystem::create_directories(dir);
  const auto json_path = dir / "result.json";
  std::ofstream out(json_path);
  if (!out) Fail({json_path.string(), 0, ""}, "cannot write file");
  nlohmann::json j = ResultJson(problem, spec, run);
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  j["versions"] = {{"nlopt", fmt::format("{}.{}.{}", major, minor, bugfix)}};
  out << j.dump(2) << "\n";
  if (!out) Fail({json_path.string(), 0, ""}, "write failed");
  Table t = run.history.ToTable();
  t.SetMeta("problem", problem.name());
  if (!spec.set.empty()) t.SetMeta("set", spec.set);
  t.SetMeta("algorithm", run.result.algorithm);
  t.SetMeta("seed", std::to_string(run.result.seed));
  t.SetMeta("budget", std::to_string(run.result.budget));
  t.SetMeta("status", StatusName(run.result.status));
  WriteCsv(dir / "history.csv", t);
}

History HistoryOf(const std::vector<double>& f, const std::vector<bool>& feasible) {
  if (f.size() != feasible.size())
    throw Error(fmt::format("a history of {} f values and {} feasibility flags", f.size(),
                            feasible.size()));
  History h;
  for (std::size_t i = 0; i < f.size(); ++i) {
    HistoryEntry e;
    e.index = static_cast<int>(i);
    e.f = f[i];
    e.feasible = feasible[i];
    const HistoryEntry* before = h.entries.empty() ? nullptr : &h.entries.back();
    e.any_feasible = e.feasible || (before != nullptr && before->any_feasible);
    e.best_feasible_f = before != nullptr && before->any_feasible ? before->best_feasible_f : 0.0;
    if (e.feasible && (!(before != nullptr && before->any_feasible) || e.f < e.best_feasible_f))
      e.best_feasible_f = e.f;
    h.entries.push_back(std::move(e));
  }
  return h;
}

double Median(std::vector<double> values) {
  if (values.empty()) throw Error("Median of no values");
  std::sort(values.begin(), values.end());
  const std::size_t k = values.size() / 2;
  return values.size() % 2 ? values[k] : 0.5 * (values[k - 1] + values[k]);
}

RunsSummary SummarizeRuns(const std::vector<RunRecord>& runs, double f_opt, double rel_tol) {
  RunsSummary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> evals, finals;
  for (const auto& run : runs) {
    const int idx = run.history.FirstIndexWithin(f_opt, rel_tol);
    if (idx >= 0) {
      ++s.successes;
      evals.push_back(idx + 1.0);
    }
    if (run.result.feasible) {
      ++s.feasible_runs;
      finals.push_back(run.result.best_f);
    }
  }
  if (!evals.empty()) s.median_evaluations = Median(evals);
  if (!finals.empty()) s.median_final_f = Median(finals);
  return s;
}

}  // namespace wbmo::optim
