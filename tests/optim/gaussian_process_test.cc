#include "wbmo/optim/gaussian_process.h"

#include <cmath>

#include <gtest/gtest.h>

#include "wbmo/common/rng.h"
#include "wbmo/optim/box_minimizer.h"

namespace wbmo::optim {
namespace {

// theta with every length scale l, signal variance sf2, noise variance sn2.
Vec Theta(int d, double l, double sf2, double sn2) {
  Vec t(d + 2);
  t.head(d).setConstant(std::log(l));
  t[d] = std::log(sf2);
  t[d + 1] = std::log(sn2);
  return t;
}

double Matern52(double r) {
  return (1.0 + std::sqrt(5.0) * r + 5.0 * r * r / 3.0) * std::exp(-std::sqrt(5.0) * r);
}

// Random inputs in the unit box (d x n) and a smooth output.
struct Data {
  Mat U;
  Vec y;
};
Data RandomData(int d, int n, std::uint64_t seed) {
  Rng rng(seed);
  Data out{Mat(d, n), Vec(n)};
  for (int a = 0; a < n; ++a) {
    for (int i = 0; i < d; ++i) out.U(i, a) = rng.Uniform();
    out.y[a] = 3.0 + std::sin(4.0 * out.U(0, a)) + out.U.col(a).squaredNorm() + 0.1 * rng.Normal();
  }
  return out;
}

TEST(GaussianProcess, OnePointPosteriorByHand) {
  // n = 1, raw y = 5: standardized y = 0 (std = 1), so the mean is 5 everywhere, and
  // var(u) = sf2 - k(u, u1)^2 / (sf2 + sn2).
  const int d = 2;
  GaussianProcess gp(d);
  const double l = 0.3, sf2 = 2.0, sn2 = 1e-4;
  gp.SetHyperparameters(Theta(d, l, sf2, sn2));
  Mat U(d, 1);
  U << 0.2, 0.4;
  gp.SetData(U, Vec::Constant(1, 5.0));
  Vec u(d);
  u << 0.5, 0.3;
  const double r = (u - U.col(0)).norm() / l;
  const double k = sf2 * Matern52(r);
  const auto p = gp.Predict(u, false);
  EXPECT_NEAR(p.mean, 5.0, 1e-12);
  EXPECT_NEAR(p.variance, sf2 - k * k / (sf2 + sn2), 1e-12);
}

TEST(GaussianProcess, TwoPointPosteriorByHand) {
  // y = (1, 3): mean 2, std 1, standardized (-1, 1). K = [[s, c], [c, s]] with s = sf2 + sn2,
  // c = k(u1, u2). At u: mean = 2 + k^T K^-1 (-1, 1), var = sf2 - k^T K^-1 k.
  const int d = 1;
  GaussianProcess gp(d);
  const double l = 0.4, sf2 = 1.5, sn2 = 1e-3;
  gp.SetHyperparameters(Theta(d, l, sf2, sn2));
  Mat U(1, 2);
  U << 0.1, 0.6;
  Vec y(2);
  y << 1.0, 3.0;
  gp.SetData(U, y);
  const double u = 0.3;
  const double c = sf2 * Matern52(0.5 / l);
  const double k1 = sf2 * Matern52(0.2 / l), k2 = sf2 * Matern52(0.3 / l);
  const double s = sf2 + sn2;
  const double det = s * s - c * c;
  // K^-1 = [[s, -c], [-c, s]] / det.
  const double a1 = (s * -1.0 - c * 1.0) / det, a2 = (-c * -1.0 + s * 1.0) / det;
  const double mean = 2.0 + k1 * a1 + k2 * a2;
  const double var = sf2 - (s * k1 * k1 - 2.0 * c * k1 * k2 + s * k2 * k2) / det;
  const auto p = gp.Predict(Vec::Constant(1, u), false);
  EXPECT_NEAR(p.mean, mean, 1e-12);
  EXPECT_NEAR(p.variance, var, 1e-12);
}

TEST(GaussianProcess, InterpolatesWithoutNoise) {
  const int d = 3;
  const Data data = RandomData(d, 12, 3);
  GaussianProcess gp(d);
  gp.SetHyperparameters(Theta(d, 0.4, 1.0, 1e-6));
  gp.SetData(data.U, data.y);
  for (int a = 0; a < 12; ++a) {
    const auto p = gp.Predict(data.U.col(a), false);
    EXPECT_NEAR(p.mean, data.y[a], 1e-4 * gp.output_std());
    EXPECT_LT(p.variance, 1e-4 * gp.output_std() * gp.output_std());
  }
  // Far from the data the variance returns to the prior's sf2 (raw units).
  const auto far = gp.Predict(Vec::Constant(d, 50.0), false);
  EXPECT_NEAR(far.variance, gp.output_std() * gp.output_std(), 1e-9);
}

// The vectorized covariance agrees with Kernel(): the one-point posterior variance at u is
// sf2 - k(u, u1)^2 / (sf2 + sn2) with k from Kernel().
TEST(GaussianProcess, CovarianceMatchesReferenceKernel) {
  const int d = 3;
  Rng rng(4);
  Vec theta = Theta(d, 0.3, 1.7, 1e-3);
  for (int i = 0; i < d; ++i) theta[i] += 0.5 * rng.Normal();
  GaussianProcess gp(d);
  gp.SetHyperparameters(theta);
  const Vec u1 = Vec::NullaryExpr(d, [&] { return rng.Uniform(); });
  gp.SetData(u1, Vec::Constant(1, 2.0));
  for (int trial = 0; trial < 5; ++trial) {
    const Vec u = Vec::NullaryExpr(d, [&] { return rng.Uniform(); });
    const double k = GaussianProcess::Kernel(u, u1, theta);
    EXPECT_NEAR(gp.Predict(u, false).variance, 1.7 - k * k / (1.7 + 1e-3), 1e-12);
  }
}

TEST(GaussianProcess, BatchPredictionMatchesSinglePoints) {
  const int d = 4;
  const Data data = RandomData(d, 20, 5);
  GaussianProcess gp(d);
  gp.SetData(data.U, data.y);
  const Data query = RandomData(d, 7, 6);
  Vec mean, var;
  gp.PredictBatch(query.U, &mean, &var);
  for (int c = 0; c < 7; ++c) {
    const auto p = gp.Predict(query.U.col(c), false);
    EXPECT_NEAR(mean[c], p.mean, 1e-12);
    EXPECT_NEAR(var[c], p.variance, 1e-12);
  }
}

// Central differences with step h: error O(h^2) for smooth functions.
TEST(GaussianProcess, KernelGradientMatchesFiniteDifferences) {
  const int d = 3;
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec u = Vec::NullaryExpr(d, [&] { return rng.Uniform(); });
    const Vec v = Vec::NullaryExpr(d, [&] { return rng.Uniform(); });
    Vec theta = Theta(d, 0.5, 1.3, 1e-3);
    for (int i = 0; i < d; ++i) theta[i] += 0.5 * rng.Normal();
    Vec grad;
    GaussianProcess::Kernel(u, v, theta, &grad);
    const double h = 1e-6;
    for (int k = 0; k < d + 2; ++k) {
      Vec tp = theta, tm = theta;
      tp[k] += h;
      tm[k] -= h;
      const double fd =
          (GaussianProcess::Kernel(u, v, tp) - GaussianProcess::Kernel(u, v, tm)) / (2 * h);
      EXPECT_NEAR(grad[k], fd, 1e-7) << "component " << k;
    }
  }
}

TEST(GaussianProcess, LogLikelihoodGradientMatchesFiniteDifferences) {
  const int d = 3;
  const Data data = RandomData(d, 25, 7);
  GaussianProcess gp(d);
  gp.SetData(data.U, data.y);
  Rng rng(13);
  for (int trial = 0; trial < 4; ++trial) {
    Vec theta = Theta(d, 0.4, 1.0, 1e-2);
    for (int k = 0; k < d + 2; ++k) theta[k] += 0.4 * rng.Normal();
    Vec grad;
    const double lml = gp.LogMarginalLikelihood(theta, &grad);
    ASSERT_TRUE(std::isfinite(lml));
    const double h = 1e-5;
    for (int k = 0; k < d + 2; ++k) {
      Vec tp = theta, tm = theta;
      tp[k] += h;
      tm[k] -= h;
      const double fd =
          (gp.LogMarginalLikelihood(tp, nullptr) - gp.LogMarginalLikelihood(tm, nullptr)) / (2 * h);
      EXPECT_NEAR(grad[k], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "component " << k;
    }
  }
}

TEST(GaussianProcess, PosteriorGradientsMatchFiniteDifferences) {
  const int d = 4;
  const Data data = RandomData(d, 30, 9);
  GaussianProcess gp(d);
  Vec theta = Theta(d, 0.35, 1.2, 1e-4);
  theta[1] = std::log(0.8);
  gp.SetHyperparameters(theta);
  gp.SetData(data.U, data.y);
  Rng rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec u = Vec::NullaryExpr(d, [&] { return rng.Uniform(); });
    const auto p = gp.Predict(u, true);
    const double h = 1e-6;
    for (int i = 0; i < d; ++i) {
      Vec up = u, um = u;
      up[i] += h;
      um[i] -= h;
      const auto pp = gp.Predict(up, false), pm = gp.Predict(um, false);
      EXPECT_NEAR(p.d_mean[i], (pp.mean - pm.mean) / (2 * h), 1e-6) << i;
      EXPECT_NEAR(p.d_variance[i], (pp.variance - pm.variance) / (2 * h), 1e-6) << i;
    }
  }
}

// Maximum likelihood recovers the relevant dimension: y depends on u_0 only, so the fitted
// length scale of u_1 is much longer than that of u_0, and the likelihood does not decrease.
TEST(GaussianProcess, FitFindsIrrelevantDimension) {
  const int d = 2;
  Rng rng(21);
  Mat U(d, 40);
  Vec y(40);
  for (int a = 0; a < 40; ++a) {
    U(0, a) = rng.Uniform();
    U(1, a) = rng.Uniform();
    y[a] = std::sin(6.0 * U(0, a));
  }
  GaussianProcess gp(d);
  gp.SetData(U, y);
  const double before = gp.LogMarginalLikelihood(gp.hyperparameters(), nullptr);
  gp.FitHyperparameters(100, {GaussianProcess::DefaultHyperparameters(d)}, 100);
  const Vec t = gp.hyperparameters();
  EXPECT_GT(gp.LogMarginalLikelihood(t, nullptr), before);
  EXPECT_GT(t[1] - t[0], std::log(5.0));
  EXPECT_TRUE((t.array() >= GaussianProcess::LowerBounds(d).array()).all());
  EXPECT_TRUE((t.array() <= GaussianProcess::UpperBounds(d).array()).all());
}

TEST(BoxMinimizer, RosenbrockAndActiveBound) {
  const SmoothFunction rosen = [](const Vec& x, Vec* g) {
    const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
    (*g)[0] = -2.0 * a - 400.0 * x[0] * b;
    (*g)[1] = 200.0 * b;
    return a * a + 100.0 * b * b;
  };
  BoxMinimizerOptions o;
  o.max_evaluations = 2000;
  o.value_tolerance = 0.0;
  o.gradient_tolerance = 1e-10;
  const BoxMinimum m = MinimizeInBox(rosen, Vec::Constant(2, -1.0), Vec::Constant(2, -2.0),
                                     Vec::Constant(2, 2.0), o);
  EXPECT_NEAR(m.x[0], 1.0, 1e-5);
  EXPECT_NEAR(m.x[1], 1.0, 1e-5);
  // With x0 <= 0.5 the minimum is on that bound: x = (0.5, 0.25).
  const BoxMinimum b = MinimizeInBox(rosen, Vec::Constant(2, -1.0), Vec::Constant(2, -2.0),
                                     Vec::Constant(2, 0.5), o);
  EXPECT_EQ(b.x[0], 0.5);
  EXPECT_NEAR(b.x[1], 0.25, 1e-6);
  EXPECT_LE(b.evaluations, 2000);
}

}  // namespace
}  // namespace wbmo::optim
