#include "wbmo/qp/dense_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Householder>

namespace wbmo::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x * 0 is 0 for finite x and NaN for +-inf and NaN, and a sum keeps a NaN; four
// independent sums hide the add latency.
bool AllFiniteData(const double* x, Eigen::Index n) {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    a0 += x[i] * 0.0;
    a1 += x[i + 1] * 0.0;
    a2 += x[i + 2] * 0.0;
    a3 += x[i + 3] * 0.0;
  }
  for (; i < n; ++i) a0 += x[i] * 0.0;
  return (a0 + a1) + (a2 + a3) == 0.0;
}
bool AllFinite(const Mat& m) { return AllFiniteData(m.data(), m.size()); }
bool AllFinite(const Vec& v) { return AllFiniteData(v.data(), v.size()); }
bool AnyNan(const Vec& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isnan(v[i])) return true;
  return false;
}

}  // namespace

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kNotConvex:
      return "not_convex";
    case QpStatus::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

int ActiveSet::Count() const {
  int c = 0;
  for (ActiveSide s : rows) c += s != ActiveSide::kInactive;
  for (ActiveSide s : bounds) c += s != ActiveSide::kInactive;
  return c;
}

void QpProblem::Resize(int n, int m_eq, int m_in, bool bounds, int factor_rows) {
  if (factor_rows > 0) {
    H.resize(0, 0);
    M.setZero(factor_rows, n);
  } else {
    H.setZero(n, n);
    M.resize(0, 0);
  }
  lambda = 0.0;
  g.setZero(n);
  A_eq.setZero(m_eq, n);
  b_eq.setZero(m_eq);
  C.setZero(m_in, n);
  l.setConstant(m_in, -kInf);
  u.setConstant(m_in, kInf);
  if (bounds) {
    lb.setConstant(n, -kInf);
    ub.setConstant(n, kInf);
  } else {
    lb.resize(0);
    ub.resize(0);
  }
}

double KktResiduals::Max() const {
  return std::max(std::max(stationarity, primal), std::max(dual, complementarity));
}

// ---------------------------------------------------------------------------------------------
// Workspace: every buffer a solve needs, sized once per (n, m_eq, m_in, bounds).
//
// Reduced problem over y (k = n - rank(A_eq) variables), one-sided constraints n_c'y >= b_c
// with unit normals n_c, coded as
//   c in [0, 2 m_in):          row c/2 of C, lower side if c even, upper side if odd
//   c in [2 m_in, 2 m_in + 2n): bound (c - 2 m_in)/2, lower if even, upper if odd.
// ---------------------------------------------------------------------------------------------
struct DenseQpSolver::Workspace {
  int n = -1, m_eq = -1, m_in = -1, m_factor = -1;
  bool bounds = false;
  Vec mx;  // M x scratch (least-squares form)
  Mat MZ;  // M Z (least-squares form with equalities)

  // Equalities: column-pivoted Householder QR of the normalized A_eq' (n x m_eq), in place.
  Mat qr;
  Vec tau, eq_inv_norm, beq, colnorm, colnorm_ref, hh_work;
  std::vector<int> perm;
  int rank = 0;
  int k = 0;  // reduced dimension n - rank
  Vec xp;     // particular solution
  Mat Z;      // n x n, first k columns = null-space basis of A_eq

  // Reduced QP.
  Mat Hr;  // k x k, Cholesky factor in the lower triangle after factorization
  Mat HZ;  // n x k scratch
  Vec gr, tmp_n, tmp_n2;
  Mat Nt;  // k x m_in, unit normals of the rows of C in y
  Vec in_inv_norm, in_lo, in_hi, in_s, cxp;
  std::vector<std::uint8_t> in_fixed;  // row constant on the equality manifold
  Mat Bt;                              // k x n, unit normals of the bounds in y (rank > 0)
  Vec bd_inv_norm, bd_lo, bd_hi, bd_s;
  std::vector<std::uint8_t> bd_fixed;

  // Goldfarb-Idnani state.
  Mat J;  // k x k
  Mat R;  // k x k, upper triangle of the first q columns
  Vec y, d, z, r, u, w, t;
  ActiveSet guess;       // copy of the warm-start guess (it may alias the result)
  std::vector<int> act;  // constraint code per active position
  int q = 0;
  std::vector<std::int8_t> row_side, bd_side;  // 0 inactive, 1 lower, 2 upper

  void Resize(int n_, int m_eq_, int m_in_, bool bounds_, int m_factor_) {
    n = n_;
    m_eq = m_eq_;
    m_in = m_in_;
    m_factor = m_factor_;
    bounds = bounds_;
    mx.resize(m_factor);
    MZ.resize(m_factor, m_factor > 0 ? n : 0);
    const int nb = bounds ? n : 0;
    qr.resize(n, m_eq);
    tau.resize(m_eq);
    eq_inv_norm.resize(m_eq);
    beq.resize(m_eq);
    colnorm.resize(m_eq);
    colnorm_ref.resize(m_eq);
    hh_work.resize(std::max(n, m_eq) + 1);
    perm.resize(m_eq);
    xp.resize(n);
    Z.resize(n, n);
    Hr.resize(n, n);
    HZ.resize(n, n);
    gr.resize(n);
    tmp_n.resize(n);
    tmp_n2.resize(n);
    Nt.resize(n, m_in);
    in_inv_norm.resize(m_in);
    in_lo.resize(m_in);
    in_hi.resize(m_in);
    in_s.resize(m_in);
    cxp.resize(m_in);
    in_fixed.resize(m_in);
    Bt.resize(n, nb);
    bd_inv_norm.resize(nb);
    bd_lo.resize(nb);
    bd_hi.resize(nb);
    bd_s.resize(nb);
    bd_fixed.resize(nb);
    J.resize(n, n);
    R.resize(n, n);
    y.resize(n);
    d.resize(n);
    z.resize(n);
    r.resize(n);
    u.resize(n);
    w.resize(n);
    t.resize(n);
    act.resize(n);
    row_side.resize(m_in);
    bd_side.resize(nb);
    guess.rows.resize(m_in);
    guess.bounds.resize(nb);
  }
};

namespace {

// The Goldfarb-Idnani core on the reduced problem held in the workspace.
class GoldfarbIdnani {
 public:
  GoldfarbIdnani(DenseQpSolver::Workspace* ws, const QpOptions& opt) : w_(*ws), opt_(opt) {
    k_ = w_.k;
    m_in_ = w_.m_in;
    nb_ = w_.bounds ? w_.n : 0;
    dep_tol_ = opt.rank_tolerance;
  }

  int num_codes() const { return 2 * m_in_ + 2 * nb_; }
  bool IsRow(int c) const { return c < 2 * m_in_; }

