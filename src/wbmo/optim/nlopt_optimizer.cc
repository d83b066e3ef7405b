#include "wbmo/optim/nlopt_optimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::optim {
namespace {

struct Supported {
  const char* short_name;
  nlopt_algorithm algorithm;
};

constexpr Supported kSupported[] = {
    {"cobyla", NLOPT_LN_COBYLA},
    {"ags", NLOPT_GN_AGS},
    {"isres", NLOPT_GN_ISRES},
    {"orig_direct", NLOPT_GN_ORIG_DIRECT},
    {"orig_direct_l", NLOPT_GN_ORIG_DIRECT_L},
};

// AGS limits (NLopt's ags::solverMaxDim and solverMaxConstraints).
constexpr int kAgsMaxDimension = 10;
constexpr int kAgsMaxConstraints = 10;

std::string Upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string SupportedList() {
  std::string out;
  for (const auto& s : kSupported)
    out += fmt::format("{}{} ({})", out.empty() ? "" : ", ", s.short_name,
                       nlopt_algorithm_to_string(s.algorithm));
  return out;
}

// Memoized Problem evaluations keyed on the exact bits of x.
using Key = std::vector<std::uint64_t>;

struct Cached {
  double f;
  Vec g;
};

struct Context {
  BudgetedEvaluator* ledger = nullptr;
  nlopt_opt opt = nullptr;
  Vec lower, upper;
  std::map<Key, Cached> memo;
  bool budget_stop = false;  // a new point was requested after the budget was spent
  std::string error;         // a Problem evaluation threw / misbehaved

  static Key MakeKey(unsigned n, const double* x) {
    Key k(n);
    std::memcpy(k.data(), x, n * sizeof(double));
    return k;
  }

  void Remember(const HistoryEntry& e) {
    memo[MakeKey(static_cast<unsigned>(e.x.size()), e.x.data())] = {e.f, e.g};
  }

  // The memoized or new evaluation at x; nullptr when none can be made (budget, error).
  const Cached* Lookup(unsigned n, const double* x) noexcept {
    try {
      const Key key = MakeKey(n, x);
      if (auto it = memo.find(key); it != memo.end()) return &it->second;
      if (!error.empty()) return nullptr;
      if (ledger->exhausted()) {
        budget_stop = true;
        nlopt_force_stop(opt);
        return nullptr;
      }
      // NLopt keeps these algorithms inside the bounds; the projection is only a guard.
      const Vec xv = Eigen::Map<const Vec>(x, n).cwiseMax(lower).cwiseMin(upper);
      const HistoryEntry* e = ledger->Evaluate(xv);
      auto [it, inserted] = memo.emplace(key, Cached{e->f, e->g});
      if (ledger->exhausted()) nlopt_force_stop(opt);
      return &it->second;
    } catch (const std::exception& ex) {
      error = ex.what();
    } catch (...) {
      error = "unknown exception";
    }
    nlopt_force_stop(opt);
    return nullptr;
  }
};

struct ConstraintData {
  Context* ctx;
  Eigen::Index j;
};

double Finite(double v) { return std::isfinite(v) ? v : HUGE_VAL; }

double Objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  const Cached* c = static_cast<Context*>(data)->Lookup(n, x);
  return c ? Finite(c->f) : HUGE_VAL;
}

double Constraint(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  const auto* cd = static_cast<ConstraintData*>(data);
  const Cached* c = cd->ctx->Lookup(n, x);
  return c ? Finite(c->g[cd->j]) : HUGE_VAL;
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

}  // namespace

