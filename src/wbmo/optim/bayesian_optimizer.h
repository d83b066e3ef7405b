// Constrained Bayesian optimization ("bo"): Gaussian-process models of f and of every g_j,
// expected improvement weighted by the probability of feasibility (Schonlau, Welch & Jones
// 1998; Gardner et al., ICML 2014; Gelbart, Snoek & Adams, UAI 2014), maximized inside a trust
// region around the incumbent (Eriksson et al., TuRBO, NeurIPS 2019; Eriksson & Poloczek,
// SCBO, AISTATS 2021).
//
// Coordinates: u = (x - lower) ./ (upper - lower) in [0, 1]^d; the GPs (gaussian_process.h)
// see u, the Problem sees x.
//
// One run:
//  1. x0 (History entry 0, as for every optimizer).
//  2. Initial design: n_init = min(2 d, (K - 1) / 4) points of a seeded Latin hypercube in the
//     initial trust region (x0 +- h0 in u, cut by the box). 2 d is TuRBO's initial design; the
//     cap leaves at least three quarters of a small budget to the model. The design is local
//     because the method is a local improvement of a demonstration that is usually feasible:
//     the test problems g06, g07, g09, g10 and the lift-box task have small feasible sets near
//     their start points, so a design over the whole box would mostly sample infeasible points.
//  3. Each further iteration: fit the models on every evaluation so far, maximize the
//     acquisition inside the trust region, evaluate the maximizer, update the trust region.
//  Stops on budget or stop_value (Status::kConverged); never throws.
//
// Models. One GP for f and one per constraint, all on every evaluated point (infeasible points
// tell the f model about f, and the g models need both sides of g_j = 0). Non-finite values
// (unsafe evaluations) are replaced before fitting: f by the largest finite f seen, g_j by
// max(0, largest finite g_j seen) + std(finite g_j) (std = 1 with fewer than two finite values),
// so an unsafe point reads as bad and infeasible without a value of its own. Hyperparameters by
// maximum likelihood every iteration: warm start from the previous fit with at most 3
// likelihood evaluations (the data change by one point per iteration); on the first fit and
// whenever the number of points has doubled since the last such fit, also from the default and
// one seeded random hyperparameter vector (at most 10 evaluations each; a fit costs ~n^3, so
// the doubling schedule costs about as much as one restart at the final n). These caps come from
// the cost target, the model work of one iteration << one 0.1 s roll-out: a likelihood
// evaluation with gradient costs ~0.4 ms at n = 100, and there are m + 1 = 10 GPs. Measured on
// one core (d = 10, m = 9): ~18 ms for the iteration at n = 100, ~8 ms per iteration on average
// over a K = 100 run (BM_Bo_* in bench/optim_bench.cc).
//
// Acquisition (maximized as a logarithm, which keeps its gradient informative where EI and the
// probabilities underflow; Ament et al., "LogEI", NeurIPS 2023):
//   log a(u) = log EI(u) + sum_j log P(g_j(u) <= 0),
//   EI = s (z Phi(z) + phi(z)), z = (f_best - mu_f) / s,  P(g_j <= 0) = Phi(-mu_j / s_j),
// f_best = best feasible f so far. Without a feasible point the EI factor is dropped (maximize
// the probability of feasibility alone). Posterior standard deviations are floored at
// 1e-5 * output std (variances at 1e-10, standardized).
//
// Maximization (MaximizeAcquisition): 100 seeded uniform candidates in the trust region and 100
// Gaussian perturbations (sd = h / 3 per coordinate) of the incumbent, screened by value; the 2
// best refined by MinimizeInBox (projected L-BFGS, analytic gradient, <= 20 evaluations each)
// inside the trust region.
//
// Trust region (TuRBO's rules, on the half-width h in u): centred at the incumbent (best
// feasible point; the least-violation point while none is feasible), h0 = Options::initial_step
// (default 0.2, an edge of 0.4: half of TuRBO's initial edge 0.8, because the start is a good,
// feasible point to improve, not a random one), 0.01 <= h <= 0.5 (0.5: the whole box). Success:
// a new best feasible f lower by more than 1e-3 |f_best|, or the first feasible point, or, while
// none is feasible, a total violation lower by 1e-3 of the best. tau_s = 3 successes in a row
// double h, tau_f = max(4, d) failures in a row halve it (counters reset on change; no restarts:
// one run is one local search).
//
// Determinism: every draw comes from one Rng seeded by Options::seed.
#pragma once

#include <optional>
#include <vector>

#include "wbmo/common/rng.h"
#include "wbmo/optim/gaussian_process.h"
#include "wbmo/optim/optimizer.h"

namespace wbmo::optim {

// log(EI) of a minimization with incumbent `best` for a posterior N(mean, sd^2), sd > 0,
// computed without underflow (asymptotic series for z < -20), with its derivatives w.r.t. mean
// and sd (may be null).
double LogExpectedImprovement(double mean, double sd, double best, double* d_mean, double* d_sd);
// log Phi(z) without underflow and its derivative (may be null).
double LogNormalCdf(double z, double* d_z);

// The GP models of one iteration and the acquisition on them (see the file comment).
class ConstrainedSurrogate {
 public:
  ConstrainedSurrogate(int dimension, int num_constraints);

  // U: d x n inputs in [0, 1]^d; f: n; G: n x m; all finite. `incumbent`: best feasible f
  // (nullopt: none yet). Sets the data and fits the hyperparameters from the previous fit, and,
  // with `restart`, also from the default and one random vector. Returns the likelihood
  // evaluations made.
  int Fit(const Mat& U, const Vec& f, const Mat& G, std::optional<double> incumbent, bool restart,
          Rng* rng);

  // log a(u) and its gradient w.r.t. u (grad may be null).
  double LogAcquisition(const Vec& u, Vec* grad) const;
  // log a at the columns of Us (d x c).
  Vec LogAcquisitionBatch(const Mat& Us) const;

  const GaussianProcess& objective() const { return f_; }
  const std::vector<GaussianProcess>& constraints() const { return g_; }

 private:
  GaussianProcess f_;
  std::vector<GaussianProcess> g_;
  std::optional<double> incumbent_;
};

// Maximizer of s.LogAcquisition inside [lower, upper] (a sub-box of [0, 1]^d) by the
// multi-start search of the file comment, perturbing around `center`.
Vec MaximizeAcquisition(const ConstrainedSurrogate& s, const Vec& lower, const Vec& upper,
                        const Vec& center, Rng* rng);

// A seeded Latin hypercube of `count` points in [lower, upper] (one column per point): each
// coordinate's range cut into `count` equal strata, one uniform draw per stratum, strata
// permuted independently per coordinate.
Mat LatinHypercube(const Vec& lower, const Vec& upper, int count, Rng* rng);

class BayesianOptimizer : public Optimizer {
 public:
  std::string name() const override { return "bo"; }
  Result Minimize(Problem& problem, const Vec& x0, const Options& options,
                  History* history = nullptr) override;

  // Seconds spent in model fitting and acquisition maximization in the last Minimize, and the
  // number of model iterations (for the cost measurements).
  double model_seconds() const { return model_seconds_; }
  int model_iterations() const { return model_iterations_; }

 private:
  double model_seconds_ = 0.0;
  int model_iterations_ = 0;
};

}  // namespace wbmo::optim
