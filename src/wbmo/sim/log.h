// What one roll-out records about the robot (sim::Rollout fills it). The task's own
// measurements (what it tracks, where the box is, how the robot stands) live in the task's
// log (task/lift_box/log.h), filled by its observer.
//
// Plain data, one row per control tick k = 0 .. steps-1 at time t_k = k * control_period
// (s, counted from the start of the task phase, after the settle period). Rows beyond
// `steps` are allocated for the full length (planned_steps) but not meaningful. Angles in
// rad, torques in N m, the base pose in the world frame W.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wbmo/common/types.h"

namespace wbmo::sim {

// How a roll-out ended.
enum class Outcome : int {
  kCompleted = 0,    // ran the whole duration + hold
  kFell = 1,         // the observer found the robot no longer standing (sim::Observer)
  kQpFailed = 2,     // the controller reported a failed QP
  kSimUnstable = 3,  // MuJoCo warned (bad qacc, contact overflow, ...) or the state diverged
  kStopped = 4,      // the observer ended a roll-out whose verdict was already decided (an
                     // evaluation that needs only the verdict, e.g. a constraint violated for
                     // good: task/lift_box/simulation.h)
};
const char* OutcomeName(Outcome outcome);

struct RolloutLog {
  // ---- static description -------------------------------------------------------------
  double control_period = 0.0;           // s
  double physics_dt = 0.0;               // s
  int planned_steps = 0;                 // control ticks of a complete roll-out (duration + hold)
  int task_steps = 0;                    // ticks of the task phase (duration), the hold follows
  std::vector<std::string> joint_names;  // actuated joints, order of q / tau columns
  Vec tau_max;                           // per joint, N m (robot::Joint::torque_limit)
  int nq = 0;                            // MuJoCo qpos size (base included)
  int nv = 0;                            // MuJoCo qvel size

  // ---- per control tick (planned_steps rows) --------------------------------------------
  int steps = 0;    // rows recorded
  Vec time;         // s
  MatRM qpos;       // measured MuJoCo qpos (nq columns)
  MatRM qvel;       // measured MuJoCo qvel (nv columns)
  MatRM q_joint;    // measured actuated joint angles (joint_names order), rad
  MatRM q_target;   // servo targets = joint part of the controller's q_c at the tick, rad
  MatRM tau;        // actuator torque of each joint, mean over the tick's physics steps, N m
  MatRM tau_limit;  // torque of MuJoCo's joint-limit constraints on each joint, same mean, N m
                    // (robot::JointLimitTorques: load carried by a joint stop)
  Eigen::VectorXi qp_status;  // controller status bits per tick (0 = every level solved)

  // ---- outcome -------------------------------------------------------------------------
  Outcome outcome = Outcome::kCompleted;
  std::string reason;                       // empty when completed; else what fired, with numbers
  double sim_seconds = 0.0;   // simulated time of the task phase actually run, s
  double wall_seconds = 0.0;  // wall-clock time of the roll-out (settle included), s

  // Allocates every per-tick array for `planned_steps` rows (the loop never allocates).
  void Allocate(int n_joints);
};

}  // namespace wbmo::sim