NloptOptimizer::NloptOptimizer(const std::string& name) {
  std::string key = Upper(name);
  if (key.rfind("NLOPT_", 0) == 0) key = key.substr(6);
  for (const auto& s : kSupported) {
    if (Lower(key) == s.short_name || key == nlopt_algorithm_to_string(s.algorithm)) {
      name_ = s.short_name;
      algorithm_ = s.algorithm;
      return;
    }
  }
  const nlopt_algorithm a = nlopt_algorithm_from_string(key.c_str());
  if (static_cast<int>(a) >= 0 && a < NLOPT_NUM_ALGORITHMS) {
    const std::string n = nlopt_algorithm_to_string(a);
    const bool gradient = n.size() > 1 && n[1] == 'D';
    Fail({"", 0, "--algorithm"}, "NLopt algorithm {} ({}) {}; use one of: ccmaes, bo, {}", n,
         nlopt_algorithm_name(a),
         gradient ? "needs gradients, which a black-box roll-out does not provide"
                  : "does not handle nonlinear inequality constraints on its own",
         SupportedList());
  }
  Fail({"", 0, "--algorithm"}, "unknown algorithm '{}'; use one of: ccmaes, bo, {}", name,
       SupportedList());
}

std::string NloptOptimizer::nlopt_name() const {
  return nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(algorithm_));
}

std::vector<std::string> NloptOptimizer::SupportedNames() {
  std::vector<std::string> out;
  for (const auto& s : kSupported) out.push_back(s.short_name);
  return out;
}