  // rhs b_c of n_c'y >= b_c.
  double Rhs(int c) const {
    if (IsRow(c)) return (c & 1) ? -w_.in_hi[c / 2] : w_.in_lo[c / 2];
    const int i = (c - 2 * m_in_) / 2;
    return (c & 1) ? -w_.bd_hi[i] : w_.bd_lo[i];
  }
  // n_c'v.
  double Dot(int c, const Vec& v) const {
    const double sign = (c & 1) ? -1.0 : 1.0;
    if (IsRow(c)) return sign * w_.Nt.col(c / 2).head(k_).dot(v.head(k_));
    const int i = (c - 2 * m_in_) / 2;
    if (w_.rank == 0) return sign * v[i];
    return sign * w_.Bt.col(i).head(k_).dot(v.head(k_));
  }
  // J = L^-T (L in the lower triangle of Hr), once per solve.
  void EnsureJ() {
    if (j_ready_) return;
    auto J = w_.J.topLeftCorner(k_, k_);
    J.setIdentity();
    w_.Hr.topLeftCorner(k_, k_).triangularView<Eigen::Lower>().transpose().solveInPlace(J);
    j_ready_ = true;
  }

  // d = J' n_c.
  void ComputeD(int c) {
    EnsureJ();
    const double sign = (c & 1) ? -1.0 : 1.0;
    auto J = w_.J.topLeftCorner(k_, k_);
    auto d = w_.d.head(k_);
    if (IsRow(c)) {
      d.noalias() = J.transpose() * w_.Nt.col(c / 2).head(k_);
    } else {
      const int i = (c - 2 * m_in_) / 2;
      if (w_.rank == 0) {
        d = J.row(i).transpose();
      } else {
        d.noalias() = J.transpose() * w_.Bt.col(i).head(k_);
      }
    }
    if (sign < 0) d = -d;
  }
  void SetSide(int c, std::int8_t side) {
    if (IsRow(c)) {
      w_.row_side[c / 2] = side;
    } else {
      w_.bd_side[(c - 2 * m_in_) / 2] = side;
    }
  }
  std::int8_t Side(int c) const {
    return IsRow(c) ? w_.row_side[c / 2] : w_.bd_side[(c - 2 * m_in_) / 2];
  }
  bool Fixed(int c) const {
    return IsRow(c) ? w_.in_fixed[c / 2] != 0 : w_.bd_fixed[(c - 2 * m_in_) / 2] != 0;
  }

  // Adds constraint c (w_.d = J'n_c already computed) to the factorization: Givens rotations
  // zero d[q+1..k-1], applied to the columns of J; R gets the new column d[0..q].
  void Add(int c) {
    exact_ = false;
    const int q = w_.q;
    double* d = w_.d.data();
    for (int j = k_ - 1; j > q; --j) {
      const double a = d[j - 1], b = d[j];
      if (b == 0.0) continue;
      const double h = std::hypot(a, b);
      const double cs = a / h, sn = b / h;
      d[j - 1] = h;
      d[j] = 0.0;
      double* c0 = w_.J.col(j - 1).data();
      double* c1 = w_.J.col(j).data();
      for (int i = 0; i < k_; ++i) {
        const double x0 = c0[i], x1 = c1[i];
        c0[i] = cs * x0 + sn * x1;
        c1[i] = cs * x1 - sn * x0;
      }
    }
    w_.R.col(q).head(q + 1) = w_.d.head(q + 1);
    w_.act[q] = c;
    SetSide(c, (c & 1) ? 2 : 1);
    w_.q = q + 1;
  }

  // Removes the constraint at active position pos: shift R's columns left and restore the
  // triangle with Givens rotations on rows (j, j+1), applied to the columns of J.
  void Drop(int pos) {
    EnsureJ();
    exact_ = false;
    const int q = w_.q;
    SetSide(w_.act[pos], 0);
    for (int j = pos; j < q - 1; ++j) {
      w_.R.col(j).head(j + 2) = w_.R.col(j + 1).head(j + 2);
      w_.u[j] = w_.u[j + 1];
      w_.act[j] = w_.act[j + 1];
    }
    for (int j = pos; j < q - 1; ++j) {
      const double a = w_.R(j, j), b = w_.R(j + 1, j);
      if (b == 0.0) continue;
      const double h = std::hypot(a, b);
      const double cs = a / h, sn = b / h;
      w_.R(j, j) = h;
      w_.R(j + 1, j) = 0.0;
      for (int col = j + 1; col < q - 1; ++col) {
        const double x0 = w_.R(j, col), x1 = w_.R(j + 1, col);
        w_.R(j, col) = cs * x0 + sn * x1;
        w_.R(j + 1, col) = cs * x1 - sn * x0;
      }
      double* c0 = w_.J.col(j).data();
      double* c1 = w_.J.col(j + 1).data();
      for (int i = 0; i < k_; ++i) {
        const double x0 = c0[i], x1 = c1[i];
        c0[i] = cs * x0 + sn * x1;
        c1[i] = cs * x1 - sn * x0;
      }
    }
    w_.q = q - 1;
  }

  // Relative size of the component of n_c (in the H-metric) outside the span of the active
  // normals: ||d[q..k)|| / ||d||, with d = J'n_c computed.
  double IndependentPart() const {
    const int q = w_.q;
    const double all = w_.d.head(k_).norm();
    if (all == 0.0) return 0.0;
    return w_.d.segment(q, k_ - q).norm() / all;
  }

  // y and u from the active set: y = J1 R^-T b_A - J2 J2' g, u = R^-1 (R^-T b_A + J1' g).
  void ClosedForm() {
    const int q = w_.q;
    exact_ = true;
    if (q == 0 && !j_ready_) {
      // y = -H^-1 g = -L^-T L^-1 g without J.
      auto L = w_.Hr.topLeftCorner(k_, k_).triangularView<Eigen::Lower>();
      w_.y.head(k_) = -w_.gr.head(k_);
      L.solveInPlace(w_.y.head(k_));
      L.transpose().solveInPlace(w_.y.head(k_));
      return;
    }
    EnsureJ();
    auto J = w_.J.topLeftCorner(k_, k_);
    w_.t.head(k_).noalias() = J.transpose() * w_.gr.head(k_);
    for (int j = 0; j < q; ++j) w_.w[j] = Rhs(w_.act[j]);
    if (q > 0) {
      w_.R.topLeftCorner(q, q).transpose().triangularView<Eigen::Lower>().solveInPlace(
          w_.w.head(q));
      w_.u.head(q) = w_.w.head(q) + w_.t.head(q);
      w_.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(w_.u.head(q));
    }
    w_.w.segment(q, k_ - q) = -w_.t.segment(q, k_ - q);
    w_.y.head(k_).noalias() = J * w_.w.head(k_);
  }

