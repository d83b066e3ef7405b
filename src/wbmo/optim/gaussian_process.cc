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
  // A default-constructed Eigen::LLT leaves its status uninitialized, and copying a
  // GaussianProcess (ConstrainedSurrogate holds them in a vector) would read it: UBSan's
  // invalid enum load. Factorize a 1 x 1 identity so that every LLT has a defined state.
  llt_.compute(Mat::Identity(1, 1));
  work_.llt.compute(Mat::Identity(1, 1));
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

namespace {

// Distances r_ab = |S_a - S2_b| between the columns of S (d x n) and S2 (d x c), into R (n x c),
// through |a|^2 + |b|^2 - 2 a^T b (one matrix product), clamped at 0 against round-off.
void Distances(const Mat& S, const Mat& S2, Mat* R) {
  R->noalias() = -2.0 * S.transpose() * S2;
  R->colwise() += S.colwise().squaredNorm().transpose();
  R->rowwise() += S2.colwise().squaredNorm();
  *R = R->array().max(0.0).sqrt().matrix();
}

}  // namespace

void GaussianProcess::BuildCovariance(const Vec& theta, Mat* K, Mat* M) const {
  const Vec inv_l = (-theta.head(d_)).array().exp();
  const double sf2 = std::exp(theta[d_]);
  const double sn2 = std::exp(theta[d_ + 1]);
  Work& w = work_;
  w.S.noalias() = inv_l.asDiagonal() * U_;  // scaled inputs
  Distances(w.S, w.S, &w.R);
  w.E = (-kSqrt5 * w.R.array()).exp();
  *K = (sf2 * (1.0 + kSqrt5 * w.R.array() + 5.0 / 3.0 * w.R.array().square()) * w.E).matrix();
  if (M != nullptr) *M = (sf2 * 5.0 / 3.0 * (1.0 + kSqrt5 * w.R.array()) * w.E).matrix();
  K->diagonal().setConstant(sf2 + sn2);
  if (M != nullptr) M->diagonal().setConstant(sf2 * 5.0 / 3.0);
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
    throw Error(
        fmt::format("GaussianProcess::SetData: need a {} x n matrix of finite inputs and "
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
    throw Error(
        "GaussianProcess: the covariance matrix is not positive definite even with "
        "jitter");
  alpha_ = llt_.solve(y_);
}

double GaussianProcess::LogMarginalLikelihood(const Vec& theta, Vec* grad) const {
  const int n = size();
  Work& work = work_;
  Mat& K = work.K;
  Mat& M = work.M;
  BuildCovariance(theta, &K, grad != nullptr ? &M : nullptr);
  Eigen::LLT<Mat>& llt = work.llt;
  if (!Factorize(&K, std::exp(theta[d_]), &llt)) return -std::numeric_limits<double>::infinity();
  const Vec alpha = llt.solve(y_);
  const double log_det_half = llt.matrixLLT().diagonal().array().log().sum();
  const double lml =
      -0.5 * y_.dot(alpha) - log_det_half - 0.5 * n * std::log(2.0 * std::numbers::pi);
  if (grad == nullptr) return lml;

  // W = alpha alpha^T - K^-1; dlml/dtheta_k = tr(W dK/dtheta_k) / 2 = sum(W .* dK) / 2.
  Mat& W = work.W;
  W.setIdentity(n, n);
  llt.solveInPlace(W);
  W *= -1.0;
  W.noalias() += alpha * alpha.transpose();
  const double sf2 = std::exp(theta[d_]);
  const double sn2 = std::exp(theta[d_ + 1]);
  // Length scales: sum_ab (W .* M)_ab (u_ia - u_ib)^2 / 2 / l_i^2
  //   = (sum_a u_ia^2 rowsum_a(W .* M) - sum_a u_ia (U (W .* M))_ia) / l_i^2.
  Mat& WM = work.M;  // M is not needed after this
  WM.array() *= W.array();
  const Vec rowsum = WM.rowwise().sum();
  work.P.noalias() = U_ * WM;
  const Mat& P = work.P;
  const Vec inv_l2 = (-2.0 * theta.head(d_)).array().exp();
  grad->resize(d_ + 2);
  grad->head(d_) = (U_.array().square().matrix() * rowsum - U_.cwiseProduct(P).rowwise().sum())
                       .cwiseProduct(inv_l2);
  // dK/dlog sf2 = the noise-free kernel (K may carry jitter on its diagonal: use sf2 there).
  (*grad)[d_] =
      0.5 * (W.cwiseProduct(K).sum() - W.diagonal().dot(K.diagonal()) + sf2 * W.diagonal().sum());
  (*grad)[d_ + 1] = 0.5 * sn2 * W.diagonal().sum();
  return lml;
}

int GaussianProcess::FitHyperparameters(int max_warm_evaluations, const std::vector<Vec>& starts,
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
  o.first_step = 0.5;
  o.value_tolerance = 1e-8;
  o.gradient_tolerance = 1e-5;
  o.max_evaluations = max_warm_evaluations;
  BoxMinimum best = MinimizeInBox(negative, theta_, lo, hi, o);
  int evaluations = best.evaluations;
  o.max_evaluations = max_evaluations_per_start;
  for (const Vec& s : starts) {
    BoxMinimum m = MinimizeInBox(negative, s, lo, hi, o);
    evaluations += m.evaluations;
    if (m.value < best.value) best = std::move(m);
  }
  if (std::isfinite(best.value)) SetHyperparameters(best.x);
  return evaluations;
}

GaussianProcess::Prediction GaussianProcess::Predict(const Vec& u, bool with_gradient) const {
  const Vec inv_l2 = (-2.0 * theta_.head(d_)).array().exp();
  const double sf2 = std::exp(theta_[d_]);
  const Mat D = (-U_).colwise() + u;  // d x n: u - u_a
  const Vec r = (inv_l2.transpose() * D.array().square().matrix()).transpose().cwiseSqrt();
  const Eigen::ArrayXd E = (-kSqrt5 * r.array()).exp();
  const Vec ks = (sf2 * (1.0 + kSqrt5 * r.array() + 5.0 / 3.0 * r.array().square()) * E).matrix();
  const Vec w = llt_.matrixL().solve(ks);
  Prediction p;
  const double var_s = std::max(0.0, sf2 - w.squaredNorm());
  p.mean = y_mean_ + y_std_ * ks.dot(alpha_);
  p.variance = y_std_ * y_std_ * var_s;
  if (with_gradient) {
    // d k(u, u_a) / du = -sf2 (5/3) (1 + sqrt5 r) exp(-sqrt5 r) (u - u_a) ./ l^2.
    const Vec radial = (-sf2 * 5.0 / 3.0 * (1.0 + kSqrt5 * r.array()) * E).matrix();
    const Vec v = llt_.matrixU().solve(w);  // K^-1 k_*
    p.d_mean = y_std_ * inv_l2.cwiseProduct(D * radial.cwiseProduct(alpha_));
    p.d_variance = -2.0 * y_std_ * y_std_ * inv_l2.cwiseProduct(D * radial.cwiseProduct(v));
  }
  return p;
}

void GaussianProcess::PredictBatch(const Mat& Us, Vec* mean, Vec* variance) const {
  const Vec inv_l = (-theta_.head(d_)).array().exp();
  const double sf2 = std::exp(theta_[d_]);
  Mat R;  // n x c
  Distances(inv_l.asDiagonal() * U_, inv_l.asDiagonal() * Us, &R);
  Mat Ks = (sf2 * (1.0 + kSqrt5 * R.array() + 5.0 / 3.0 * R.array().square()) *
            (-kSqrt5 * R.array()).exp())
               .matrix();
  *mean = ((Ks.transpose() * alpha_).array() * y_std_ + y_mean_).matrix();
  llt_.matrixL().solveInPlace(Ks);
  *variance =
      ((sf2 - Ks.colwise().squaredNorm().transpose().array()).max(0.0) * y_std_ * y_std_).matrix();
}

}  // namespace wbmo::optim
