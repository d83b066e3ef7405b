// Constrained (1+1)-CMA-ES (Arnold & Hansen, "A (1+1)-CMA-ES for constrained optimisation",
// GECCO 2012), with the update rules exactly as written in ../shared/PAPER.md.
//
// Coordinates. The strategy runs in normalized coordinates u = (x - lower) ./ (upper - lower),
// so the box is [0,1]^n and sigma is relative to each variable's bound range: sigma_0 = 0.1
// (the paper's value) means initial steps of about 10% of every range. The problem never sees
// u: Ask() returns x = lower + (upper - lower) .* u.
//
// Constraints. The 2n box bounds are constraints like the m problem constraints (indices
// 0..n-1: u_i >= 0, n..2n-1: u_i <= 1, 2n + j: g_j(x) <= 0), each with its own constraint
// vector v. A bound violation is detected without evaluating the problem: Ask() updates the
// violated bounds' vectors and draws again, and such draws do not count towards the budget.
// A violation of g_j needs the problem evaluation (the roll-out decides feasibility), so those
// offspring do count. Any number of constraints is supported.
//
// State: parent u (feasible), f(parent), sigma, A (C = A A^T, A_0 = I), evolution path s (0),
// success probability P_succ (P_target at start, as in the unconstrained (1+1)-CMA-ES),
// constraint vectors v_j (0), and the f values of the last five parents (for the active
// update's "fifth-order ancestor"). A is a general matrix; every A^-1 y is an LU solve.
//
// One iteration (z ~ N(0, I), y = u + sigma A z):
//  * y infeasible (violated set J): v_j <- (1 - c_c) v_j + c_c A z, w_j = A^-1 v_j (j in J);
//    A <- A - beta / |J| sum_j v_j w_j^T / (w_j^T w_j). Nothing else changes.
//  * f(y) <= f(parent): parent <- y; P_succ <- (1 - c_P) P_succ + c_P;
//    s <- (1 - c) s + sqrt(c (2 - c)) A z; w = A^-1 s;
//    A <- sqrt(1 - c+) A + sqrt(1 - c+) / |w|^2 (sqrt(1 + c+ |w|^2 / (1 - c+)) - 1) s w^T.
//  * otherwise: P_succ <- (1 - c_P) P_succ; if f(y) > f(fifth-order ancestor) (worse; the
//    ancestor is the parent five successes back, so the test needs five recorded parents):
//    A <- sqrt(1 + c-) A + sqrt(1 + c-) / |z|^2 (sqrt(1 - c- |z|^2 / (1 + c-)) - 1) A z z^T,
//    skipped when the square root's argument is <= 0.
//  * after every feasible offspring: sigma <- sigma exp((P_succ - P_target) / (d (1 - P_target))).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "wbmo/common/rng.h"
#include "wbmo/optim/optimizer.h"

namespace wbmo::optim {

// Constants for dimension n (all in floating point: d = 1 + n/2 is not integer division).
struct CmaesConstants {
  double d;            // 1 + n/2, step-size damping
  double c;            // 2 / (n + 2), evolution path
  double c_p;          // 1/12, success probability averaging
  double p_target;     // 2/11, target success probability
  double c_cov_plus;   // 2 / (n^2 + 6)
  double c_cov_minus;  // 0.4 / (n^1.6 + 1)
  double c_c;          // 1 / (n + 2), constraint vectors
  double beta;         // 0.1 / (n + 2), constraint update strength

  static CmaesConstants ForDimension(int n);
};

// Ask/tell state machine of the constrained (1+1)-CMA-ES (see the file comment).
class OnePlusOneCmaes {
 public:
  enum class Outcome { kInfeasible, kAccepted, kRejected };

  // lower/upper: finite box (lower < upper); num_constraints: m; sigma0: normalized;
  // feasibility_tolerance: g_j <= tol is satisfied (see Options).
  OnePlusOneCmaes(const Vec& lower, const Vec& upper, int num_constraints, double sigma0,
                  std::uint64_t seed, double feasibility_tolerance = 0.0);

  // Sets the parent to x0 (original coordinates, must be feasible) with value f0.
  void Start(const Vec& x0, double f0);

  // Draws offspring until one lies in the box (each rejected draw updates the violated
  // bounds' constraint vectors and costs no evaluation) and returns it in original
  // coordinates; nullopt after max_draws consecutive rejections.
  std::optional<Vec> Ask(int max_draws = 100000);

  // The evaluation of the point returned by the last Ask().
  Outcome Tell(const Evaluation& e);

  int dimension() const { return static_cast<int>(lower_.size()); }
  double sigma() const { return sigma_; }
  double p_succ() const { return p_succ_; }
  const Mat& A() const { return A_; }
  // Constraint vectors, one column per constraint (2n bounds, then the m problem constraints).
  const Mat& constraint_vectors() const { return V_; }
  Vec parent() const;  // original coordinates
  double parent_f() const { return f_parent_; }
  int bound_rejections() const { return bound_rejections_; }
  const CmaesConstants& constants() const { return k_; }

 private:
  void ConstraintUpdate(const std::vector<int>& violated);
  Vec ToOriginal(const Vec& u) const;

  Vec lower_, range_;
  int m_;
  double tol_;
  CmaesConstants k_;
  Rng rng_;
  Vec u_;  // parent, normalized
  double f_parent_ = 0.0;
  double sigma_;
  Mat A_;
  Vec s_;
  double p_succ_;
  Mat V_;                         // n x (2n + m)
  std::deque<double> ancestors_;  // f of the last <= 5 parents, newest last
  // Last Ask(): z, A z and the offspring (normalized).
  Vec z_, Az_, y_;
  bool asked_ = false;
  int bound_rejections_ = 0;
};

// The Optimizer driving OnePlusOneCmaes on a Problem ("ccmaes"). sigma_0 = initial_step
// (default 0.1); stops on budget, sigma < sigma_tolerance or stop_value; refuses an infeasible
// x0 with Status::kInfeasibleStart after evaluating it (1 evaluation). x0 is evaluated with
// Problem::Evaluate (its F is every algorithm's F_initial), the offspring with
// Problem::EvaluateVerdict (Options::early_stop): an infeasible offspring's violated set is then
// the constraints violated when the problem stopped it.
class OnePlusOneCmaesOptimizer : public Optimizer {
 public:
  std::string name() const override { return "ccmaes"; }
  Result Minimize(Problem& problem, const Vec& x0, const Options& options,
                  History* history = nullptr) override;
};

}  // namespace wbmo::optim