  // Drops the most negative multiplier until all are >= 0 (recomputing y, u each time).
  // Returns the number of drops.
  int RestoreDualFeasibility() {
    int drops = 0;
    ClosedForm();
    while (true) {
      int worst = -1;
      double worst_u = 0.0;
      double scale = 0.0;
      for (int j = 0; j < w_.q; ++j) scale = std::max(scale, std::abs(w_.u[j]));
      const double tol = 1e-13 * (1.0 + scale);
      for (int j = 0; j < w_.q; ++j) {
        if (w_.u[j] < -tol && w_.u[j] < worst_u) {
          worst_u = w_.u[j];
          worst = j;
        }
      }
      if (worst < 0) break;
      Drop(worst);
      ++drops;
      ClosedForm();
    }
    for (int j = 0; j < w_.q; ++j) w_.u[j] = std::max(w_.u[j], 0.0);
    return drops;
  }

  // Most violated inactive constraint (normalized violation above tolerance), or -1.
  int MostViolated() {
    int best = -1;
    double best_v = 0.0;
    const double tol = opt_.feasibility_tolerance;
    if (m_in_ > 0) {
      w_.in_s.head(m_in_).noalias() = w_.Nt.topLeftCorner(k_, m_in_).transpose() * w_.y.head(k_);
      for (int i = 0; i < m_in_; ++i) {
        if (w_.in_fixed[i] || w_.row_side[i] != 0) continue;
        const double s = w_.in_s[i];
        const double vl = w_.in_lo[i] - s;
        if (vl > tol * (1.0 + std::abs(w_.in_lo[i])) && vl > best_v) {
          best_v = vl;
          best = 2 * i;
        }
        const double vu = s - w_.in_hi[i];
        if (vu > tol * (1.0 + std::abs(w_.in_hi[i])) && vu > best_v) {
          best_v = vu;
          best = 2 * i + 1;
        }
      }
    }
    if (nb_ > 0) {
      if (w_.rank == 0) {
        w_.bd_s.head(nb_) = w_.y.head(nb_);
      } else {
        w_.bd_s.head(nb_).noalias() = w_.Bt.topLeftCorner(k_, nb_).transpose() * w_.y.head(k_);
      }
      for (int i = 0; i < nb_; ++i) {
        if (w_.bd_fixed[i] || w_.bd_side[i] != 0) continue;
        const double s = w_.bd_s[i];
        const double vl = w_.bd_lo[i] - s;
        if (vl > tol * (1.0 + std::abs(w_.bd_lo[i])) && vl > best_v) {
          best_v = vl;
          best = 2 * m_in_ + 2 * i;
        }
        const double vu = s - w_.bd_hi[i];
        if (vu > tol * (1.0 + std::abs(w_.bd_hi[i])) && vu > best_v) {
          best_v = vu;
          best = 2 * m_in_ + 2 * i + 1;
        }
      }
    }
    return best;
  }

  // Constraints found violated only by rounding at a degenerate vertex are parked with this
  // side; before returning they are re-checked with a 1e3 times looser tolerance and put
  // back (side 0) if violated beyond it. Returns true if any was put back.
  static constexpr std::int8_t kTolerated = 3;
  bool ReleaseTolerated() {
    bool released = false;
    const double tol = 1e3 * opt_.feasibility_tolerance;
    for (int c = 0; c < num_codes(); ++c) {
      if (Side(c) != kTolerated) continue;
      const double b = Rhs(c);
      if (b - Dot(c, w_.y) > tol * (1.0 + std::abs(b))) {
        SetSide(c, 0);
        --tolerated_;
        released = true;
      }
    }
    return released;
  }
  // Clears the parked marks (they are satisfied to the loose tolerance).
  void ClearTolerated() {
    if (tolerated_ == 0) return;
    for (int c = 0; c < num_codes(); ++c)
      if (Side(c) == kTolerated) SetSide(c, 0);
    tolerated_ = 0;
  }

  // Warm start: holds the guessed constraints with equality where possible (rows first, then
  // bounds; a constraint is skipped when the active set is full, it is fixed, has an infinite
  // side, is already held or depends on the held ones), then drops those with negative
  // multipliers. Returns the number of drops.
  int WarmStart(const ActiveSet& guess) {
    auto try_add = [&](int c) {
      if (w_.q >= k_ || Fixed(c) || std::isinf(Rhs(c)) || Side(c) != 0) return;
      ComputeD(c);
      if (IndependentPart() <= opt_.rank_tolerance) return;
      Add(c);
    };
    for (int i = 0; i < m_in_; ++i) {
      if (guess.rows[i] == ActiveSide::kLower) try_add(2 * i);
      if (guess.rows[i] == ActiveSide::kUpper) try_add(2 * i + 1);
    }
    for (int i = 0; i < nb_; ++i) {
      if (guess.bounds[i] == ActiveSide::kLower) try_add(2 * m_in_ + 2 * i);
      if (guess.bounds[i] == ActiveSide::kUpper) try_add(2 * m_in_ + 2 * i + 1);
    }
    return RestoreDualFeasibility();
  }

  enum class Outcome { kOptimal, kInfeasible, kMaxIterations };

  // Main loop from the current (y, u, active set). `iterations` counts adds and drops.
  // Before returning, y and u are recomputed from the factorization (ClosedForm) and
  // re-checked.
  Outcome Run(int max_iterations, int* iterations, int* blocking) {
    while (true) {
      const int p = MostViolated();
      if (p < 0) {
        if (tolerated_ > 0 && ReleaseTolerated()) continue;
        if (exact_) return Outcome::kOptimal;
        *iterations += RestoreDualFeasibility();
        continue;
      }
      if (*iterations >= max_iterations) return Outcome::kMaxIterations;
      // Step towards satisfying p, dropping blocking constraints on the way.
      double u_plus = 0.0;
      while (true) {
        const int q = w_.q;
        ComputeD(p);
        auto d = w_.d.head(k_);
        // Dual direction r = R^-1 d1, primal direction z = J2 d2.
        if (q > 0) {
          w_.r.head(q) = d.head(q);
          w_.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(w_.r.head(q));
        }
        const bool independent = q < k_ && IndependentPart() > dep_tol_;
        double t2 = kInf;
        if (independent) {
          w_.z.head(k_).noalias() = w_.J.block(0, q, k_, k_ - q) * d.segment(q, k_ - q);
          const double dz = d.segment(q, k_ - q).squaredNorm();
          const double sp = Dot(p, w_.y) - Rhs(p);
          t2 = std::max(0.0, -sp / dz);
        }
        double t1 = kInf;
        int drop = -1;
        double rmax = 0.0;
        for (int j = 0; j < q; ++j) rmax = std::max(rmax, std::abs(w_.r[j]));
        const double rtol = 1e-14 * rmax;
        for (int j = 0; j < q; ++j) {
          if (w_.r[j] > rtol) {
            const double ratio = w_.u[j] / w_.r[j];
            if (ratio < t1) {
              t1 = ratio;
              drop = j;
            }
          }
        }
        const double step = std::min(t1, t2);
        if (step == kInf) {
          // n_p = N_A r with r <= 0: any y with N_A'y >= b_A has n_p'y <= r'b_A, so p is
          // infeasible iff b_p > r'b_A (Farkas). Otherwise the violation is rounding at a
          // degenerate vertex: fold p's multiplier into the active ones, tolerate p.
          double cert = Rhs(p), mag = std::abs(Rhs(p));
          for (int j = 0; j < q; ++j) {
            cert -= w_.r[j] * Rhs(w_.act[j]);
            mag += std::abs(w_.r[j] * Rhs(w_.act[j]));
          }
          if (cert > opt_.feasibility_tolerance * (1.0 + std::abs(Rhs(p))) + 1e-14 * mag) {
            *blocking = p;
            return Outcome::kInfeasible;
          }
          SetSide(p, kTolerated);
          ++tolerated_;
          *iterations += 1 + RestoreDualFeasibility();
          break;
        }
        exact_ = false;
        if (q > 0) w_.u.head(q) -= step * w_.r.head(q);
        u_plus += step;
        if (t2 < kInf) w_.y.head(k_) += step * w_.z.head(k_);
        if (t2 <= t1) {
          Add(p);
          w_.u[w_.q - 1] = u_plus;
          ++*iterations;
          break;
        }
        w_.u[drop] = 0.0;
        Drop(drop);
        ++*iterations;
        if (*iterations >= max_iterations) return Outcome::kMaxIterations;
      }
    }
  }

