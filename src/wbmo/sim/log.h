// What one roll-out records (sim::Rollout fills it, task:: reads it).
//
// Plain data, one row per control tick k = 0 .. steps-1 at time t_k = k * control_period
// (s, counted from the start of the task phase, after the settle period). Rows beyond
// `steps` are allocated for the full length (planned_steps) but not meaningful. Every
// position is in the world frame W (X forward, Z up, origin on the floor between the
// soles at home), in metres; angles in rad; torques in N m.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wbmo/common/table.h"
#include "wbmo/common/types.h"

namespace wbmo::sim {

// How a roll-out ended.
enum class Outcome : int {
  kCompleted = 0,    // ran the whole duration + hold
  kFell = 1,         // a fall criterion fired (RolloutOptions::fall)
  kQpFailed = 2,     // the controller reported a failed QP
  kSimUnstable = 3,  // MuJoCo warned (bad qacc, contact overflow, ...) or the state diverged
};
const char* OutcomeName(Outcome outcome);

// Which fall criterion fired (RolloutOptions::fall).
enum class FallCause : int {
  kNone = 0,
  kHeight = 1,   // waist below min_waist_height
  kSupport = 2,  // CoM beyond the support polygon by more than max_com_outside
  kContact = 3,  // a body other than the soles on the floor, or a foot in the air too long
  kPosture = 4,  // waist tilt beyond the optional posture limit max_waist_tilt
};

// Foot contact flags in RolloutLog::contact.
inline constexpr std::uint8_t kLeftFootContact = 1;
inline constexpr std::uint8_t kRightFootContact = 2;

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
  // Reference channels: "<Task>.<axis>", e.g. "Waist.z", "LeftHand.x".
  std::vector<std::string> channels;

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
  MatRM reference;  // reference of each channel (channels order)
  MatRM achieved;   // measured value of each channel
  MatRM p_lhand;    // p_W of the left hand frame (3 columns)
  MatRM p_rhand;    // p_W of the right hand frame
  MatRM p_waist;    // p_W of the waist frame
  MatRM p_box;      // position of the box mocap body (for the video)
  MatRM com;        // p_W_com, the task's centre of mass: the robot's, plus the box once
                    // attached when RolloutOptions::payload_in_com (sim/rollout.h)
  Vec com_outside;  // signed distance of the CoM ground projection to the edge of the
                    // support polygon, m: > 0 outside, < 0 inside (sim::SupportDistance)
  MatRM overshoot;  // 4 columns, SupportState::overshoot (front, back, left, right), m
  Vec air_time;     // s, the longer time either foot has been off the floor
  Vec waist_tilt;   // rad, angle between the waist frame's Z axis and world Z
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> contact;  // kLeftFootContact | kRightFoot...
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> payload;  // 1 once the box is attached
  Eigen::VectorXi qp_status;  // controller status bits per tick (0 = every level solved)

  // ---- outcome -------------------------------------------------------------------------
  Outcome outcome = Outcome::kCompleted;
  FallCause fall_cause = FallCause::kNone;  // which criterion ended a kFell roll-out
  std::string reason;                       // empty when completed; else what fired, with numbers
  int grasp_step = -1;        // first tick at which the grasp region held (payload attached)
  double sim_seconds = 0.0;   // simulated time of the task phase actually run, s
  double wall_seconds = 0.0;  // wall-clock time of the roll-out (settle included), s

  // Allocates every per-tick array for `planned_steps` rows (the loop never allocates).
  void Allocate(int n_joints, int n_channels);
  // Index of a channel; -1 if absent.
  int ChannelIndex(const std::string& name) const;
};

// The recorded rows as a named-column table (wbmo CSV, scripts/plot/rollout.py reads it):
//   t, for each channel c: "ref:<c>" and "<c>" (measured), lhand_x..z, rhand_x..z,
//   waist_x..z, com_x..z, box_x..z, com_outside, contact, payload, qp_status, for each joint j:
//   "q:<j>", "q_target:<j>", "tau:<j>"; then the base qpos as base_0..base_6.
// Metadata: outcome, reason, grasp_step, control_period, steps, planned_steps.
Table LogTable(const RolloutLog& log);

}  // namespace wbmo::sim
