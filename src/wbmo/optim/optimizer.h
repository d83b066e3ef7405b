// Constrained black-box minimization: the Problem an optimizer sees, the Optimizer interface,
// the Result and the History of every evaluation (DESIGN.md pattern 7).
//
//   minimize f(x)  subject to  g_j(x) <= 0 (j = 1..m),  lower <= x <= upper (finite bounds).
//
// Evaluations are the currency: one Problem::Evaluate call may be a 0.1 s roll-out. Every
// optimizer counts its Problem evaluations itself (through BudgetedEvaluator), never makes more
// than Options::budget (K) of them, and records each one in the History. The start point x0 is
// the first evaluation (it counts towards K and is History entry 0), so F_initial and
// F* = min(f over feasible points among x0 and all evaluations) always come from the same
// ledger, whatever the algorithm does with x0 (AGS ignores it).
//
// Feasible means: f finite, every g_j finite and g_j <= tol, with tol =
// Options::feasibility_tolerance (default 0: no tolerance). A point whose evaluation produced
// NaN/inf is an infeasible (unsafe) evaluation.
//
// Threads: an optimizer run touches only its own state and the Problem instance it is given,
// and calls Evaluate from the calling thread. Run one Problem instance (and one Optimizer) per
// thread to optimize in parallel.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wbmo/common/table.h"
#include "wbmo/common/types.h"

namespace wbmo::optim {

// Value of one Problem evaluation: objective f and constraint values g (size m, g_j <= 0 is
// feasible; graded margins, not 0/1 flags: COBYLA builds linear models of them).
struct Evaluation {
  double f = 0.0;
  Vec g;
};

// A problem to minimize. Implement the accessors and Evaluate; Evaluate may mutate the instance
// (work memory) and is called from one thread at a time.
class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::string name() const = 0;
  // Finite box bounds, size n, lower < upper.
  virtual Vec lower() const = 0;
  virtual Vec upper() const = 0;
  // One name per inequality constraint g_j (size m, may be empty).
  virtual std::vector<std::string> constraint_names() const = 0;
  // Names of the n variables (History columns); default x0..x{n-1}.
  virtual std::vector<std::string> variable_names() const;
  // f and g at x (lower <= x <= upper). May throw; the optimizer then stops with Status::kFailed.
  virtual Evaluation Evaluate(const Vec& x) = 0;
  // The same for a caller that uses f and g only when x is feasible and, when it is not, only
  // that it is and which g_j > 0 (the constrained (1+1)-CMA-ES): the problem may end the
  // evaluation as soon as the verdict "infeasible" is certain and return the f and g of the
  // shorter evaluation, with at least one g_j > 0. A feasible x must give Evaluate(x).
  // Default: Evaluate(x).
  virtual Evaluation EvaluateVerdict(const Vec& x) { return Evaluate(x); }

  int dimension() const { return static_cast<int>(lower().size()); }
  int num_constraints() const { return static_cast<int>(constraint_names().size()); }
};

// Why a run ended.
enum class Status {
  kConverged,        // the algorithm's own convergence test (CMA-ES: sigma < tolerance; NLopt
                     // xtol/ftol/stopval/roundoff) ended the run
  kBudgetExhausted,  // K evaluations spent
  kInfeasibleStart,  // the algorithm cannot start from an infeasible x0 (CMA-ES); 1 evaluation
  kNoFeasiblePoint,  // the run ended without any feasible point (x0 included)
  kFailed,           // the problem threw / returned malformed values, or the library failed
  kInvalidProblem,   // bad bounds, dimensions, start point or options; nothing evaluated
};

// "converged", "budget_exhausted", "infeasible_start", "no_feasible_point", "failed",
// "invalid_problem".
std::string StatusName(Status s);

// True when e is feasible (f and all g finite, all g <= tol).
bool IsFeasible(const Evaluation& e, double tol = 0.0);
// sum_j max(0, g_j), +inf when anything is non-finite.
double TotalViolation(const Evaluation& e);

// Relative improvement of Eq. 18: I = 1 - F* / F_initial (F_initial > 0 in the paper's cost).
double RelativeImprovement(double f_star, double f_initial);

// One evaluation as recorded in the History.
struct HistoryEntry {
  int index = 0;  // 0-based; entry 0 is the start point
  Vec x;
  double f = 0.0;
  Vec g;
  bool feasible = false;
  bool any_feasible = false;     // some feasible point among entries 0..index
  double best_feasible_f = 0.0;  // min f over feasible entries 0..index (valid if any_feasible)
};

// Every Problem evaluation of one run, in order (exactly K entries when the budget is spent).
struct History {
  std::vector<std::string> variable_names;
  std::vector<std::string> constraint_names;
  std::vector<HistoryEntry> entries;

  int size() const { return static_cast<int>(entries.size()); }
  // First entry index at which best_feasible_f is within rel_tol * |f_opt| of f_opt
  // (|f - f_opt| <= rel_tol * max(|f_opt|, 1e-300)); -1 if never. Evaluations needed = index + 1.
  int FirstIndexWithin(double f_opt, double rel_tol) const;
  // Columns: evaluation, feasible, any_feasible, f, best_feasible_f, violation, g_<name>...,
  // x_<name>... Non-finite values are written as +-1e300 (CSV cells must be finite);
  // best_feasible_f is meaningless (0) where any_feasible is 0.
  Table ToTable() const;
};