 private:
  DenseQpSolver::Workspace& w_;
  const QpOptions& opt_;
  int k_ = 0, m_in_ = 0, nb_ = 0;
  double dep_tol_ = 1e-9;
  int tolerated_ = 0;
  bool j_ready_ = false;  // J formed
  bool exact_ = false;    // y, u = ClosedForm() of the current active set
};

std::string CodeName(int c, int m_in) {
  const char* side = (c & 1) ? "upper" : "lower";
  if (c < 2 * m_in) return fmt::format("row {} of C ({} side)", c / 2, side);
  return fmt::format("bound {} ({} side)", (c - 2 * m_in) / 2, side);
}

// ---------------------------------------------------------------------------------------------
// The steps of DenseQpSolver::SolveImpl, in order. A step that returns false has given the
// result its final (non-optimal) status and reason; the solve ends there.
// ---------------------------------------------------------------------------------------------
using Workspace = DenseQpSolver::Workspace;

// Ends the solve with `status` and `why`; returns false for the step to pass on.
bool Stop(QpStatus status, const std::string& why, QpResult* res) {
  res->status = status;
  res->reason = why;
  return false;
}

// out = H v in either form (M'(M v) + lambda v in the least-squares form, mx its scratch).
void HessTimes(const QpProblem& p, const Vec& v, Vec* mx, Vec* out) {
  if (p.least_squares()) {
    mx->noalias() = p.M * v;
    out->noalias() = p.M.transpose() * *mx;
    *out += p.lambda * v;
  } else {
    out->noalias() = p.H * v;
  }
}

// Input checks: dimensions, finiteness, NaN or impossible sides, symmetry of H, the guess's
// shape. On failure the status is kBadInput and x = 0.
bool CheckInput(const QpProblem& p, const ActiveSet* guess, QpResult* res) {
  const int n = p.n();
  const int m_eq = p.m_eq();
  const int m_in = p.m_in();
  const bool bounds = p.has_bounds();
  const int nb = bounds ? n : 0;
  auto bad = [&](const std::string& why) {
    res->status = QpStatus::kBadInput;
    res->reason = why;
    res->x.setZero(std::max(n, 0));
    return false;
  };
  const bool ls = p.least_squares();
  if (n == 0) return bad("empty problem (H has no rows)");
  if (ls) {
    if (p.H.size() != 0) return bad("least-squares form (M has rows) needs an empty H");
    if (!AllFinite(p.M)) return bad("M has NaN or infinite entries");
    if (!(p.lambda >= 0.0) || !std::isfinite(p.lambda))
      return bad(fmt::format("lambda = {}, expected a finite value >= 0", p.lambda));
  } else if (p.H.cols() != n) {
    return bad(fmt::format("H is {}x{}, expected square", n, p.H.cols()));
  }
  if (p.g.size() != n) return bad(fmt::format("g has size {}, expected {}", p.g.size(), n));
  if (m_eq > 0 && p.A_eq.cols() != n)
    return bad(fmt::format("A_eq has {} columns, expected {}", p.A_eq.cols(), n));
  if (p.b_eq.size() != m_eq)
    return bad(fmt::format("b_eq has size {}, expected {}", p.b_eq.size(), m_eq));
  if (m_in > 0 && p.C.cols() != n)
    return bad(fmt::format("C has {} columns, expected {}", p.C.cols(), n));
  if (p.l.size() != m_in || p.u.size() != m_in)
    return bad(fmt::format("l, u have sizes {}, {}, expected {}", p.l.size(), p.u.size(), m_in));
  if (p.lb.size() != p.ub.size() || (bounds && p.lb.size() != n))
    return bad(fmt::format("lb, ub have sizes {}, {}, expected both {} or both empty", p.lb.size(),
                           p.ub.size(), n));
  if ((!ls && !AllFinite(p.H)) || !AllFinite(p.g)) return bad("H or g has NaN or infinite entries");
  if (!AllFinite(p.A_eq) || !AllFinite(p.b_eq))
    return bad("A_eq or b_eq has NaN or infinite entries");
  if (!AllFinite(p.C)) return bad("C has NaN or infinite entries");
  if (AnyNan(p.l) || AnyNan(p.u) || AnyNan(p.lb) || AnyNan(p.ub))
    return bad("l, u, lb or ub has NaN entries");
  if (!ls) {
    const double hmax = p.H.cwiseAbs().maxCoeff();
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i < n; ++i)
        if (std::abs(p.H(i, j) - p.H(j, i)) > 1e-9 * hmax)
          return bad(fmt::format("H is not symmetric (H({},{}) != H({},{}))", i, j, j, i));
  }
  for (int i = 0; i < m_in; ++i) {
    if (p.l[i] == kInf || p.u[i] == -kInf)
      return bad(fmt::format("row {}: l = +inf or u = -inf", i));
  }
  for (int i = 0; i < nb; ++i) {
    if (p.lb[i] == kInf || p.ub[i] == -kInf)
      return bad(fmt::format("bound {}: lb = +inf or ub = -inf", i));
  }
  if (guess != nullptr && (static_cast<int>(guess->rows.size()) != m_in ||
                           static_cast<int>(guess->bounds.size()) != nb))
    return bad(fmt::format("warm-start active set has {} rows and {} bounds, expected {} and {}",
                           guess->rows.size(), guess->bounds.size(), m_in, nb));
  return true;
}

