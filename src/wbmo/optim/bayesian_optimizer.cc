#include "wbmo/optim/bayesian_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/optim/box_minimizer.h"

namespace wbmo::optim {

namespace {

constexpr double kTailStart = -20.0;  // below: asymptotic series instead of erfc

double LogNormalPdf(double z) { return -0.5 * z * z - 0.5 * std::log(2.0 * std::numbers::pi); }

// Mills ratio Phi(z) / phi(z) and 1 + z Phi(z) / phi(z) for z < kTailStart (t = -z):
// (1/t)(1 - 1/t^2 + 3/t^4 - 15/t^6 + 105/t^8) and 1/t^2 - 3/t^4 + 15/t^6 - 105/t^8.
double TailMills(double z) {
  const double q = 1.0 / (z * z);
  return (1.0 - q * (1.0 - q * (3.0 - q * (15.0 - q * 105.0)))) / -z;
}
double TailEiFactor(double z) {
  const double q = 1.0 / (z * z);
  return q * (1.0 - q * (3.0 - q * (15.0 - q * 105.0)));
}

}  // namespace

double LogNormalCdf(double z, double* d_z) {
  if (z >= kTailStart) {
    const double cdf = 0.5 * std::erfc(-z / std::numbers::sqrt2);
    if (d_z != nullptr) *d_z = std::exp(LogNormalPdf(z)) / cdf;
    return std::log(cdf);
  }
  const double mills = TailMills(z);
  if (d_z != nullptr) *d_z = 1.0 / mills;
  return LogNormalPdf(z) + std::log(mills);
}

double LogExpectedImprovement(double mean, double sd, double best, double* d_mean, double* d_sd) {
  const double z = (best - mean) / sd;
  double log_h, cdf_over_h, pdf_over_h;  // h = z Phi(z) + phi(z)
  if (z >= kTailStart) {
    const double cdf = 0.5 * std::erfc(-z / std::numbers::sqrt2);
    const double pdf = std::exp(LogNormalPdf(z));
    const double h = z * cdf + pdf;
    log_h = std::log(h);
    cdf_over_h = cdf / h;
    pdf_over_h = pdf / h;
  } else {
    const double u = TailEiFactor(z);
    log_h = LogNormalPdf(z) + std::log(u);
    cdf_over_h = TailMills(z) / u;
    pdf_over_h = 1.0 / u;
  }
  if (d_mean != nullptr) *d_mean = -cdf_over_h / sd;
  if (d_sd != nullptr) *d_sd = pdf_over_h / sd;
  return std::log(sd) + log_h;
}

// ---- Surrogate ------------------------------------------------------------------------------

ConstrainedSurrogate::ConstrainedSurrogate(int dimension, int num_constraints) : f_(dimension) {
  g_.assign(static_cast<std::size_t>(num_constraints), GaussianProcess(dimension));
}

int ConstrainedSurrogate::Fit(const Mat& U, const Vec& f, const Mat& G,
                              std::optional<double> incumbent, bool restart, Rng* rng) {
  constexpr int kWarmEvaluations = 3, kRestartEvaluations = 10;
  const int d = f_.dimension();
  incumbent_ = incumbent;
  int evaluations = 0;
  auto fit = [&](GaussianProcess* gp, const Vec& y) {
    gp->SetData(U, y);
    std::vector<Vec> starts;
    if (restart) {
      starts.push_back(GaussianProcess::DefaultHyperparameters(d));
      Vec t = GaussianProcess::DefaultHyperparameters(d);
      for (int i = 0; i < d; ++i) t[i] = rng->Uniform(std::log(0.05), std::log(2.0));
      starts.push_back(t);
    }
    evaluations += gp->FitHyperparameters(kWarmEvaluations, starts, kRestartEvaluations);
  };
  fit(&f_, f);
  for (std::size_t j = 0; j < g_.size(); ++j) fit(&g_[j], G.col(static_cast<Eigen::Index>(j)));
  return evaluations;
}

namespace {

// sd = sqrt(max(var, 1e-10 std^2)) and d sd / du (0 where the floor is active).
double FlooredSd(const GaussianProcess& gp, const GaussianProcess::Prediction& p, Vec* d_sd) {
  const double floor = 1e-10 * gp.output_std() * gp.output_std();
  if (p.variance <= floor) {
    if (d_sd != nullptr) d_sd->setZero(gp.dimension());
    return std::sqrt(floor);
  }
  const double sd = std::sqrt(p.variance);
  if (d_sd != nullptr) *d_sd = p.d_variance / (2.0 * sd);
  return sd;
}

}  // namespace

double ConstrainedSurrogate::LogAcquisition(const Vec& u, Vec* grad) const {
  const bool with_gradient = grad != nullptr;
  double total = 0.0;
  Vec d_sd;
  if (with_gradient) grad->setZero(u.size());
  if (incumbent_) {
    const auto p = f_.Predict(u, with_gradient);
    const double sd = FlooredSd(f_, p, with_gradient ? &d_sd : nullptr);
    double dm = 0.0, ds = 0.0;
    total += LogExpectedImprovement(p.mean, sd, *incumbent_, &dm, &ds);
    if (with_gradient) *grad += dm * p.d_mean + ds * d_sd;
  }
  for (const auto& gp : g_) {
    const auto p = gp.Predict(u, with_gradient);
    const double sd = FlooredSd(gp, p, with_gradient ? &d_sd : nullptr);
    const double z = -p.mean / sd;
    double dz = 0.0;
    total += LogNormalCdf(z, &dz);
    if (with_gradient) *grad += dz * (-p.d_mean / sd + p.mean / (sd * sd) * d_sd);
  }
  return total;
}

Vec ConstrainedSurrogate::LogAcquisitionBatch(const Mat& Us) const {
  // In blocks of 50 candidates: the n x block work matrices stay small (below the size where
  // every allocation maps fresh pages).
  constexpr Eigen::Index kBlock = 50;
  Vec total = Vec::Zero(Us.cols());
  Vec mean, var;
  auto sds = [](const GaussianProcess& gp, const Vec& v) {
    const double floor = 1e-10 * gp.output_std() * gp.output_std();
    return Vec(v.cwiseMax(floor).cwiseSqrt());
  };
  for (Eigen::Index c0 = 0; c0 < Us.cols(); c0 += kBlock) {
    const Eigen::Index c = std::min(kBlock, Us.cols() - c0);
    const Mat block = Us.middleCols(c0, c);
    if (incumbent_) {
      f_.PredictBatch(block, &mean, &var);
      const Vec sd = sds(f_, var);
      for (Eigen::Index k = 0; k < c; ++k)
        total[c0 + k] += LogExpectedImprovement(mean[k], sd[k], *incumbent_, nullptr, nullptr);
    }
    for (const auto& gp : g_) {
      gp.PredictBatch(block, &mean, &var);
      const Vec sd = sds(gp, var);
      for (Eigen::Index k = 0; k < c; ++k) total[c0 + k] += LogNormalCdf(-mean[k] / sd[k], nullptr);
    }
  }
  return total;
}

// ---- Acquisition search, design ---------------------------------------------------------------

Vec MaximizeAcquisition(const ConstrainedSurrogate& s, const Vec& lower, const Vec& upper,
                        const Vec& center, Rng* rng) {
  constexpr int kUniform = 100, kLocal = 100, kRefined = 2, kRefineEvaluations = 20;
  const auto d = lower.size();
  const Vec width = upper - lower;
  Mat C(d, kUniform + kLocal);
  for (int c = 0; c < kUniform; ++c)
    for (Eigen::Index i = 0; i < d; ++i) C(i, c) = lower[i] + width[i] * rng->Uniform();
  for (int c = kUniform; c < kUniform + kLocal; ++c)
    C.col(c) =
        (center + (width / 6.0).cwiseProduct(rng->NormalVector(d))).cwiseMax(lower).cwiseMin(upper);
  const Vec screened = s.LogAcquisitionBatch(C);
  std::vector<int> order(static_cast<std::size_t>(C.cols()));
  std::iota(order.begin(), order.end(), 0);
  auto better = [&](int a, int b) {
    // NaN last; ties by index (deterministic).
    const double va =
        std::isnan(screened[a]) ? -std::numeric_limits<double>::infinity() : screened[a];
    const double vb =
        std::isnan(screened[b]) ? -std::numeric_limits<double>::infinity() : screened[b];
    return va > vb || (va == vb && a < b);
  };
  std::partial_sort(order.begin(), order.begin() + kRefined, order.end(), better);

  const SmoothFunction negative = [&s](const Vec& u, Vec* grad) {
    const double v = s.LogAcquisition(u, grad);
    *grad = -*grad;
    return -v;
  };
  BoxMinimizerOptions o;
  o.max_evaluations = kRefineEvaluations;
  o.first_step = 0.1 * width.maxCoeff();
  o.gradient_tolerance = 1e-8;
  Vec best = C.col(order[0]);
  double best_value = -screened[order[0]];
  for (int k = 0; k < kRefined; ++k) {
    const BoxMinimum m =
        MinimizeInBox(negative, C.col(order[static_cast<std::size_t>(k)]), lower, upper, o);
    if (m.value < best_value) {
      best_value = m.value;
      best = m.x;
    }
  }
  return best;
}

Mat LatinHypercube(const Vec& lower, const Vec& upper, int count, Rng* rng) {
  const auto d = lower.size();
  Mat P(d, count);
  std::vector<int> perm(static_cast<std::size_t>(count));
  for (Eigen::Index i = 0; i < d; ++i) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int k = count - 1; k > 0; --k)
      std::swap(perm[static_cast<std::size_t>(k)],
                perm[static_cast<std::size_t>(rng->Index(static_cast<std::uint64_t>(k + 1)))]);
    for (int k = 0; k < count; ++k)
      P(i, k) = lower[i] + (upper[i] - lower[i]) *
                               (perm[static_cast<std::size_t>(k)] + rng->Uniform()) / count;
  }
  return P;
}

