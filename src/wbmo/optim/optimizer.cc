#include "wbmo/optim/optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::optim {

std::vector<std::string> Problem::variable_names() const {
  std::vector<std::string> names;
  const int n = dimension();
  for (int i = 0; i < n; ++i) names.push_back(fmt::format("x{}", i));
  return names;
}

std::string StatusName(Status s) {
  switch (s) {
    case Status::kConverged:
      return "converged";
    case Status::kBudgetExhausted:
      return "budget_exhausted";
    case Status::kInfeasibleStart:
      return "infeasible_start";
    case Status::kNoFeasiblePoint:
      return "no_feasible_point";
    case Status::kFailed:
      return "failed";
    case Status::kInvalidProblem:
      return "invalid_problem";
  }
  return "unknown";
}

bool IsFeasible(const Evaluation& e, double tol) {
  if (!std::isfinite(e.f)) return false;
  for (Eigen::Index j = 0; j < e.g.size(); ++j)
    if (!std::isfinite(e.g[j]) || e.g[j] > tol) return false;
  return true;
}

double TotalViolation(const Evaluation& e) {
  if (!std::isfinite(e.f)) return std::numeric_limits<double>::infinity();
  double v = 0.0;
  for (Eigen::Index j = 0; j < e.g.size(); ++j) {
    if (!std::isfinite(e.g[j])) return std::numeric_limits<double>::infinity();
    v += std::max(0.0, e.g[j]);
  }
  return v;
}

// Eq. 18 of the paper: I = 1 - F* / F_initial.
double RelativeImprovement(double f_star, double f_initial) { return 1.0 - f_star / f_initial; }

int History::FirstIndexWithin(double f_opt, double rel_tol) const {
  const double tol = rel_tol * std::max(std::abs(f_opt), 1e-300);
  for (const auto& e : entries)
    if (e.any_feasible && std::abs(e.best_feasible_f - f_opt) <= tol) return e.index;
  return -1;
}

Table History::ToTable() const {
  auto finite = [](double v) {
    if (std::isnan(v)) return 1e300;
    return std::clamp(v, -1e300, 1e300);
  };
  Table t;
  t.columns = {"evaluation", "feasible", "any_feasible", "f", "best_feasible_f", "violation"};
  for (const auto& c : constraint_names) t.columns.push_back("g_" + c);
  for (const auto& v : variable_names) t.columns.push_back("x_" + v);
  const auto m = static_cast<Eigen::Index>(constraint_names.size());
  const auto n = static_cast<Eigen::Index>(variable_names.size());
  t.data.resize(static_cast<Eigen::Index>(entries.size()), 6 + m + n);
  for (std::size_t r = 0; r < entries.size(); ++r) {
    const auto& e = entries[r];
    const auto i = static_cast<Eigen::Index>(r);
    t.data(i, 0) = e.index;
    t.data(i, 1) = e.feasible ? 1 : 0;
    t.data(i, 2) = e.any_feasible ? 1 : 0;
    t.data(i, 3) = finite(e.f);
    t.data(i, 4) = e.any_feasible ? e.best_feasible_f : 0.0;
    t.data(i, 5) = finite(TotalViolation({e.f, e.g}));
    for (Eigen::Index j = 0; j < m; ++j) t.data(i, 6 + j) = finite(e.g[j]);
    for (Eigen::Index k = 0; k < n; ++k) t.data(i, 6 + m + k) = e.x[k];
  }
  t.SetMeta("evaluations", std::to_string(entries.size()));
  return t;
}