// Result sizes and zero values (no allocation while the shape repeats); then the sides of
// every row and bound must be ordered, l <= u and lb <= ub.
bool ResetResult(const QpProblem& p, QpResult* res) {
  const int n = p.n();
  const int m_eq = p.m_eq();
  const int m_in = p.m_in();
  const int nb = p.has_bounds() ? n : 0;
  res->x.setZero(n);
  res->y_eq.setZero(m_eq);
  res->y_in.setZero(m_in);
  res->y_bound.setZero(nb);
  res->active.rows.assign(m_in, ActiveSide::kInactive);
  res->active.bounds.assign(nb, ActiveSide::kInactive);
  res->equality_dependent.assign(m_eq, 0);
  res->equality_rank = 0;
  for (int i = 0; i < m_in; ++i)
    if (p.l[i] > p.u[i]) return Stop(QpStatus::kInfeasible, fmt::format("row {}: l > u", i), res);
  for (int i = 0; i < nb; ++i)
    if (p.lb[i] > p.ub[i])
      return Stop(QpStatus::kInfeasible, fmt::format("bound {}: lb > ub", i), res);
  return true;
}

// Step 1a: w.qr = A_eq' with unit columns, w.beq = b_eq scaled alike, w.perm = identity. A zero
// row must have b_eq = 0.
bool NormalizeEqualities(const QpProblem& p, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  w.qr = p.A_eq.transpose();
  for (int i = 0; i < p.m_eq(); ++i) {
    const double nrm = w.qr.col(i).norm();
    w.eq_inv_norm[i] = nrm > 0.0 ? 1.0 / nrm : 0.0;
    if (nrm == 0.0 && p.b_eq[i] != 0.0)
      return Stop(QpStatus::kInfeasible, fmt::format("equality row {} is zero but b_eq != 0", i),
                  res);
    w.qr.col(i) *= w.eq_inv_norm[i];
    w.beq[i] = p.b_eq[i] * w.eq_inv_norm[i];
    w.perm[i] = i;
  }
  return true;
}

// Step 1b: column-pivoted Householder QR of w.qr (n x m_eq) in place, Householder factors in
// w.tau; stops at the first pivot below rank_tolerance times the first one and sets w.rank.
void FactorEqualities(int n, int m_eq, const QpOptions& opt, Workspace* ws) {
  Workspace& w = *ws;
  const int steps = std::min(n, m_eq);
  double first_pivot = 0.0;
  for (int j = 0; j < steps; ++j) {
    int piv = -1;
    double best = -1.0;
    // Column norms of the trailing part, downdated after each reflection (LAPACK's
    // xGEQP3 scheme), recomputed when cancellation has eaten most of the value.
    for (int c = j; c < m_eq; ++c) {
      if (j == 0) {
        w.colnorm[c] = w.qr.col(c).squaredNorm();
        w.colnorm_ref[c] = w.colnorm[c];
      } else {
        const double v = w.qr(j - 1, c);
        w.colnorm[c] -= v * v;
        if (w.colnorm[c] <= 1e-6 * w.colnorm_ref[c]) {
          w.colnorm[c] = w.qr.col(c).tail(n - j).squaredNorm();
          w.colnorm_ref[c] = w.colnorm[c];
        }
      }
      const double sn = w.colnorm[c];
      if (sn > best) {
        best = sn;
        piv = c;
      }
    }
    const double pivot = std::sqrt(best);
    if (j == 0) first_pivot = pivot;
    if (pivot == 0.0 || pivot <= opt.rank_tolerance * first_pivot) break;
    // Bring the pivot column forward and reflect it onto e_j.
    if (piv != j) {
      w.qr.col(j).swap(w.qr.col(piv));
      std::swap(w.perm[j], w.perm[piv]);
      std::swap(w.colnorm[j], w.colnorm[piv]);
      std::swap(w.colnorm_ref[j], w.colnorm_ref[piv]);
    }
    double beta = 0.0;
    auto col = w.qr.col(j).tail(n - j);
    col.makeHouseholderInPlace(w.tau[j], beta);
    w.qr(j, j) = beta;
    if (j + 1 < m_eq) {
      w.qr.block(j, j + 1, n - j, m_eq - j - 1)
          .applyHouseholderOnTheLeft(w.qr.col(j).segment(j + 1, n - j - 1), w.tau[j],
                                     w.hh_work.data());
    }
    w.rank = j + 1;
  }
}

// Step 1c (rank r > 0): x_p = Q [R11^-T b_ind; 0], the minimum-norm point on the equality
// manifold; every dependent row must agree with it.
bool SolveParticular(const QpProblem& p, const QpOptions& opt, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int r = w.rank;
  auto v = w.tmp_n.head(n);
  v.setZero();
  for (int j = 0; j < r; ++j) v[j] = w.beq[w.perm[j]];
  w.qr.topLeftCorner(r, r).transpose().triangularView<Eigen::Lower>().solveInPlace(v.head(r));
  for (int j = r - 1; j >= 0; --j)
    v.tail(n - j).applyHouseholderOnTheLeft(w.qr.col(j).segment(j + 1, n - j - 1), w.tau[j],
                                            w.hh_work.data());
  w.xp = v;
  // Dependent rows must agree with the independent ones.
  const double xnorm = w.xp.cwiseAbs().maxCoeff();
  for (int j = r; j < p.m_eq(); ++j) {
    const int i = w.perm[j];
    const double res_i = p.A_eq.row(i).dot(w.xp) * w.eq_inv_norm[i] - w.beq[i];
    if (std::abs(res_i) > opt.feasibility_tolerance * (1.0 + std::abs(w.beq[i]) + xnorm) * 1e2)
      return Stop(QpStatus::kInfeasible,
                  fmt::format("equality row {} depends on the others but is inconsistent "
                              "(residual {:.3g})",
                              i, res_i),
                  res);
  }
  return true;
}

// Step 1d (r > 0, k > 0): Z = Q [0; I_k], the orthonormal null-space basis of A_eq.
void FormNullSpace(int n, Workspace* ws) {
  Workspace& w = *ws;
  const int r = w.rank;
  const int k = w.k;
  auto Z = w.Z.leftCols(k);
  Z.setZero();
  Z.bottomRows(k).setIdentity();
  for (int j = r - 1; j >= 0; --j)
    w.Z.block(j, 0, n - j, k)
        .applyHouseholderOnTheLeft(w.qr.col(j).segment(j + 1, n - j - 1), w.tau[j],
                                   w.hh_work.data());
}

