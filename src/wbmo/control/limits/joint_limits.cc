#include "wbmo/control/limits/joint_limits.h"

#include <algorithm>
#include <limits>

namespace wbmo::control {

JointLimits::JointLimits(const robot::RobotModel& model, const JointLimitOptions& options)
    : options_(options) {
  (void)model;
}

void JointLimits::ComputeBounds(const robot::RobotModel& model, const robot::RobotData& /*data*/,
                                const Eigen::Ref<const Vec>& qpos, double T, Eigen::Ref<Vec> lb,
                                Eigen::Ref<Vec> ub) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const robot::Joint& j : model.joints()) {
    double lo = -kInf, hi = kInf;
    const double vmax = options_.velocity_scale * j.velocity_limit;
    if (options_.velocity) {
      lo = -vmax;
      hi = vmax;
    }
    if (options_.position) {
      const double q = qpos[j.qpos_adr];
      lo = std::max(lo, (j.lower + options_.position_margin - q) / T);
      hi = std::min(hi, (j.upper - options_.position_margin - q) / T);
      if (lo > hi) {
        // Outside the range by more than a period at full speed: head back at full speed
        // (without velocity limits lo > hi cannot happen when 2 margin < range).
        lo = hi = options_.velocity ? (q < j.lower + options_.position_margin ? vmax : -vmax)
                                    : (0.5 * (j.lower + j.upper) - q) / T;
      }
    }
    lb[j.dof_adr] = std::max(lo, lb[j.dof_adr]);
    ub[j.dof_adr] = std::min(hi, ub[j.dof_adr]);
  }
}

}  // namespace wbmo::control
