// Joint limits of the velocity QP as bounds on dq (paper Eqs. 2-3).
//
// Eq. 3 (position, C_2 q <= b_2): the configuration after one control period T must stay in
// range, q_i + T dq_i in [lower_i + margin, upper_i - margin]; Eq. 2 (velocity, C_1 dq <= b_1):
// |dq_i| <= scale * velocity_limit_i. Together, for the dof a of actuated joint i:
//   lb_a = max(-scale v_i, (lower_i + margin - q_i) / T)
//   ub_a = min( scale v_i, (upper_i - margin - q_i) / T)
// (rad/s). If q_i is outside its range by more than one period at full speed, both bounds
// become the full-speed velocity towards the range (lb_a = ub_a), so lb_a <= ub_a always holds.
// A Limit (control/limits/limit.h) with bounds only: lb_a, ub_a tighten the bounds the
// controller passes in; the six floating-base dofs are left as they are (unbounded when no
// other limit bounds them).
#pragma once

#include "wbmo/common/types.h"
#include "wbmo/control/limits/limit.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control {

struct JointLimitOptions {
  bool position = true;          // Eq. 3
  bool velocity = true;          // Eq. 2
  double position_margin = 0.0;  // rad, kept from each end of the range
  double velocity_scale = 1.0;   // fraction of each joint's velocity limit
};

class JointLimits : public Limit {
 public:
  JointLimits(const robot::RobotModel& model, const JointLimitOptions& options);

  // Tightens the bounds of every actuated joint's dof (lb, ub: nv each) at configuration qpos
  // (nq) for control period T (s); `data` is not used.
  void ComputeBounds(const robot::RobotModel& model, const robot::RobotData& data,
                     const Eigen::Ref<const Vec>& qpos, double T, Eigen::Ref<Vec> lb,
                     Eigen::Ref<Vec> ub) const override;

  const JointLimitOptions& options() const { return options_; }

 private:
  JointLimitOptions options_;
};

}  // namespace wbmo::control
