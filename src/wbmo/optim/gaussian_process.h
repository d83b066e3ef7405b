// Gaussian-process regression for the Bayesian optimizer (Rasmussen & Williams, "Gaussian
// Processes for Machine Learning", 2006, ch. 2 and 5).
//
// Model. y_a = h(u_a) + eps_a, h ~ GP(0, k), eps_a ~ N(0, sn2), on standardized outputs
// y = (raw - mean) / std (mean and std of the training outputs, computed inside SetData; std = 1
// when the outputs are constant). Inputs u are expected in the unit box [0, 1]^d (the caller
// normalizes; the hyperparameter bounds below assume it).
//
// Kernel: Matern 5/2 with automatic relevance determination,
//   k(u, v) = sf2 (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r),  r^2 = sum_i (u_i - v_i)^2 / l_i^2.
// Hyperparameters theta = [log l_1 .. log l_d, log sf2, log sn2] (size d + 2), optimized in
// log space inside the box
//   l_i in [0.005, 20]   (from a fifth of the smallest trust region the optimizer uses, to a
//                         variable that does not matter across the unit box),
//   sf2 in [0.05, 20]    (around the unit variance of standardized outputs),
//   sn2 in [1e-6, 0.5]   (the lower bound keeps K well conditioned; roll-outs are
//                         deterministic, so noise only absorbs model misfit and kinks).
//
// Posterior (latent h, without the noise), with K = k(U, U) + sn2 I = L L^T, alpha = K^-1 y,
// k_* = k(U, u):  mean = k_*^T alpha,  var = sf2 - |L^-1 k_*|^2  (clamped at >= 0), returned in
// raw output units (mean * std + mean_y, var * std^2), with gradients w.r.t. u.
//
// Log marginal likelihood (R&W Eq. 2.30) and its gradient (Eq. 5.9):
//   log p(y | theta) = -y^T alpha / 2 - sum_a log L_aa - n log(2 pi) / 2,
//   d/dtheta_k = tr((alpha alpha^T - K^-1) dK/dtheta_k) / 2,
// dK/dlog l_i = sf2 (5/3) (1 + sqrt5 r) exp(-sqrt5 r) (u_i - v_i)^2 / l_i^2,
// dK/dlog sf2 = K - sn2 I,  dK/dlog sn2 = sn2 I.
// Cholesky: Eigen LLT; when it fails (K not numerically positive definite) the diagonal gets a
// jitter of 1e-10 sf2, multiplied by 10 until LLT succeeds, at most 1e-2 sf2; beyond that the
// factorization has failed: the likelihood is then -inf, and SetData / SetHyperparameters throw
// wbmo::Error.
#pragma once

#include <vector>

#include <Eigen/Cholesky>

#include "wbmo/common/types.h"

namespace wbmo::optim {

class GaussianProcess {
 public:
  explicit GaussianProcess(int dimension);

  int dimension() const { return d_; }
  int size() const { return static_cast<int>(U_.cols()); }

  // Bounds and default of theta (see the file comment); default: l = 0.5, sf2 = 1, sn2 = 1e-4.
  static Vec LowerBounds(int dimension);
  static Vec UpperBounds(int dimension);
  static Vec DefaultHyperparameters(int dimension);

  // The Matern 5/2 ARD kernel k(u, v) at theta (without noise), and optionally its gradient
  // w.r.t. theta (size d + 2; the noise component is 0): the reference form; the class builds
  // its matrices in vectorized form (tested against this one).
  static double Kernel(const Vec& u, const Vec& v, const Vec& theta, Vec* grad_theta = nullptr);

  // Training data: U (d x n, one point per column), raw outputs y (n, finite). Refactorizes with
  // the current hyperparameters. Throws wbmo::Error on bad sizes or a failed factorization.
  void SetData(const Mat& U, const Vec& y);
  // New hyperparameters (clamped into the bounds); refactorizes when data are set.
  void SetHyperparameters(const Vec& theta);
  const Vec& hyperparameters() const { return theta_; }

  // Log marginal likelihood of the standardized training outputs at theta and its gradient
  // w.r.t. theta (grad may be null). -inf when the factorization fails.
  double LogMarginalLikelihood(const Vec& theta, Vec* grad) const;

  // Maximum likelihood: MinimizeInBox on -log p from the current theta (warm start, at most
  // max_warm_evaluations likelihood evaluations) and from each of `starts` (at most
  // max_evaluations_per_start each); keeps the best and refactorizes. Returns the number of
  // likelihood evaluations.
  int FitHyperparameters(int max_warm_evaluations, const std::vector<Vec>& starts,
                         int max_evaluations_per_start);

  struct Prediction {
    double mean = 0.0;
    double variance = 0.0;
    Vec d_mean;      // d mean / du (when asked)
    Vec d_variance;  // d variance / du (when asked)
  };
  // Posterior of the latent function at u (raw output units; requires data).
  Prediction Predict(const Vec& u, bool with_gradient) const;
  // Posterior means and variances at the columns of Us (d x c), without gradients.
  void PredictBatch(const Mat& Us, Vec* mean, Vec* variance) const;

  double output_mean() const { return y_mean_; }
  double output_std() const { return y_std_; }
  // Standardized training outputs.
  const Vec& standardized_outputs() const { return y_; }

 private:
  // K (with noise) and, when M is given, the kernel's radial factor
  // sf2 (5/3) (1 + sqrt5 r) exp(-sqrt5 r) of every pair.
  void BuildCovariance(const Vec& theta, Mat* K, Mat* M) const;
  // LLT of K with the jitter rule of the file comment; false when it fails.
  static bool Factorize(Mat* K, double sf2, Eigen::LLT<Mat>* llt);
  void Refactorize();

  int d_;
  Vec theta_;
  Mat U_;  // d x n
  Vec y_;  // standardized
  double y_mean_ = 0.0;
  double y_std_ = 1.0;
  Eigen::LLT<Mat> llt_;
  Vec alpha_;
  // Work memory of the likelihood evaluations (reused: n x n allocations per evaluation cost
  // more than the arithmetic). A GaussianProcess is used from one thread at a time.
  struct Work {
    Mat S, R, K, M, W, P;
    Eigen::ArrayXXd E;
    Eigen::LLT<Mat> llt;
  };
  mutable Work work_;
};

}  // namespace wbmo::optim
