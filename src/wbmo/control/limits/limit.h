// A limit of the velocity QP (DESIGN.md pattern 2, mink `limits/limit.py`): at the current
// configuration it yields bounds on the velocity, lb <= dq <= ub (nv each, rad/s or m/s), and/or
// rows G dq <= h (num_rows() x nv). The controller only gathers them (control/controller.h):
// it starts every step from lb = -inf, ub = +inf, lets each limit of its list tighten the
// bounds in list order and gives each limit its own block of rows of G and h, in list order.
//
// A limit that yields bounds writes, for each dof a it bounds, lb_a = std::max(own_a, lb_a) and
// ub_a = std::min(own_a, ub_a) (this argument order: the first limit's bounds come through to
// the bit, NaN included). A limit with rows writes all of them every step (an unused row:
// G = 0, h = +inf), so the row count never changes after construction.
#pragma once

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control {

class Limit {
 public:
  Limit() = default;
  virtual ~Limit() = default;
  Limit(const Limit&) = delete;
  Limit& operator=(const Limit&) = delete;

  // Rows of G dq <= h this limit yields (0: bounds only); fixed after construction.
  virtual int num_rows() const { return 0; }

  // Tightens lb, ub (nv) at configuration qpos (nq) for control period T (s); the kinematics
  // of `data` are those of qpos. The base yields no bounds. Allocation-free.
  virtual void ComputeBounds(const robot::RobotModel& /*model*/, const robot::RobotData& /*data*/,
                             const Eigen::Ref<const Vec>& /*qpos*/, double /*T*/,
                             Eigen::Ref<Vec> /*lb*/, Eigen::Ref<Vec> /*ub*/) const {}

  // G (num_rows() x nv) and h (num_rows()) at the current kinematics of `data` for control
  // period T (s). The base yields no rows. Allocation-free.
  virtual void ComputeRows(const robot::RobotModel& /*model*/, robot::RobotData* /*data*/,
                           double /*T*/, Eigen::Ref<Mat> /*G*/, Eigen::Ref<Vec> /*h*/) {}
};

}  // namespace wbmo::control