// Step 1: the equalities. Rank r, reduced dimension k = n - r, the dependent rows, x_p and Z
// (x_p = 0 and Z = I, not formed, when r = 0).
bool ReduceEqualities(const QpProblem& p, const QpOptions& opt, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int m_eq = p.m_eq();
  w.rank = 0;
  w.xp.setZero();
  if (m_eq > 0) {
    if (!NormalizeEqualities(p, ws, res)) return false;
    FactorEqualities(n, m_eq, opt, ws);
  }
  const int r = w.rank;
  const int k = n - r;
  w.k = k;
  res->equality_rank = r;
  for (int j = r; j < m_eq; ++j) res->equality_dependent[w.perm[j]] = 1;
  if (r > 0) {
    if (!SolveParticular(p, opt, ws, res)) return false;
    if (k > 0) FormNullSpace(n, ws);
  }
  return true;
}

// Step 2a (k > 0): reduced Hessian Hr = Z'HZ (lower triangle only in the least-squares form,
// (MZ)'(MZ) + lambda I) and gradient gr = Z'(H x_p + g).
void FormReducedObjective(const QpProblem& p, Workspace* ws) {
  Workspace& w = *ws;
  const int n = p.n();
  const int r = w.rank;
  const int k = w.k;
  auto Hr = w.Hr.topLeftCorner(k, k);
  if (p.least_squares()) {
    // (MZ)'(MZ) + lambda I, lower triangle only (Z has orthonormal columns).
    Hr.setZero();
    if (r == 0) {
      Hr.selfadjointView<Eigen::Lower>().rankUpdate(p.M.transpose());
    } else {
      w.MZ.leftCols(k).noalias() = p.M * w.Z.leftCols(k);
      Hr.selfadjointView<Eigen::Lower>().rankUpdate(w.MZ.leftCols(k).transpose());
    }
    Hr.diagonal().array() += p.lambda;
  } else if (r == 0) {
    Hr = p.H;
  } else {
    auto Z = w.Z.leftCols(k);
    w.HZ.leftCols(k).noalias() = p.H * Z;
    Hr.noalias() = Z.transpose() * w.HZ.leftCols(k);
  }
  if (r == 0) {
    w.gr.head(n) = p.g;
  } else {
    HessTimes(p, w.xp, &w.mx, &w.tmp_n);
    w.tmp_n += p.g;
    w.gr.head(k).noalias() = w.Z.leftCols(k).transpose() * w.tmp_n;
  }
}

// Step 2b (k > 0): Cholesky factor L of Hr + regularization I in place (lower triangle), with
// every pivot^2 above singular_tolerance times the largest diagonal entry. J = L^-T is formed
// by the Goldfarb-Idnani core on first use (not at all when the unconstrained minimum is
// feasible).
bool FactorReducedHessian(const QpOptions& opt, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int k = w.k;
  auto Hr = w.Hr.topLeftCorner(k, k);
  if (opt.regularization > 0.0) Hr.diagonal().array() += opt.regularization;
  const double dmax = Hr.diagonal().maxCoeff();
  Eigen::LLT<Eigen::Ref<Mat>> llt(Hr);
  if (llt.info() != Eigen::Success || !(dmax > 0.0))
    return Stop(QpStatus::kNotConvex,
                w.rank > 0 ? "the Hessian is not positive definite on the null space of A_eq"
                           : "the Hessian is not positive definite",
                res);
  for (int i = 0; i < k; ++i) {
    const double piv = Hr(i, i);
    if (!(piv * piv > opt.singular_tolerance * dmax))
      return Stop(QpStatus::kNotConvex,
                  fmt::format("the (reduced) Hessian is numerically singular (Cholesky pivot "
                              "{} is {:.3g}, largest diagonal {:.3g}); add regularization",
                              i, piv * piv, dmax),
                  res);
  }
  return true;
}

// A constraint fixed by the equalities holds at x_p (to 1e2 times the feasibility tolerance):
// lo = l - n'x_p <= 0 <= hi = u - n'x_p, all in the constraint's normalized units.
bool FixedConstraintHolds(double lo, double hi, double l, double u, double feas_tol) {
  return !(lo > feas_tol * (1.0 + std::abs(l)) * 1e2 || hi < -feas_tol * (1.0 + std::abs(u)) * 1e2);
}

// The sides of l <= n'x <= u for a constraint whose reduced normal has length `red`, at
// offset = n'x_p: lo <= n_unit'y <= hi with lo = (l - offset) / red, hi = (u - offset) / red.
void SetReducedSides(double l, double u, double offset, double red, double* inv_norm, double* lo,
                     double* hi) {
  *inv_norm = 1.0 / red;
  *lo = (l - offset) * *inv_norm;
  *hi = (u - offset) * *inv_norm;
}

// Step 3a: the rows of C in y with unit normals (w.Nt) and sides w.in_lo, w.in_hi; rows
// constant on the equality manifold are checked at x_p and marked fixed.
bool ReduceRows(const QpProblem& p, const QpOptions& opt, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int m_in = p.m_in();
  const int r = w.rank;
  const int k = w.k;
  const double feas_tol = opt.feasibility_tolerance;
  if (r == 0) {
    w.Nt.topLeftCorner(n, m_in) = p.C.transpose();
    w.cxp.setZero();
  } else {
    if (k > 0)
      w.Nt.topLeftCorner(k, m_in).noalias() = w.Z.leftCols(k).transpose() * p.C.transpose();
    w.cxp.noalias() = p.C * w.xp;
  }
  for (int i = 0; i < m_in; ++i) {
    const double full = p.C.row(i).norm();
    const double red = k > 0 ? w.Nt.col(i).head(k).norm() : 0.0;
    w.row_side[i] = 0;
    if (red <= opt.rank_tolerance * full || red == 0.0) {
      w.in_fixed[i] = 1;
      const double sc = full > 0.0 ? 1.0 / full : 1.0;
      const double lo = (p.l[i] - w.cxp[i]) * sc, hi = (p.u[i] - w.cxp[i]) * sc;
      if (!FixedConstraintHolds(lo, hi, p.l[i] * sc, p.u[i] * sc, feas_tol))
        return Stop(QpStatus::kInfeasible,
                    fmt::format("row {} of C is fixed by the equalities and violates l <= Cx <= "
                                "u (Cx = {:.6g}, l = {:.6g}, u = {:.6g})",
                                i, w.cxp[i], p.l[i], p.u[i]),
                    res);
      continue;
    }
    w.in_fixed[i] = 0;
    SetReducedSides(p.l[i], p.u[i], w.cxp[i], red, &w.in_inv_norm[i], &w.in_lo[i], &w.in_hi[i]);
    w.Nt.col(i).head(k) *= w.in_inv_norm[i];
  }
  return true;
}

