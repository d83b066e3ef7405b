#include "wbmo/optim/box_minimizer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>
#include <vector>

namespace wbmo::optim {

namespace {

// Components of g that may move: not on a bound with the gradient pushing out of the box.
Vec FreeMask(const Vec& x, const Vec& g, const Vec& lo, const Vec& hi) {
  Vec free = Vec::Ones(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if ((x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0)) free[i] = 0.0;
  return free;
}

}  // namespace

BoxMinimum MinimizeInBox(const SmoothFunction& phi, const Vec& x0, const Vec& lower,
                         const Vec& upper, const BoxMinimizerOptions& options) {
  BoxMinimum out;
  Vec x = x0.cwiseMax(lower).cwiseMin(upper);
  Vec g(x.size());
  double f = phi(x, &g);
  out.evaluations = 1;
  std::deque<std::pair<Vec, Vec>> memory;  // (s, y), newest last
  bool first = true;
  while (out.evaluations < options.max_evaluations && std::isfinite(f)) {
    const Vec free = FreeMask(x, g, lower, upper);
    const Vec pg = free.cwiseProduct(g);
    if (pg.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) break;

    // L-BFGS two-loop recursion on the free variables.
    Vec q = pg;
    std::vector<double> alpha(memory.size());
    for (std::size_t k = memory.size(); k-- > 0;) {
      const Vec s = free.cwiseProduct(memory[k].first);
      const Vec y = free.cwiseProduct(memory[k].second);
      const double sy = s.dot(y);
      alpha[k] = sy > 0.0 ? s.dot(q) / sy : 0.0;
      q -= alpha[k] * y;
    }
    if (!memory.empty()) {
      const Vec s = free.cwiseProduct(memory.back().first);
      const Vec y = free.cwiseProduct(memory.back().second);
      const double yy = y.squaredNorm();
      if (yy > 0.0 && s.dot(y) > 0.0) q *= s.dot(y) / yy;
    }
    for (std::size_t k = 0; k < memory.size(); ++k) {
      const Vec s = free.cwiseProduct(memory[k].first);
      const Vec y = free.cwiseProduct(memory[k].second);
      const double sy = s.dot(y);
      const double beta = sy > 0.0 ? y.dot(q) / sy : 0.0;
      q += (alpha[k] - beta) * s;
    }
    Vec d = -free.cwiseProduct(q);
    if (!(d.dot(g) < 0.0)) {
      memory.clear();
      d = -pg;
    }
    if (memory.empty()) {
      const double dmax = d.lpNorm<Eigen::Infinity>();
      if (first || dmax > options.first_step) d *= options.first_step / dmax;
    }
    first = false;

    // Projected backtracking line search (Armijo).
    double t = 1.0;
    bool accepted = false;
    Vec x_new, g_new(x.size());
    double f_new = f;
    while (out.evaluations < options.max_evaluations) {
      x_new = (x + t * d).cwiseMax(lower).cwiseMin(upper);
      if ((x_new - x).lpNorm<Eigen::Infinity>() == 0.0) break;
      f_new = phi(x_new, &g_new);
      ++out.evaluations;
      if (std::isfinite(f_new) && f_new <= f + 1e-4 * g.dot(x_new - x)) {
        accepted = true;
        break;
      }
      t *= 0.5;
    }
    if (!accepted) {
      if (memory.empty()) break;
      memory.clear();  // retry once more from steepest descent
      continue;
    }
    const Vec s = x_new - x;
    const Vec y = g_new - g;
    if (s.dot(y) > 1e-10 * s.norm() * y.norm()) {
      memory.emplace_back(s, y);
      if (static_cast<int>(memory.size()) > options.memory) memory.pop_front();
    }
    const double decrease = f - f_new;
    x = x_new;
    g = g_new;
    f = f_new;
    if (decrease <= options.value_tolerance * std::max(1.0, std::abs(f))) break;
  }
  out.x = std::move(x);
  out.value = f;
  return out;
}

}  // namespace wbmo::optim