// ---- Optimizer ------------------------------------------------------------------------------

namespace {

// The training data from the History (see the file comment for non-finite values).
struct TrainingData {
  Mat U;  // d x n
  Vec f;
  Mat G;  // n x m
};

TrainingData MakeTrainingData(const History& h, const Vec& lower, const Vec& range, int m) {
  const int n = h.size();
  const auto d = lower.size();
  TrainingData t;
  t.U.resize(d, n);
  t.f.resize(n);
  t.G.resize(n, m);
  for (int a = 0; a < n; ++a) {
    const auto& e = h.entries[static_cast<std::size_t>(a)];
    t.U.col(a) = ((e.x - lower).array() / range.array()).matrix();
    t.f[a] = e.f;
    for (int j = 0; j < m; ++j) t.G(a, j) = e.g[j];
  }
  auto finite_max = [](const auto& v, double fallback) {
    double out = -std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < v.size(); ++k)
      if (std::isfinite(v[k])) out = std::max(out, v[k]);
    return std::isfinite(out) ? out : fallback;
  };
  const double f_worst = finite_max(t.f, 0.0);
  for (int a = 0; a < n; ++a)
    if (!std::isfinite(t.f[a])) t.f[a] = f_worst;
  for (int j = 0; j < m; ++j) {
    auto col = t.G.col(j);
    double sum = 0.0, sum2 = 0.0;
    int finite = 0;
    for (int a = 0; a < n; ++a)
      if (std::isfinite(col[a])) {
        sum += col[a];
        sum2 += col[a] * col[a];
        ++finite;
      }
    const double sd =
        finite >= 2 ? std::sqrt(std::max(0.0, sum2 / finite - (sum / finite) * (sum / finite)))
                    : 1.0;
    const double replacement = std::max(0.0, finite_max(col, 0.0)) + (sd > 0.0 ? sd : 1.0);
    for (int a = 0; a < n; ++a)
      if (!std::isfinite(col[a])) col[a] = replacement;
  }
  return t;
}

}  // namespace

