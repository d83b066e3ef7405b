// What one lift-box roll-out records: the robot's log (sim::RolloutLog: joints, torques,
// outcome) and the task's measurements, filled by the task's observer and references
// (simulation.h), read by the margins (margins.h), the figures and the video.
//
// One row per control tick k = 0 .. rollout.steps-1 (planned_steps rows allocated). Every
// position is in the world frame W (X forward, Z up, origin on the floor between the soles
// at home), in metres; angles in rad.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wbmo/common/table.h"
#include "wbmo/common/types.h"
#include "wbmo/sim/log.h"

namespace wbmo::task {

// Which fall criterion ended a roll-out (FallCriteria, simulation.h).
enum class FallCause : int {
  kNone = 0,
  kHeight = 1,   // waist below min_waist_height
  kSupport = 2,  // CoM beyond the support polygon by more than max_com_outside
  kContact = 3,  // a body other than the soles on the floor, or a foot in the air too long
  kPosture = 4,  // waist tilt beyond the optional posture limit max_waist_tilt
};

struct LiftBoxLog {
  sim::RolloutLog rollout;  // the robot: time, q, tau, outcome, steps

  // Reference channels: "<Task>.<axis>", e.g. "Waist.z", "LeftHand.x".
  std::vector<std::string> channels;
  MatRM reference;  // reference of each channel (channels order)
  MatRM achieved;   // measured value of each channel
  MatRM p_lhand;    // p_W of the left hand frame (3 columns)
  MatRM p_rhand;    // p_W of the right hand frame
  MatRM p_waist;    // p_W of the waist frame
  MatRM p_box;      // position of the box mocap body (for the video)
  MatRM com;        // p_W_com, the task's centre of mass: the robot's, plus the box once
                    // attached when payload.in_com (simulation.h)
  Vec com_outside;  // signed distance of the CoM ground projection to the edge of the
                    // support polygon, m: > 0 outside, < 0 inside (sim::SupportDistance)
  MatRM overshoot;  // 4 columns, sim::SupportState::overshoot (front, back, left, right), m
  Vec air_time;     // s, the longer time either foot has been off the floor
  Vec waist_tilt;   // rad, angle between the waist frame's Z axis and world Z
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> contact;  // sim::kLeftFootContact | ...
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> payload;  // 1 once the box is attached

  FallCause fall_cause = FallCause::kNone;  // which criterion ended a kFell roll-out
  int grasp_step = -1;  // first tick at which the grasp region held (payload attached)

  // Allocates the task's per-tick arrays for `planned_steps` rows (the loop never allocates).
  void Allocate(int planned_steps, int n_channels);
  // Index of a channel; -1 if absent.
  int ChannelIndex(const std::string& name) const;
};

// The recorded rows as a named-column table (wbmo CSV, scripts/plot/rollout.py reads it):
//   t, for each channel c: "ref:<c>" and "<c>" (measured), lhand_x..z, rhand_x..z,
//   waist_x..z, com_x..z, box_x..z, com_outside, overshoot_front..right, air_time,
//   waist_tilt, contact, payload, qp_status, for each joint j: "q:<j>", "q_target:<j>",
//   "tau:<j>", "tau_limit:<j>"; then the base qpos as base_0..base_6.
// Metadata: outcome, reason, grasp_step, control_period, steps, planned_steps.
Table LogTable(const LiftBoxLog& log);

}  // namespace wbmo::task