// Step 3b: the bounds in y, normals the rows of Z (w.Bt, unit length; e_i when r = 0) and
// sides w.bd_lo, w.bd_hi; variables fixed by the equalities are checked at x_p.
bool ReduceBounds(const QpProblem& p, const QpOptions& opt, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int r = w.rank;
  const int k = w.k;
  const double feas_tol = opt.feasibility_tolerance;
  if (r > 0 && k > 0) w.Bt.topLeftCorner(k, n) = w.Z.leftCols(k).transpose();
  for (int i = 0; i < n; ++i) {
    w.bd_side[i] = 0;
    const double red = r == 0 ? 1.0 : (k > 0 ? w.Bt.col(i).head(k).norm() : 0.0);
    if (red <= opt.rank_tolerance) {
      w.bd_fixed[i] = 1;
      if (!FixedConstraintHolds(p.lb[i] - w.xp[i], p.ub[i] - w.xp[i], p.lb[i], p.ub[i], feas_tol))
        return Stop(QpStatus::kInfeasible,
                    fmt::format("variable {} is fixed by the equalities at {:.6g}, outside "
                                "[{:.6g}, {:.6g}]",
                                i, w.xp[i], p.lb[i], p.ub[i]),
                    res);
      continue;
    }
    w.bd_fixed[i] = 0;
    SetReducedSides(p.lb[i], p.ub[i], w.xp[i], red, &w.bd_inv_norm[i], &w.bd_lo[i], &w.bd_hi[i]);
    if (r > 0) w.Bt.col(i).head(k) *= w.bd_inv_norm[i];
  }
  return true;
}

// Step 4: Goldfarb-Idnani on y from the unconstrained minimum or the warm-start guess; adds
// its active-set changes to res->iterations and, unless optimal, sets the reason. With k = 0
// the equalities fix x and nothing is active.
QpStatus RunActiveSet(const QpProblem& p, const ActiveSet* guess, const QpOptions& opt,
                      Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int m_in = p.m_in();
  const int nb = p.has_bounds() ? n : 0;
  const int max_it =
      opt.max_iterations > 0 ? opt.max_iterations : 10 * (n + 2 * m_in + 2 * nb) + 50;
  w.q = 0;
  QpStatus status = QpStatus::kOptimal;
  if (w.k > 0) {
    GoldfarbIdnani gi(ws, opt);
    if (guess != nullptr) {
      res->iterations += gi.WarmStart(*guess);
    } else {
      gi.ClosedForm();
    }
    int blocking = -1;
    const auto outcome = gi.Run(max_it, &res->iterations, &blocking);
    gi.ClearTolerated();
    if (outcome == GoldfarbIdnani::Outcome::kInfeasible) {
      status = QpStatus::kInfeasible;
      res->reason = fmt::format("{} cannot be satisfied together with the active constraints",
                                CodeName(blocking, m_in));
    } else if (outcome == GoldfarbIdnani::Outcome::kMaxIterations) {
      status = QpStatus::kMaxIterations;
      res->reason = fmt::format("stopped after {} active-set changes", res->iterations);
    }
  } else {
    // The equalities fix x: only check the inequalities at x_p.
    for (int i = 0; i < m_in; ++i) w.row_side[i] = 0;
    for (int i = 0; i < nb; ++i) w.bd_side[i] = 0;
  }
  return status;
}

// Step 5a: x = x_p + Z y, the multipliers of the active rows and bounds (back in the units of
// C and x) and the active set. A non-finite x is a numerical breakdown (kNotConvex, x = 0);
// when the equalities fix x (k = 0), every row of C must hold there.
bool RecoverSolution(const QpProblem& p, QpStatus status, const QpOptions& opt, Workspace* ws,
                     QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int m_in = p.m_in();
  const int k = w.k;
  if (k > 0) {
    if (w.rank == 0) {
      res->x = w.y.head(n);
    } else {
      res->x = w.xp;
      res->x.noalias() += w.Z.leftCols(k) * w.y.head(k);
    }
    for (int j = 0; j < w.q; ++j) {
      const int c = w.act[j];
      const double sign = (c & 1) ? -1.0 : 1.0;
      const ActiveSide side = (c & 1) ? ActiveSide::kUpper : ActiveSide::kLower;
      if (c < 2 * m_in) {
        const int i = c / 2;
        res->y_in[i] = sign * w.u[j] * w.in_inv_norm[i];
        res->active.rows[i] = side;
      } else {
        const int i = (c - 2 * m_in) / 2;
        res->y_bound[i] = sign * w.u[j] * w.bd_inv_norm[i];
        res->active.bounds[i] = side;
      }
    }
  } else {
    res->x = w.xp;
  }
  if (!res->x.allFinite()) {
    res->x.setZero();
    return Stop(QpStatus::kNotConvex,
                "numerical breakdown (non-finite iterate): the Hessian is too ill-conditioned",
                res);
  }
  if (k == 0 && status == QpStatus::kOptimal) {
    const double feas_tol = opt.feasibility_tolerance;
    for (int i = 0; i < m_in; ++i) {
      const double ci = p.C.row(i).dot(res->x);
      const double sc = 1.0 + std::abs(ci);
      if (ci < p.l[i] - 1e2 * feas_tol * sc || ci > p.u[i] + 1e2 * feas_tol * sc)
        return Stop(QpStatus::kInfeasible,
                    fmt::format("the equalities fix x and row {} of C is violated", i), res);
    }
  }
  return true;
}

// Step 5b (r > 0): equality multipliers from A_eq' y_eq = H x + g - C'y_in - y_bound, solved
// with the QR of step 1 (dependent rows keep y_eq = 0).
void ComputeEqualityMultipliers(const QpProblem& p, Workspace* ws, QpResult* res) {
  Workspace& w = *ws;
  const int n = p.n();
  const int r = w.rank;
  Vec& v = w.tmp_n2;
  HessTimes(p, res->x, &w.mx, &v);
  v += p.g;
  if (p.m_in() > 0) v.noalias() -= p.C.transpose() * res->y_in;
  if (p.has_bounds()) v -= res->y_bound;
  for (int j = 0; j < r; ++j)
    v.tail(n - j).applyHouseholderOnTheLeft(w.qr.col(j).segment(j + 1, n - j - 1), w.tau[j],
                                            w.hh_work.data());
  w.qr.topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(v.head(r));
  for (int j = 0; j < r; ++j) res->y_eq[w.perm[j]] = v[j] * w.eq_inv_norm[w.perm[j]];
}

}  // namespace

