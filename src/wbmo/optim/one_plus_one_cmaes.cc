#include "wbmo/optim/one_plus_one_cmaes.h"

#include <cmath>
#include <exception>

#include <fmt/format.h>
#include <Eigen/LU>

#include "wbmo/common/error.h"

namespace wbmo::optim {

CmaesConstants CmaesConstants::ForDimension(int n) {
  const double nd = static_cast<double>(n);
  CmaesConstants k;
  k.d = 1.0 + nd / 2.0;
  k.c = 2.0 / (nd + 2.0);
  k.c_p = 1.0 / 12.0;
  k.p_target = 2.0 / 11.0;
  k.c_cov_plus = 2.0 / (nd * nd + 6.0);
  k.c_cov_minus = 0.4 / (std::pow(nd, 1.6) + 1.0);
  k.c_c = 1.0 / (nd + 2.0);
  k.beta = 0.1 / (nd + 2.0);
  return k;
}

OnePlusOneCmaes::OnePlusOneCmaes(const Vec& lower, const Vec& upper, int num_constraints,
                                 double sigma0, std::uint64_t seed, double feasibility_tolerance)
    : lower_(lower),
      range_(upper - lower),
      m_(num_constraints),
      tol_(feasibility_tolerance),
      k_(CmaesConstants::ForDimension(static_cast<int>(lower.size()))),
      rng_(seed),
      sigma_(sigma0),
      p_succ_(k_.p_target) {
  const auto n = lower.size();
  if (upper.size() != n || n < 1 || (range_.array() <= 0.0).any() || !range_.allFinite())
    throw Error("OnePlusOneCmaes: need finite bounds with lower < upper");
  if (num_constraints < 0 || !(sigma0 > 0.0))
    throw Error("OnePlusOneCmaes: need num_constraints >= 0 and sigma0 > 0");
  u_ = Vec::Zero(n);
  A_ = Mat::Identity(n, n);
  s_ = Vec::Zero(n);
  V_ = Mat::Zero(n, 2 * n + m_);
}

void OnePlusOneCmaes::Start(const Vec& x0, double f0) {
  u_ = ((x0 - lower_).array() / range_.array()).matrix();
  f_parent_ = f0;
  ancestors_.assign(1, f0);
  asked_ = false;
}

Vec OnePlusOneCmaes::ToOriginal(const Vec& u) const {
  const Vec x = lower_ + (range_.array() * u.array()).matrix();
  // Rounding may put lower + range * 1 one ulp past the upper bound: clamp.
  return x.cwiseMax(lower_).cwiseMin(lower_ + range_);
}

Vec OnePlusOneCmaes::parent() const { return ToOriginal(u_); }

void OnePlusOneCmaes::ConstraintUpdate(const std::vector<int>& violated) {
  if (violated.empty()) return;
  const auto n = A_.rows();
  const Eigen::PartialPivLU<Mat> lu(A_);
  Mat sum = Mat::Zero(n, n);
  for (int j : violated) {
    V_.col(j) = (1.0 - k_.c_c) * V_.col(j) + k_.c_c * Az_;
    const Vec w = lu.solve(V_.col(j));
    const double ww = w.squaredNorm();
    if (ww > 0.0 && std::isfinite(ww)) sum += V_.col(j) * w.transpose() / ww;
  }
  A_ -= k_.beta / static_cast<double>(violated.size()) * sum;
}

std::optional<Vec> OnePlusOneCmaes::Ask(int max_draws) {
  const auto n = static_cast<int>(u_.size());
  std::vector<int> violated;
  for (int draw = 0; draw < max_draws; ++draw) {
    z_ = rng_.NormalVector(n);
    Az_ = A_ * z_;
    y_ = u_ + sigma_ * Az_;
    violated.clear();
    for (int i = 0; i < n; ++i) {
      if (y_[i] < 0.0) violated.push_back(i);
      if (y_[i] > 1.0) violated.push_back(n + i);
    }
    if (violated.empty()) {
      asked_ = true;
      return ToOriginal(y_);
    }
    ++bound_rejections_;
    ConstraintUpdate(violated);
  }
  asked_ = false;
  return std::nullopt;
}

OnePlusOneCmaes::Outcome OnePlusOneCmaes::Tell(const Evaluation& e) {
  if (!asked_) throw Error("OnePlusOneCmaes::Tell without a preceding successful Ask");
  asked_ = false;
  const auto n = static_cast<int>(u_.size());

  // Infeasible offspring: constraint vectors and A only.
  if (!IsFeasible(e, tol_)) {
    std::vector<int> violated;
    for (int j = 0; j < m_ && j < e.g.size(); ++j)
      if (!(e.g[j] <= tol_)) violated.push_back(2 * n + j);  // NaN counts as violated
    ConstraintUpdate(violated);
    return Outcome::kInfeasible;
  }

  Outcome outcome;
  if (e.f <= f_parent_) {
    // Success: move, success probability up, evolution path and rank-one update of A.
    u_ = y_;
    f_parent_ = e.f;
    ancestors_.push_back(e.f);
    if (ancestors_.size() > 5) ancestors_.pop_front();
    p_succ_ = (1.0 - k_.c_p) * p_succ_ + k_.c_p;
    s_ = (1.0 - k_.c) * s_ + std::sqrt(k_.c * (2.0 - k_.c)) * Az_;
    const Vec w = Eigen::PartialPivLU<Mat>(A_).solve(s_);
    const double ww = w.squaredNorm();
    const double a = std::sqrt(1.0 - k_.c_cov_plus);
    if (ww > 0.0 && std::isfinite(ww)) {
      const double b = a / ww * (std::sqrt(1.0 + k_.c_cov_plus * ww / (1.0 - k_.c_cov_plus)) - 1.0);
      A_ = a * A_ + b * s_ * w.transpose();
    }
    outcome = Outcome::kAccepted;
  } else {
    // Failure: success probability down; active update if worse than the 5th-order ancestor.
    p_succ_ = (1.0 - k_.c_p) * p_succ_;
    if (ancestors_.size() == 5 && e.f > ancestors_.front()) {
      const double zz = z_.squaredNorm();
      const double arg = 1.0 - k_.c_cov_minus * zz / (1.0 + k_.c_cov_minus);
      if (arg > 0.0 && zz > 0.0) {
        const double a = std::sqrt(1.0 + k_.c_cov_minus);
        const double b = a / zz * (std::sqrt(arg) - 1.0);
        A_ = a * A_ + b * Az_ * z_.transpose();
      }
    }
    outcome = Outcome::kRejected;
  }
  // Step size after every feasible offspring.
  sigma_ *= std::exp((p_succ_ - k_.p_target) / (k_.d * (1.0 - k_.p_target)));
  return outcome;
}

namespace {

std::string DescribeViolations(const HistoryEntry& e, const std::vector<std::string>& names,
                               double tol) {
  std::string out;
  if (!std::isfinite(e.f)) out = fmt::format("f = {}", e.f);
  for (Eigen::Index j = 0; j < e.g.size(); ++j) {
    if (e.g[j] <= tol) continue;
    if (!out.empty()) out += ", ";
    out += fmt::format("{} = {:.6g} > 0", names[static_cast<std::size_t>(j)], e.g[j]);
  }
  return out;
}

}  // namespace

Result OnePlusOneCmaesOptimizer::Minimize(Problem& problem, const Vec& x0, const Options& options,
                                          History* history) {
  const std::string algo = name();
  if (std::string bad = ValidateRun(problem, x0, options); !bad.empty())
    return InvalidRunResult(algo, std::move(bad), options);
  BudgetedEvaluator ledger(&problem, options, history);
  const double sigma0 = options.initial_step.value_or(0.1);
  OnePlusOneCmaes es(problem.lower(), problem.upper(), problem.num_constraints(), sigma0,
                     options.seed, options.feasibility_tolerance);
  auto finish = [&](Status s, std::string reason) {
    Result r = ledger.MakeResult(algo, s, std::move(reason));
    r.bound_rejections = es.bound_rejections();
    return r;
  };
  try {
    const HistoryEntry* start = ledger.Evaluate(x0);
    if (!start->feasible)
      return finish(Status::kInfeasibleStart,
                    fmt::format("the start point is infeasible ({}); the constrained "
                                "(1+1)-CMA-ES needs a feasible start",
                                DescribeViolations(*start, problem.constraint_names(),
                                                   options.feasibility_tolerance)));
    es.Start(start->x, start->f);
    while (true) {
      if (options.stop_value && ledger.best_feasible().f <= *options.stop_value)
        return finish(Status::kConverged,
                      fmt::format("stop value {} reached", *options.stop_value));
      if (es.sigma() < options.sigma_tolerance)
        return finish(Status::kConverged, fmt::format("sigma = {:.3g} below the tolerance {:.3g}",
                                                      es.sigma(), options.sigma_tolerance));
      if (ledger.exhausted())
        return finish(Status::kBudgetExhausted,
                      fmt::format("budget of {} evaluations spent", ledger.budget()));
      const std::optional<Vec> y = es.Ask();
      if (!y)
        return finish(Status::kFailed,
                      "no offspring inside the bounds in 100000 consecutive draws");
      // Tell needs f only of a feasible offspring and the violated set of an infeasible one.
      const HistoryEntry* e = ledger.Evaluate(*y, BudgetedEvaluator::Detail::kVerdict);
      es.Tell({e->f, e->g});
    }
  } catch (const std::exception& ex) {
    return finish(Status::kFailed, fmt::format("problem evaluation failed: {}", ex.what()));
  }
}

}  // namespace wbmo::optim