// Called after every evaluation (progress bars); entry is the new History entry.
using EvaluationCallback = std::function<void(const HistoryEntry& entry, int budget)>;

struct Options {
  int budget = 500;        // K: maximum number of Problem evaluations, >= 1 (x0 included)
  std::uint64_t seed = 1;  // all randomness (CMA-ES draws; nlopt_srand for NLopt)
  // Initial step relative to the bound range (hi - lo) of each variable. CMA-ES: sigma_0 in
  // normalized coordinates (paper: 0.1). NLopt: nlopt_set_initial_step(step * (hi - lo)) when
  // given, NLopt's own default otherwise. BO: the initial half-width of its trust region in
  // normalized coordinates (default 0.2; bayesian_optimizer.h).
  std::optional<double> initial_step;
  // CMA-ES: stop when sigma (normalized coordinates) falls below this.
  double sigma_tolerance = 1e-10;
  // NLopt stopping tolerances; unset = NLopt defaults (none).
  std::optional<double> xtol_rel;
  std::optional<double> ftol_rel;
  // A point is feasible when every g_j <= feasibility_tolerance (>= 0). Keep 0 for roll-outs;
  // analytic tests of COBYLA use a tiny value because COBYLA lands on active constraints from
  // the infeasible side by round-off.
  double feasibility_tolerance = 0.0;
  // Stop when a feasible f <= stop_value is found (NLopt stopval; CMA-ES the same test).
  std::optional<double> stop_value;
  // Optimizers that use only the verdict of an infeasible point (the CMA-ES) evaluate their
  // offspring with Problem::EvaluateVerdict; false: every evaluation is Problem::Evaluate.
  bool early_stop = true;
  // Extra NLopt algorithm parameters (nlopt_set_param), e.g. {"population", 40} for ISRES.
  std::map<std::string, double> nlopt_params;
  EvaluationCallback on_evaluation;
};

struct Result {
  std::string algorithm;
  Status status = Status::kFailed;
  std::string reason;     // one human-readable sentence: why it stopped, what went wrong
  Vec best_x;             // best feasible point; least-violation point when none is feasible
  double best_f = 0.0;    // F*: f(best_x)
  bool feasible = false;  // best_x is feasible
  Vec x_initial;
  double f_initial = 0.0;  // F_initial = f(x0) (0 when x0 was not evaluated)
  bool initial_feasible = false;
  int evaluations = 0;             // Problem evaluations made (<= budget)
  int infeasible_evaluations = 0;  // of which infeasible (unsafe roll-outs)
  int bound_rejections = 0;        // CMA-ES: offspring outside the box, rejected without evaluation
  int budget = 0;
  std::uint64_t seed = 0;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  // Minimizes `problem` from x0 with at most options.budget evaluations. Never throws for
  // problem or library failures: they are reported in Result::status and Result::reason.
  // `history` (optional) receives every evaluation.
  virtual Result Minimize(Problem& problem, const Vec& x0, const Options& options,
                          History* history = nullptr) = 0;
};

// Empty when the problem, x0 and options are usable; otherwise what is wrong.
std::string ValidateRun(const Problem& problem, const Vec& x0, const Options& options);
// The Result of a run refused before any evaluation (Status::kInvalidProblem, `reason`).
Result InvalidRunResult(const std::string& algorithm, std::string reason, const Options& options);

// The evaluation ledger shared by all optimizers: evaluates, counts, enforces the budget,
// records the History, tracks x0, F* and the least-violation point, calls the callback.
class BudgetedEvaluator {
 public:
  BudgetedEvaluator(Problem* problem, const Options& options, History* history);
  BudgetedEvaluator(const BudgetedEvaluator&) = delete;
  BudgetedEvaluator& operator=(const BudgetedEvaluator&) = delete;

  int budget() const { return budget_; }
  int evaluations() const { return static_cast<int>(history_->entries.size()); }
  int infeasible_evaluations() const { return infeasible_; }
  bool exhausted() const { return evaluations() >= budget_; }
  bool any_feasible() const { return best_feasible_ >= 0; }
  // The History entry of the best feasible point (requires any_feasible()).
  const HistoryEntry& best_feasible() const { return history_->entries[best_feasible_]; }

  // What an evaluation must deliver.
  enum class Detail {
    kGraded,   // Problem::Evaluate: f and every g exact
    kVerdict,  // Problem::EvaluateVerdict when Options::early_stop, else Problem::Evaluate
  };
  // One Problem evaluation of x, recorded as the next History entry (the pointer stays valid
  // until the next Evaluate); nullptr (and no evaluation) when the budget is spent. Throws
  // wbmo::Error when the problem returns a g of the wrong size; exceptions of Problem::Evaluate
  // propagate.
  const HistoryEntry* Evaluate(const Vec& x, Detail detail = Detail::kGraded);

  // Result with everything the ledger knows (status and reason from the caller). A run that
  // ended with converged/budget_exhausted but found no feasible point becomes
  // kNoFeasiblePoint.
  Result MakeResult(const std::string& algorithm, Status status, std::string reason) const;

 private:
  Problem* problem_;
  int budget_;
  std::uint64_t seed_;
  bool early_stop_;
  EvaluationCallback callback_;
  History own_history_;
  History* history_;
  int m_;
  double tol_;
  int infeasible_ = 0;
  int best_feasible_ = -1;
  int least_violation_ = -1;
  double least_violation_value_ = 0.0;
};

}  // namespace wbmo::optim