std::string ValidateRun(const Problem& problem, const Vec& x0, const Options& options) {
  const Vec lo = problem.lower();
  const Vec hi = problem.upper();
  const int n = static_cast<int>(lo.size());
  if (n < 1) return fmt::format("problem '{}' has no variables", problem.name());
  if (hi.size() != lo.size())
    return fmt::format("problem '{}': {} lower bounds but {} upper bounds", problem.name(),
                       lo.size(), hi.size());
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]))
      return fmt::format("problem '{}': bounds of variable {} must be finite, got [{}, {}]",
                         problem.name(), i, lo[i], hi[i]);
    if (!(lo[i] < hi[i]))
      return fmt::format("problem '{}': variable {} needs lower < upper, got [{}, {}]",
                         problem.name(), i, lo[i], hi[i]);
  }
  const auto names = problem.constraint_names();
  std::set<std::string> unique;
  for (const auto& c : names) {
    if (c.empty()) return fmt::format("problem '{}': empty constraint name", problem.name());
    if (!unique.insert(c).second)
      return fmt::format("problem '{}': duplicate constraint name '{}'", problem.name(), c);
  }
  if (static_cast<int>(problem.variable_names().size()) != n)
    return fmt::format("problem '{}': {} variable names for {} variables", problem.name(),
                       problem.variable_names().size(), n);
  if (x0.size() != n)
    return fmt::format("start point has {} values, problem '{}' has {} variables", x0.size(),
                       problem.name(), n);
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x0[i]) || x0[i] < lo[i] || x0[i] > hi[i])
      return fmt::format("start point x[{}] = {} is outside the bounds [{}, {}]", i, x0[i], lo[i],
                         hi[i]);
  if (options.budget < 1)
    return fmt::format("budget must be at least 1 evaluation, got {}", options.budget);
  if (options.initial_step && !(*options.initial_step > 0.0 && *options.initial_step <= 1.0))
    return fmt::format("initial step must be in (0, 1] (relative to the bound range), got {}",
                       *options.initial_step);
  if (!(options.feasibility_tolerance >= 0.0) || !std::isfinite(options.feasibility_tolerance))
    return fmt::format("feasibility tolerance must be finite and >= 0, got {}",
                       options.feasibility_tolerance);
  if (!(options.sigma_tolerance > 0.0))
    return fmt::format("sigma tolerance must be > 0, got {}", options.sigma_tolerance);
  return "";
}

Result InvalidRunResult(const std::string& algorithm, std::string reason, const Options& options) {
  Result r;
  r.algorithm = algorithm;
  r.status = Status::kInvalidProblem;
  r.reason = std::move(reason);
  r.budget = options.budget;
  r.seed = options.seed;
  return r;
}

BudgetedEvaluator::BudgetedEvaluator(Problem* problem, const Options& options, History* history)
    : problem_(problem),
      budget_(options.budget),
      seed_(options.seed),
      early_stop_(options.early_stop),
      callback_(options.on_evaluation),
      history_(history ? history : &own_history_),
      m_(problem->num_constraints()),
      tol_(options.feasibility_tolerance) {
  history_->entries.clear();
  history_->variable_names = problem->variable_names();
  history_->constraint_names = problem->constraint_names();
}

const HistoryEntry* BudgetedEvaluator::Evaluate(const Vec& x, Detail detail) {
  if (exhausted()) return nullptr;
  Evaluation e = detail == Detail::kVerdict && early_stop_ ? problem_->EvaluateVerdict(x)
                                                           : problem_->Evaluate(x);
  if (e.g.size() != m_)
    throw Error(fmt::format("problem '{}' returned {} constraint values, expected {}",
                            problem_->name(), e.g.size(), m_));
  HistoryEntry h;
  h.index = evaluations();
  h.x = x;
  h.f = e.f;
  h.g = std::move(e.g);
  h.feasible = IsFeasible({h.f, h.g}, tol_);
  if (!h.feasible) ++infeasible_;
  if (h.feasible && (best_feasible_ < 0 || h.f < history_->entries[best_feasible_].f))
    best_feasible_ = h.index;
  h.any_feasible = best_feasible_ >= 0;
  h.best_feasible_f = h.any_feasible
                          ? (best_feasible_ == h.index ? h.f : history_->entries[best_feasible_].f)
                          : 0.0;
  const double violation = TotalViolation({h.f, h.g});
  if (!h.feasible && (least_violation_ < 0 || violation < least_violation_value_)) {
    least_violation_ = h.index;
    least_violation_value_ = violation;
  }
  history_->entries.push_back(std::move(h));
  const HistoryEntry& stored = history_->entries.back();
  if (callback_) callback_(stored, budget_);
  return &stored;
}

Result BudgetedEvaluator::MakeResult(const std::string& algorithm, Status status,
                                     std::string reason) const {
  Result r;
  r.algorithm = algorithm;
  r.budget = budget_;
  r.seed = seed_;
  r.evaluations = evaluations();
  r.infeasible_evaluations = infeasible_;
  const auto& entries = history_->entries;
  if (!entries.empty()) {
    r.x_initial = entries.front().x;
    r.f_initial = entries.front().f;
    r.initial_feasible = entries.front().feasible;
  }
  if (best_feasible_ >= 0) {
    r.best_x = entries[best_feasible_].x;
    r.best_f = entries[best_feasible_].f;
    r.feasible = true;
  } else if (least_violation_ >= 0) {
    r.best_x = entries[least_violation_].x;
    r.best_f = entries[least_violation_].f;
  }
  if (best_feasible_ < 0 && !entries.empty() &&
      (status == Status::kConverged || status == Status::kBudgetExhausted)) {
    reason = "no feasible point found: " + reason;
    status = Status::kNoFeasiblePoint;
  }
  r.status = status;
  r.reason = std::move(reason);
  return r;
}

}  // namespace wbmo::optim
