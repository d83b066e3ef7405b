#include "wbmo/optim/gaussian_process.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/optim/box_minimizer.h"

namespace wbmo::optim {

namespace {

constexpr double kSqrt5 = 2.23606797749978969641;

// Matern 5/2 as a function of r: value factor (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r) and
// radial factor (5/3) (1 + sqrt5 r) exp(-sqrt5 r) (= -(dk/dr) / r, finite at r = 0).
struct Matern {
  double value;
  double radial;
};
Matern MaternOf(double r) {
  const double e = std::exp(-kSqrt5 * r);
  return {(1.0 + kSqrt5 * r + 5.0 / 3.0 * r * r) * e, 5.0 / 3.0 * (1.0 + kSqrt5 * r) * e};
}

}  // namespace

GaussianProcess::GaussianProcess(int dimension) : d_(dimension) {
  if (dimension < 1) throw Error(fmt::format("GaussianProcess: dimension {} < 1", dimension));
  theta_ = DefaultHyperparameters(dimension);
}

Vec GaussianProcess::LowerBounds(int dimension) {
  Vec lo(dimension + 2);
  lo.head(dimension).setConstant(std::log(0.005));
  lo[dimension] = std::log(0.05);
  lo[dimension + 1] = std::log(1e-6);
  return lo;
}

Vec GaussianProcess::UpperBounds(int dimension) {
  Vec hi(dimension + 2);
  hi.head(dimension).setConstant(std::log(20.0));
  hi[dimension] = std::log(20.0);
  hi[dimension + 1] = std::log(0.5);
  return hi;
}

Vec GaussianProcess::DefaultHyperparameters(int dimension) {
  Vec t(dimension + 2);
  t.head(dimension).setConstant(std::log(0.5));
  t[dimension] = 0.0;
  t[dimension + 1] = std::log(1e-4);
  return t;
}

double GaussianProcess::Kernel(const Vec& u, const Vec& v, const Vec& theta, Vec* grad_theta) {
  const auto d = u.size();
  const Vec inv_l2 = (-2.0 * theta.head(d)).array().exp();
  const Vec diff2 = (u - v).array().square();
  const double r = std::sqrt(diff2.dot(inv_l2));
  const double sf2 = std::exp(theta[d]);
  const Matern m = MaternOf(r);
  if (grad_theta != nullptr) {
    grad_theta->resize(d + 2);
    grad_theta->head(d) = sf2 * m.radial * diff2.cwiseProduct(inv_l2);
    (*grad_theta)[d] = sf2 * m.value;
    (*grad_theta)[d + 1] = 0.0;
  }
  return sf2 * m.value;
}

void GaussianProcess::BuildCovariance(const Vec& theta, Mat* K, Mat* M) const {
  const int n = size();
  const Vec inv_l = (-theta.head(d_)).array().exp();
  const double sf2 = std::exp(theta[d_]);
  const double sn2 = std::exp(theta[d_ + 1]);
  const Mat S = inv_l.asDiagonal() * U_;  // scaled inputs
  K->resize(n, n);
  if (M != nullptr) M->resize(n, n);
  for (int b = 0; b < n; ++b) {
    (*K)(b, b) = sf2 + sn2;
    if (M != nullptr) (*M)(b, b) = sf2 * 5.0 / 3.0;
    for (int a = b + 1; a < n; ++a) {
      const double r = (S.col(a) - S.col(b)).norm();
      const Matern m = MaternOf(r);
      (*K)(a, b) = (*K)(b, a) = sf2 * m.value;
      if (M != nullptr) (*M)(a, b) = (*M)(b, a) = sf2 * m.radial;
    }
  }
}

bool GaussianProcess::Factorize(Mat* K, double sf2, Eigen::LLT<Mat>* llt) {
  llt->compute(*K);
  double jitter = 1e-10 * sf2;
  while (llt->info() != Eigen::Success) {
    if (jitter > 1e-2 * sf2) return false;
    K->diagonal().array() += jitter;
    llt->compute(*K);
    jitter *= 10.0;
  }
  return true;
}

void GaussianProcess::SetData(const Mat& U, const Vec& y) {
  if (U.rows() != d_ || U.cols() != y.size() || y.size() < 1 || !U.allFinite() || !y.allFinite())
    throw Error(fmt::format("GaussianProcess::SetData: need a {} x n matrix of finite inputs and "
                            "n finite outputs, got {} x {} and {}",
                            d_, U.rows(), U.cols(), y.size()));
  U_ = U;
  y_mean_ = y.mean();
  const double var = (y.array() - y_mean_).square().mean();
  y_std_ = var > 1e-24 * std::max(1.0, y_mean_ * y_mean_) ? std::sqrt(var) : 1.0;
  y_ = (y.array() - y_mean_) / y_std_;
  Refactorize();
}

void GaussianProcess::SetHyperparameters(const Vec& theta) {
  if (theta.size() != d_ + 2 || !theta.allFinite())
    throw Error(fmt::format("GaussianProcess: need {} finite hyperparameters, got {}", d_ + 2,
                            theta.size()));
  theta_ = theta.cwiseMax(LowerBounds(d_)).cwiseMin(UpperBounds(d_));
  if (size() > 0) Refactorize();
}

void GaussianProcess::Refactorize() {
  Mat K;
  BuildCovariance(theta_, &K, nullptr);
  if (!Factorize(&K, std::exp(theta_[d_]), &llt_))
    throw Error("GaussianProcess: the covariance matrix is not positive definite even with "
                "jitter");
  alpha_ = llt_.solve(y_);
}

double GaussianProcess::LogMarginalLikelihood(const Vec& theta, Vec* grad) const {
  const int n = size();
  Mat K, M;
  BuildCovariance(theta, &K, grad != nullptr ? &M : nullptr);
  Eigen::LLT<Mat> llt;
  if (!Factorize(&K, std::exp(theta[d_]), &llt)) return -std::numeric_limits<double>::infinity();
  const Vec alpha = llt.solve(y_);
  const double log_det_half = llt.matrixLLT().diagonal().array().log().sum();
  const double lml =
      -0.5 * y_.dot(alpha) - log_det_half - 0.5 * n * std::log(2.0 * std::numbers::pi);
  if (grad == nullptr) return lml;

  // W = alpha alpha^T - K^-1; dlml/dtheta_k = tr(W dK/dtheta_k) / 2.
  Mat W = -llt.solve(Mat::Identity(n, n));
  W.noalias() += alpha * alpha.transpose();
  const double sn2 = std::exp(theta[d_ + 1]);
  const Vec inv_l2 = (-2.0 * theta.head(d_)).array().exp();
  grad->setZero(d_ + 2);
  Vec gl = Vec::Zero(d_);
  for (int b = 0; b < n; ++b)
    for (int a = b + 1; a < n; ++a) {
      const double wm = W(a, b) * M(a, b);  // off-diagonal pairs count twice, halved by the 1/2
      gl += wm * (U_.col(a) - U_.col(b)).array().square().matrix();
    }
  grad->head(d_) = gl.cwiseProduct(inv_l2);
  // dK/dlog sf2 = K - sn2 I (K here may carry jitter on the diagonal; use the kernel's own).
  double tr_sf = 0.5 * W.diagonal().sum() * std::exp(theta[d_]);
  for (int b = 0; b < n; ++b)
    for (int a = b + 1; a < n; ++a) tr_sf += W(a, b) * K(a, b);
  (*grad)[d_] = tr_sf;
  (*grad)[d_ + 1] = 0.5 * sn2 * W.diagonal().sum();
  return lml;
}

int GaussianProcess::FitHyperparameters(const std::vector<Vec>& starts,
                                        int max_evaluations_per_start) {
  if (size() < 1) throw Error("GaussianProcess::FitHyperparameters without data");
  const Vec lo = LowerBounds(d_);
  const Vec hi = UpperBounds(d_);
  const SmoothFunction negative = [this](const Vec& theta, Vec* grad) {
    const double v = LogMarginalLikelihood(theta, grad);
    *grad = -*grad;
    return -v;
  };
  BoxMinimizerOptions o;
  o.max_evaluations = max_evaluations_per_start;
  o.first_step = 0.5;
  o.value_tolerance = 1e-8;
  o.gradient_tolerance = 1e-5;
  BoxMinimum best = MinimizeInBox(negative, theta_, lo, hi, o);
  int evaluations = best.evaluations;
  for (const Vec& s : starts) {
    BoxMinimum m = MinimizeInBox(negative, s, lo, hi, o);
    evaluations += m.evaluations;
    if (m.value < best.value) best = std::move(m);
  }
  if (std::isfinite(best.value)) SetHyperparameters(best.x);
  return evaluations;
}

GaussianProcess::Prediction GaussianProcess::Predict(const Vec& u, bool with_gradient) const {
  const int n = size();
  const Vec inv_l2 = (-2.0 * theta_.head(d_)).array().exp();
  const double sf2 = std::exp(theta_[d_]);
  Vec ks(n);
  Mat dks;  // d x n: d k(u, u_a) / du
  if (with_gradient) dks.resize(d_, n);
  for (int a = 0; a < n; ++a) {
    const Vec diff = u - U_.col(a);
    const double r = std::sqrt(diff.array().square().matrix().dot(inv_l2));
    const Matern m = MaternOf(r);
    ks[a] = sf2 * m.value;
    if (with_gradient) dks.col(a) = -sf2 * m.radial * diff.cwiseProduct(inv_l2);
  }
  const Vec w = llt_.matrixL().solve(ks);
  Prediction p;
  const double var_s = std::max(0.0, sf2 - w.squaredNorm());
  p.mean = y_mean_ + y_std_ * ks.dot(alpha_);
  p.variance = y_std_ * y_std_ * var_s;
  if (with_gradient) {
    const Vec v = llt_.matrixU().solve(w);  // K^-1 k_*
    p.d_mean = y_std_ * (dks * alpha_);
    p.d_variance = -2.0 * y_std_ * y_std_ * (dks * v);
  }
  return p;
}

void GaussianProcess::PredictBatch(const Mat& Us, Vec* mean, Vec* variance) const {
  const int n = size();
  const auto c = Us.cols();
  const Vec inv_l = (-theta_.head(d_)).array().exp();
  const double sf2 = std::exp(theta_[d_]);
  const Mat S = inv_l.asDiagonal() * U_;
  const Mat Ss = inv_l.asDiagonal() * Us;
  Mat Ks(n, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (int a = 0; a < n; ++a) Ks(a, j) = sf2 * MaternOf((S.col(a) - Ss.col(j)).norm()).value;
  *mean = ((Ks.transpose() * alpha_).array() * y_std_ + y_mean_).matrix();
  llt_.matrixL().solveInPlace(Ks);
  *variance =
      ((sf2 - Ks.colwise().squaredNorm().transpose().array()).max(0.0) * y_std_ * y_std_).matrix();
}

}  // namespace wbmo::optim