Result NloptOptimizer::Minimize(Problem& problem, const Vec& x0, const Options& options,
                                History* history) {
  auto invalid = [&](std::string reason) {
    return InvalidRunResult(name_, std::move(reason), options);
  };
  if (std::string bad = ValidateRun(problem, x0, options); !bad.empty()) return invalid(bad);
  const int n = problem.dimension();
  const int m = problem.num_constraints();
  const auto algorithm = static_cast<nlopt_algorithm>(algorithm_);
  if (algorithm == NLOPT_GN_AGS && n > kAgsMaxDimension)
    return invalid(fmt::format("AGS supports at most {} variables; problem '{}' has {}",
                               kAgsMaxDimension, problem.name(), n));
  if (algorithm == NLOPT_GN_AGS && m > kAgsMaxConstraints)
    return invalid(fmt::format("AGS supports at most {} constraints; problem '{}' has {}",
                               kAgsMaxConstraints, problem.name(), m));

  const bool direct = algorithm == NLOPT_GN_ORIG_DIRECT || algorithm == NLOPT_GN_ORIG_DIRECT_L;
  if (direct && options.budget == 2)
    return invalid(
        "ORIG_DIRECT needs a budget of 1 or at least 3 evaluations: NLopt 2.7.1's DIRECT "
        "crashes when it is stopped at its first evaluation");

  BudgetedEvaluator ledger(&problem, options, history);
  Context ctx;
  ctx.ledger = &ledger;
  ctx.lower = problem.lower();
  ctx.upper = problem.upper();

  // The start point is always the first evaluation.
  try {
    ctx.Remember(*ledger.Evaluate(x0));
  } catch (const std::exception& ex) {
    return ledger.MakeResult(name_, Status::kFailed,
                             fmt::format("problem evaluation failed: {}", ex.what()));
  }
  if (ledger.exhausted())
    return ledger.MakeResult(name_, Status::kBudgetExhausted,
                             fmt::format("budget of {} evaluations spent", ledger.budget()));

  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(nlopt_create(algorithm, static_cast<unsigned>(n)));
  if (!opt) return ledger.MakeResult(name_, Status::kFailed, "nlopt_create failed");
  ctx.opt = opt.get();
  std::vector<ConstraintData> cdata(static_cast<std::size_t>(m));
  bool ok = nlopt_set_min_objective(opt.get(), Objective, &ctx) > 0 &&
            nlopt_set_lower_bounds(opt.get(), ctx.lower.data()) > 0 &&
            nlopt_set_upper_bounds(opt.get(), ctx.upper.data()) > 0;
  // AGS takes maxeval as its iteration (trial point) limit: 4K, so that our budget (not
  // repeated trials) ends it; NLopt 2.7.1's AGS honours force_stop at the next iteration (an
  // AGS that did not would be answered +HUGE_VAL without evaluations). ORIG_DIRECT sizes its work
  // arrays with it and overruns them (segfault) without one or with one smaller than its first
  // sweep, so it gets a generous value and is stopped by us. The others are stopped by us only
  // (NLopt's own count includes calls that the memo answers).
  if (ok && algorithm == NLOPT_GN_AGS) ok = nlopt_set_maxeval(opt.get(), 4 * options.budget) > 0;
  if (ok && direct) ok = nlopt_set_maxeval(opt.get(), std::max(options.budget, 1000 + 10 * n)) > 0;
  for (int j = 0; j < m && ok; ++j) {
    cdata[static_cast<std::size_t>(j)] = {&ctx, j};
    ok = nlopt_add_inequality_constraint(opt.get(), Constraint, &cdata[static_cast<std::size_t>(j)],
                                         options.feasibility_tolerance) > 0;
  }
  if (ok && options.initial_step) {
    const Vec dx = *options.initial_step * (ctx.upper - ctx.lower);
    ok = nlopt_set_initial_step(opt.get(), dx.data()) > 0;
  }
  if (ok && options.xtol_rel) ok = nlopt_set_xtol_rel(opt.get(), *options.xtol_rel) > 0;
  if (ok && options.ftol_rel) ok = nlopt_set_ftol_rel(opt.get(), *options.ftol_rel) > 0;
  if (ok && options.stop_value) ok = nlopt_set_stopval(opt.get(), *options.stop_value) > 0;
  for (const auto& [key, value] : options.nlopt_params)
    if (ok) ok = nlopt_set_param(opt.get(), key.c_str(), value) > 0;
  if (!ok) {
    const char* msg = nlopt_get_errmsg(opt.get());
    return ledger.MakeResult(name_, Status::kInvalidProblem,
                             fmt::format("NLopt {} rejected the setup{}{}", nlopt_name(),
                                         msg ? ": " : "", msg ? msg : ""));
  }

  nlopt_srand(static_cast<unsigned long>(options.seed));
  Vec x = x0;
  double fx = HUGE_VAL;
  nlopt_result rc = NLOPT_FAILURE;
  std::string thrown;
  try {
    rc = nlopt_optimize(opt.get(), x.data(), &fx);
  } catch (const std::exception& ex) {
    thrown = ex.what();
  } catch (...) {
    thrown = "unknown exception";
  }

  const std::string code = nlopt_result_to_string(rc);
  const char* errmsg = nlopt_get_errmsg(opt.get());
  const std::string detail = errmsg ? fmt::format(" ({})", errmsg) : "";
  if (!ctx.error.empty())
    return ledger.MakeResult(name_, Status::kFailed,
                             fmt::format("problem evaluation failed: {}", ctx.error));
  if (!thrown.empty())
    return ledger.MakeResult(name_, Status::kFailed, fmt::format("NLopt threw: {}", thrown));
  if (ctx.budget_stop || ledger.exhausted()) {
    std::string reason = fmt::format("budget of {} evaluations spent", ledger.budget());
    if (rc == NLOPT_FAILURE) reason += fmt::format("; NLopt {} reported failure", nlopt_name());
    return ledger.MakeResult(name_, Status::kBudgetExhausted, reason);
  }
  switch (rc) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:
      return ledger.MakeResult(name_, Status::kConverged,
                               fmt::format("NLopt {} returned {} after {} evaluations",
                                           nlopt_name(), code, ledger.evaluations()));
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return ledger.MakeResult(name_, Status::kBudgetExhausted,
                               fmt::format("NLopt {} returned {} after {} evaluations",
                                           nlopt_name(), code, ledger.evaluations()));
    case NLOPT_INVALID_ARGS:
      return ledger.MakeResult(name_, Status::kInvalidProblem,
                               fmt::format("NLopt {} returned {}{}", nlopt_name(), code, detail));
    case NLOPT_FAILURE:
      if (!ledger.any_feasible())
        return ledger.MakeResult(name_, Status::kNoFeasiblePoint,
                                 fmt::format("NLopt {} found no feasible point ({}) after {} "
                                             "evaluations",
                                             nlopt_name(), code, ledger.evaluations()));
      [[fallthrough]];
    default:
      return ledger.MakeResult(name_, Status::kFailed,
                               fmt::format("NLopt {} returned {}{} after {} evaluations",
                                           nlopt_name(), code, detail, ledger.evaluations()));
  }
}

}  // namespace wbmo::optim
