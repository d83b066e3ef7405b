// The cost of the lift-box task: Eq. 13's weighted squared normalized joint torques.
#pragma once

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"
#include "wbmo/task/lift_box/config.h"

namespace wbmo::task {

// v_i of Eq. 13 per actuated joint (robot::RobotModel::joints() order) from the config's group
// weights; joints in no weighted group get default_weight. A joint in two groups with
// different weights is an error (naming the cost.weights key).
Vec JointWeights(const LiftBoxConfig& config, const robot::RobotModel& model);

// Eq. 13: F = sum_{k=0}^{N-1} (1/n_j) sum_{i=1}^{n_j} (v_i tau_i(k) / tau_i^max)^2.
// T of the paper = N = log.planned_steps control ticks (task phase + hold, the same for every
// weight vector); tau_i(k) = the joint's actuator torque averaged over the physics steps of
// tick k (N m), tau^max = log.tau_max. A roll-out cut short after log.steps < N ticks (fall,
// QP failure, instability) is padded: each missing tick counts (1/n_j) sum_i v_i^2, the value
// with every joint at its torque limit (the most a tick can cost within the limits), so a
// fall never looks cheap.
// With count_limit_torques, tau_i(k) is the actuator torque plus the torque of MuJoCo's
// joint-limit constraint on the joint (log.tau_limit): a joint resting on its stop carries
// load that a real joint's motor or structure pays for, so it is not free effort.
double EffortCost(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                  bool count_limit_torques);

}  // namespace wbmo::task
