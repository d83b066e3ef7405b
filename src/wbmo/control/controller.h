// The velocity-based whole-body QP controller with a stack of tasks (paper Eqs. 1-4).
//
// One control step at configuration q (nq, floating base included) for period T:
//   1. kinematics of q; every task's error e_t and Jacobian J_t (control/task.h); every
//      limit of the list (control/limits/limit.h), in order: its bounds lb <= dq <= ub and
//      its rows G dq <= h. From the config (control/factory.h): the joint limits as bounds
//      (Eqs. 2-3, control/limits/joint_limits.h), then optionally the CoM support rows
//      (control/limits/com_support.h);
//   2. the cascade over the levels k = 0, 1, ... of the stack (control/stack.h):
//        A_k = [sqrt(w_t) J_t]_t,  b_k = [sqrt(w_t) (v_ff,t + gain_t e_t)]_t   (t in level k)
//        dq_k = argmin ||A_k dq - b_k||^2 + eps_k ||dq||^2                      (Eq. 1)
//               s.t. A_j dq = A_j dq_{k-1} for every j < k   (hard priority `/`)
//                    lb <= dq <= ub, G dq <= h                (Eqs. 2-3)
//      i.e. level k is solved in the optimal set of the levels above it, whose achieved
//      values are kept as equality constraints (as OpenSoT's iHQP does). eps_k =
//      `regularization` (one value for every level or one per level; default 1e-8, units of
//      J'J) is added on every level: each A_k'A_k is rank deficient (e.g. 19 rows for 34
//      unknowns), and eps_k I picks the smallest dq among the optimal ones and damps
//      near-singular directions (damped least squares). The price is a lag: a task direction
//      with singular value s achieves s^2 / (s^2 + eps_k) of its desired velocity, and on the
//      top level that leaks into the held tasks (feet) as a small drift.
//      configs/controller_s1.yaml uses [1e-8, 1e-4] (feet exact on the top level, damped
//      least squares below); configs/lift_box.yaml uses [1e-4, 3e-4] (level 1: 2 mm base
//      drift over 10 s standing; level 2: the smallest eps of {1e-8, 1e-4, 3e-4, 1e-3}
//      without a tick-to-tick limit cycle at the bottom of the squat; see the comment there).
//      Both saturate the driven tasks' errors (Task::max_error, 5 cm): with 1e-8 on every
//      level and no saturation, unreachable hand or CoM references make the arm and torso
//      joints chatter between their velocity limits (tests/control/controller_test.cc).
//   3. dq = dq_last (nv: free-base linear velocity in W, angular velocity in the base frame,
//      joint rates) — integrate with mj_integratePos(q, dq, T).
// If a level's QP fails, the step returns the previous level's dq (zero for level 0), which
// still satisfies every limit, and reports the level and the reason.
//
// Allocation: none in HoldCurrent, SetReference and Step after construction (the QP
// workspaces are sized by a warm-up solve in the constructor); failure reasons may allocate.
// A Controller is one thread's object; the RobotModel must outlive it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/control/config.h"
#include "wbmo/control/limits/limit.h"
#include "wbmo/control/stack.h"
#include "wbmo/control/task.h"
#include "wbmo/qp/dense_qp.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control {

struct LevelReport {
  qp::QpStatus status = qp::QpStatus::kOptimal;
  int rows = 0;           // task rows of the level
  int iterations = 0;     // QP active-set changes
  int active = 0;         // active bounds / rows at the solution
  double residual = 0.0;  // ||A_k dq_k - b_k|| (weighted task-velocity error)
};

struct StepResult {
  Vec dq;                           // nv
  std::vector<LevelReport> levels;  // one per stack level
  bool ok = true;                   // every level optimal
  int failed_level = -1;            // first level that failed, -1 if none
  std::string reason;               // the failed level's QP reason (empty when ok)
};

// One scalar reference of a task row (a position axis or a joint), resolved once.
struct ReferenceHandle {
  int task = -1;
  int row = -1;
};