Result BayesianOptimizer::Minimize(Problem& problem, const Vec& x0, const Options& options,
                                   History* history) {
  const std::string algo = name();
  model_seconds_ = 0.0;
  model_iterations_ = 0;
  if (std::string bad = ValidateRun(problem, x0, options); !bad.empty())
    return InvalidRunResult(algo, std::move(bad), options);
  History own;
  History* h = history != nullptr ? history : &own;
  BudgetedEvaluator ledger(&problem, options, h);
  const Vec lower = problem.lower();
  const Vec range = problem.upper() - lower;
  const int d = problem.dimension();
  const int m = problem.num_constraints();
  auto to_unit = [&](const Vec& x) { return Vec(((x - lower).array() / range.array()).matrix()); };
  auto to_x = [&](const Vec& u) {
    return Vec((lower + range.cwiseProduct(u)).cwiseMax(lower).cwiseMin(problem.upper()));
  };
  auto stop_reached = [&] {
    return options.stop_value && ledger.any_feasible() &&
           ledger.best_feasible().f <= *options.stop_value;
  };
  auto done = [&]() -> std::optional<Result> {
    if (stop_reached())
      return ledger.MakeResult(algo, Status::kConverged,
                               fmt::format("stop value {} reached", *options.stop_value));
    if (ledger.exhausted())
      return ledger.MakeResult(algo, Status::kBudgetExhausted,
                               fmt::format("budget of {} evaluations spent", ledger.budget()));
    return std::nullopt;
  };
  // Incumbent: best feasible entry, else the least total violation (first on ties).
  auto incumbent = [&]() -> const HistoryEntry& {
    if (ledger.any_feasible()) return ledger.best_feasible();
    std::size_t best = 0;
    double v_best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < h->entries.size(); ++a) {
      const double v = TotalViolation({h->entries[a].f, h->entries[a].g});
      if (v < v_best) {
        v_best = v;
        best = a;
      }
    }
    return h->entries[best];
  };

  Rng rng(options.seed);
  try {
    ledger.Evaluate(x0);
    if (auto r = done()) return *r;

    // Initial design in the initial trust region around x0.
    double half = std::clamp(options.initial_step.value_or(0.2), 0.01, 0.5);
    const Vec u0 = to_unit(h->entries.front().x);
    const int n_init = std::min(2 * d, (options.budget - 1) / 4);
    const Mat design = LatinHypercube((u0.array() - half).max(0.0).matrix(),
                                      (u0.array() + half).min(1.0).matrix(), n_init, &rng);
    for (int k = 0; k < n_init; ++k) {
      ledger.Evaluate(to_x(design.col(k)));
      if (auto r = done()) return *r;
    }

    // Model iterations.
    ConstrainedSurrogate surrogate(d, m);
    const int tau_fail = std::max(4, d);
    int restart_size = 0;  // points at the last restarted fit
    int successes = 0, failures = 0;
    while (true) {
      const bool had_feasible = ledger.any_feasible();
      const HistoryEntry& inc = incumbent();
      const double inc_f = inc.f;
      const double inc_violation = TotalViolation({inc.f, inc.g});
      const Vec center = to_unit(inc.x);

      const auto t0 = std::chrono::steady_clock::now();
      const TrainingData data = MakeTrainingData(*h, lower, range, m);
      const bool restart = h->size() >= 2 * restart_size;
      if (restart) restart_size = h->size();
      surrogate.Fit(data.U, data.f, data.G,
                    had_feasible ? std::optional<double>(inc_f) : std::nullopt, restart, &rng);
      const Vec lo = (center.array() - half).max(0.0).matrix();
      const Vec hi = (center.array() + half).min(1.0).matrix();
      const Vec u_next = MaximizeAcquisition(surrogate, lo, hi, center, &rng);
      model_seconds_ +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++model_iterations_;

      const HistoryEntry* e = ledger.Evaluate(to_x(u_next));
      const bool success =
          had_feasible ? e->feasible && e->f < inc_f - 1e-3 * std::abs(inc_f)
                       : e->feasible || TotalViolation({e->f, e->g}) < inc_violation * (1.0 - 1e-3);
      if (success) {
        failures = 0;
        if (++successes >= 3) {
          half = std::min(2.0 * half, 0.5);
          successes = 0;
        }
      } else {
        successes = 0;
        if (++failures >= tau_fail) {
          half = std::max(0.5 * half, 0.01);
          failures = 0;
        }
      }
      if (auto r = done()) return *r;
    }
  } catch (const std::exception& ex) {
    return ledger.MakeResult(algo, Status::kFailed,
                             fmt::format("stopped by an error: {}", ex.what()));
  }
}

}  // namespace wbmo::optim