DenseQpSolver::DenseQpSolver(QpOptions options) : options_(options) {}
DenseQpSolver::~DenseQpSolver() { delete ws_; }
DenseQpSolver::DenseQpSolver(DenseQpSolver&& o) noexcept
    : options_(o.options_), result_(std::move(o.result_)), ws_(o.ws_) {
  o.ws_ = nullptr;
}
DenseQpSolver& DenseQpSolver::operator=(DenseQpSolver&& o) noexcept {
  if (this != &o) {
    delete ws_;
    options_ = o.options_;
    result_ = std::move(o.result_);
    ws_ = o.ws_;
    o.ws_ = nullptr;
  }
  return *this;
}

const QpResult& DenseQpSolver::Solve(const QpProblem& problem) {
  return SolveImpl(problem, nullptr);
}
const QpResult& DenseQpSolver::Solve(const QpProblem& problem, const ActiveSet& guess) {
  return SolveImpl(problem, &guess);
}
const QpResult& DenseQpSolver::SolveWarm(const QpProblem& problem) {
  if (ws_ == nullptr || ws_->n != problem.n() || ws_->m_eq != problem.m_eq() ||
      ws_->m_in != problem.m_in() || ws_->bounds != problem.has_bounds() ||
      ws_->m_factor != static_cast<int>(problem.M.rows()) || result_.status != QpStatus::kOptimal)
    return SolveImpl(problem, nullptr);
  return SolveImpl(problem, &result_.active);
}

// The steps of the method (dense_qp.h) in order; each step that fails fills the result and
// ends the solve.
const QpResult& DenseQpSolver::SolveImpl(const QpProblem& p, const ActiveSet* guess) {
  QpResult& res = result_;
  res.reason.clear();
  res.iterations = 0;
  res.objective = 0.0;
  if (!CheckInput(p, guess, &res)) return res;

  // Workspace sizes (no allocation while the shape repeats); the guess is copied, it may alias
  // the result.
  const int n = p.n();
  const int m_eq = p.m_eq();
  const int m_in = p.m_in();
  const bool bounds = p.has_bounds();
  const int mf = static_cast<int>(p.M.rows());
  if (ws_ == nullptr) ws_ = new Workspace;
  Workspace& w = *ws_;
  if (w.n != n || w.m_eq != m_eq || w.m_in != m_in || w.bounds != bounds || w.m_factor != mf)
    w.Resize(n, m_eq, m_in, bounds, mf);
  if (guess != nullptr) {
    std::copy(guess->rows.begin(), guess->rows.end(), w.guess.rows.begin());
    std::copy(guess->bounds.begin(), guess->bounds.end(), w.guess.bounds.begin());
    guess = &w.guess;
  }
  if (!ResetResult(p, &res)) return res;

  // 1. Equalities; 2. the reduced objective in y; 3. inequalities in y with unit normals.
  if (!ReduceEqualities(p, options_, &w, &res)) return res;
  if (w.k > 0) {
    FormReducedObjective(p, &w);
    if (!FactorReducedHessian(options_, &w, &res)) return res;
  }
  if (m_in > 0 && !ReduceRows(p, options_, &w, &res)) return res;
  if (bounds && !ReduceBounds(p, options_, &w, &res)) return res;

  // 4. Goldfarb-Idnani on y.
  const QpStatus status = RunActiveSet(p, guess, options_, &w, &res);

  // 5. Back to x, multipliers, active set, objective.
  if (!RecoverSolution(p, status, options_, &w, &res)) return res;
  if (w.rank > 0 && options_.equality_multipliers) ComputeEqualityMultipliers(p, &w, &res);
  HessTimes(p, res.x, &w.mx, &w.tmp_n);
  res.objective = 0.5 * res.x.dot(w.tmp_n) + p.g.dot(res.x);
  res.status = status;
  return res;
}

KktResiduals ComputeKktResiduals(const QpProblem& p, const QpResult& res) {
  KktResiduals k;
  const Vec& x = res.x;
  const int m_in = p.m_in();
  const bool bounds = p.has_bounds();
  // Stationarity.
  Vec hx = p.least_squares() ? Vec(p.M.transpose() * (p.M * x) + p.lambda * x) : Vec(p.H * x);
  Vec at = p.m_eq() > 0 ? Vec(p.A_eq.transpose() * res.y_eq) : Vec::Zero(x.size());
  Vec ct = m_in > 0 ? Vec(p.C.transpose() * res.y_in) : Vec::Zero(x.size());
  Vec bt = bounds ? res.y_bound : Vec::Zero(x.size());
  Vec grad = hx + p.g - at - ct - bt;
  const double scale =
      1.0 + std::max({hx.cwiseAbs().maxCoeff(), p.g.cwiseAbs().maxCoeff(), at.cwiseAbs().maxCoeff(),
                      ct.cwiseAbs().maxCoeff(), bt.cwiseAbs().maxCoeff()});
  k.stationarity = grad.cwiseAbs().maxCoeff() / scale;
  // Primal feasibility and complementarity.
  double ymax = 0.0;
  if (p.m_eq() > 0) ymax = std::max(ymax, res.y_eq.cwiseAbs().maxCoeff());
  if (m_in > 0) ymax = std::max(ymax, res.y_in.cwiseAbs().maxCoeff());
  if (bounds) ymax = std::max(ymax, res.y_bound.cwiseAbs().maxCoeff());
  auto row = [&](double ax, double rownorm_x, double lo, double hi, double y) {
    if (std::isfinite(lo)) {
      const double sc = 1.0 + std::abs(lo) + rownorm_x;
      k.primal = std::max(k.primal, (lo - ax) / sc);
      if (y > 0)
        k.complementarity = std::max(k.complementarity, y * std::abs(ax - lo) / (1.0 + y * sc));
    } else if (y > 0) {
      k.dual = std::max(k.dual, y / (1.0 + ymax));
    }
    if (std::isfinite(hi)) {
      const double sc = 1.0 + std::abs(hi) + rownorm_x;
      k.primal = std::max(k.primal, (ax - hi) / sc);
      if (y < 0)
        k.complementarity = std::max(k.complementarity, -y * std::abs(hi - ax) / (1.0 - y * sc));
    } else if (y < 0) {
      k.dual = std::max(k.dual, -y / (1.0 + ymax));
    }
  };
  for (int i = 0; i < p.m_eq(); ++i) {
    const double ax = p.A_eq.row(i).dot(x);
    const double sc = 1.0 + std::abs(p.b_eq[i]) + p.A_eq.row(i).cwiseAbs().dot(x.cwiseAbs());
    k.primal = std::max(k.primal, std::abs(ax - p.b_eq[i]) / sc);
  }
  for (int i = 0; i < m_in; ++i)
    row(p.C.row(i).dot(x), p.C.row(i).cwiseAbs().dot(x.cwiseAbs()), p.l[i], p.u[i], res.y_in[i]);
  if (bounds)
    for (int i = 0; i < x.size(); ++i) row(x[i], std::abs(x[i]), p.lb[i], p.ub[i], res.y_bound[i]);
  return k;
}

}  // namespace wbmo::qp
