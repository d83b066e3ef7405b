// A small bounded quasi-Newton minimizer for smooth functions with analytic gradients: the
// inner solver of the Bayesian optimizer (GP likelihood over log-hyperparameters, acquisition
// over the unit box). Not a black-box optimizer of Problems.
//
//   minimize phi(x)  subject to  lower <= x <= upper
//
// Projected L-BFGS (memory Options::memory): at x with gradient g, variables on a bound whose
// gradient pushes outward are fixed; the direction is the L-BFGS two-loop direction on the
// remaining (free) variables, replaced by steepest descent (and the memory cleared) when it is
// not a descent direction. The step x(t) = clamp(x + t d) is accepted by the Armijo test
// phi(x(t)) <= phi(x) + 1e-4 g^T (x(t) - x), halving t from 1 (the first step is scaled to
// move at most Options::first_step in the inf-norm). A curvature pair (s, y) enters the memory
// only when s^T y > 1e-10 |s| |y|. Stops after max_evaluations function evaluations, when the
// projected gradient's inf-norm is <= gradient_tolerance, when the relative decrease of phi in
// one step is <= value_tolerance, or when no step decreases phi.
#pragma once

#include <functional>

#include "wbmo/common/types.h"

namespace wbmo::optim {

struct BoxMinimizerOptions {
  int max_evaluations = 100;
  int memory = 6;
  double gradient_tolerance = 1e-6;
  double value_tolerance = 1e-10;
  double first_step = 0.1;
};

struct BoxMinimum {
  Vec x;
  double value = 0.0;
  int evaluations = 0;
};

// phi(x, &grad) returns the value and writes the gradient (same size as x). A non-finite value
// is treated as "worse than everything" by the line search (the step is halved).
using SmoothFunction = std::function<double(const Vec& x, Vec* grad)>;

// Minimizes phi from x0 (clamped into the box) inside [lower, upper].
BoxMinimum MinimizeInBox(const SmoothFunction& phi, const Vec& x0, const Vec& lower,
                         const Vec& upper, const BoxMinimizerOptions& options = {});

}  // namespace wbmo::optim