class Controller {
 public:
  // Builds the tasks and limits on `model` (control/factory.h: frame roles, joints and groups
  // resolved; errors name the config key), latches every reference at the model's home
  // posture and warms the QP workspaces up. An empty stack is allowed here (Step then returns
  // dq = 0).
  Controller(const robot::RobotModel& model, const ControllerConfig& config);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  int num_tasks() const { return static_cast<int>(tasks_.size()); }
  Task& task(int i) { return *tasks_[static_cast<std::size_t>(i)]; }
  const Task& task(int i) const { return *tasks_[static_cast<std::size_t>(i)]; }
  int FindTask(const std::string& name) const;   // -1 if unknown
  int TaskIndex(const std::string& name) const;  // throws wbmo::Error if unknown

  // Handle of row `row` ("x", "y", "z" or a joint name) of task `task`; throws wbmo::Error
  // if the task does not exist or does not control that row with a scalar reference.
  ReferenceHandle Reference(const std::string& task, const std::string& row) const;
  // Reference value (m or rad) and feed-forward velocity (m/s or rad/s) of one row.
  void SetReference(ReferenceHandle h, double value, double velocity) {
    tasks_[static_cast<std::size_t>(h.task)]->SetRowReference(h.row, value, velocity);
  }
  // Every task's reference = its value at qpos, feed-forward velocities 0.
  void HoldCurrent(const Vec& qpos);

  // One control step at qpos (nq) with the configured control period.
  const StepResult& Step(const Vec& qpos);
  // The two phases of Step, public for profiling: kinematics + task errors and Jacobians +
  // limits, then the QP cascade.
  void ComputeTasks(const Vec& qpos);
  void SolveHierarchy();

  double control_period() const { return period_; }
  void set_control_period(double seconds);
  const Stack& stack() const { return stack_; }
  const StepResult& result() const { return result_; }
  const robot::RobotModel& model() const { return model_; }
  // Kinematics of the last ComputeTasks / HoldCurrent configuration.
  const robot::RobotData& data() const { return data_; }
  // The level-k QP of the last step (for tests and diagnostics).
  const qp::QpProblem& level_problem(int k) const;
  // The stacked task rows of the last ComputeTasks, level by level: weighted Jacobians
  // sqrt(w) J (rows x nv) and weighted desired velocities sqrt(w) v*; level k is the row
  // block [level_row0(k), level_row0(k) + level_rows(k)).
  const MatRM& weighted_jacobian() const { return J_all_; }
  const Vec& weighted_target() const { return b_all_; }
  int level_row0(int k) const { return level_row0_[static_cast<std::size_t>(k)]; }
  int level_rows(int k) const { return level_rows_[static_cast<std::size_t>(k)]; }
  // The limits, in the order they reach the QP (control/factory.h MakeLimits).
  int num_limits() const { return static_cast<int>(limits_.size()); }
  const Limit& limit(int i) const { return *limits_[static_cast<std::size_t>(i)]; }
  // Bounds on dq of the last ComputeTasks (nv), every limit's together.
  const Vec& lower_bounds() const { return lb_; }
  const Vec& upper_bounds() const { return ub_; }
  // Rows G dq <= h of the last ComputeTasks, limit by limit (rows x nv, rows).
  const Mat& inequality_matrix() const { return G_; }
  const Vec& inequality_bound() const { return h_; }

 private:
  const robot::RobotModel& model_;
  robot::RobotData data_;
  std::vector<std::unique_ptr<Task>> tasks_;
  std::vector<double> config_weight_;  // per task
  Stack stack_;
  std::vector<std::unique_ptr<Limit>> limits_;
  std::vector<int> limit_row0_;  // per limit, its first row of G_, h_
  double period_ = 0.005;
  std::vector<double> eps_;  // per level

  // Rows of all terms, level by level: J (weighted) and b (weighted desired velocity).
  struct Term {
    int task = -1;
    int row0 = 0;
    double sqrt_weight = 1.0;
  };
  std::vector<Term> terms_;
  std::vector<int> level_row0_, level_rows_;
  MatRM J_all_;
  Vec e_all_, b_all_;
  Vec lb_, ub_;
  Mat G_;
  Vec h_;
  std::vector<qp::QpProblem> problems_;
  std::vector<qp::DenseQpSolver> solvers_;
  Vec dq_prev_, tmp_rows_;
  StepResult result_;
};

}  // namespace wbmo::control
