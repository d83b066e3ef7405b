// Motion retargeting by limb ratios (paper Section III-D, Eq. 10).
//
// For each controlled quantity q (waist, CoM, hands), with positions in the floor
// frame of the demonstration (mocap/floor_frame.h; the robot's world frame is the
// same kind of frame: floor, midway between the soles at home, X forward, Z up):
//
//   y_r(z) = k_q (y_h(z) - y_h(0)) + y_r(0)                              (Eq. 10)
//
//   y_h(z)  human position of q at phase z in [0, 1] (3-D, m)
//   y_r(0)  robot position of q at its home posture (RobotTargets::home_position)
//   k_q     = sum of the robot's chain lengths / sum of the human's, over the chains
//             q belongs to:  waist -> leg;  CoM -> leg;  hands -> arm + trunk
//             (the waist and the CoM are carried by the legs; the hand moves by the
//             trunk bending and the arm reaching).
//
// Chains (robot: robot.yaml's `chains`, summed distances of consecutive points at
// home; human: the recording's skeleton at the window's first frame, mean of both
// sides where there are two):
//   leg    hip -> knee -> ankle -> sole   human: |hip-knee| + |knee-ankle| + height of
//                                          the ankle above the lowest foot point
//   arm    shoulder -> elbow -> wrist -> palm
//                                          human: |shoulder-elbow| + |elbow-wrist| +
//                                          |wrist-hand| (hand = palm point role)
//   trunk  waist -> shoulder level        human: |pelvis point - midpoint of the shoulders|
//
// Hands (paper Eqs. 11-12, symmetry): the hand that goes lowest in the window is the
// picking hand. Eq. 10's text takes the hands "relative to a base link": the hand's motion
// relative to the pelvis is scaled by the arm + trunk ratio, and the pelvis's own motion,
// which the legs make, by the leg ratio (HandsFrame::kPelvis, the default):
//   D(z) = k_hands (h(z) - h(0)) + k_waist (p(z) - p(0)),  h = p_pick - p_pelvis, p = p_pelvis;
// with HandsFrame::kFloor (the earlier model, for the ablation) the floor-frame displacement
// is scaled by k_hands alone, D(z) = k_hands (p_pick(z) - p_pick(0)), which over-scales the
// part of the hand's drop that comes from the legs whenever k_hands > k_waist. Both robot
// hands follow
//   y_r,hand(z) = y_r,hand(0) + (D_x(z), 0, D_z(z)):
// the same X and Z trajectories (the paper's hand ProMPs are X and Z), while Y stays at
// the home value of each hand. Retargeting Y as well would make the robot's hands cross
// in one-handed, cross-body reaches (the 13_29 bend-overs move the picking hand 0.9 m
// across the body), and a mirrored or shared Y has no counterpart in a one-handed pick.
//
// The robot side is plain data (RobotTargets); RobotTargetsOf fills it from a RobotModel.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/mocap/lift.h"
#include "wbmo/mocap/recording.h"
#include "wbmo/mocap/skeleton.h"
#include "wbmo/retarget/demonstration.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::retarget {

struct RobotTargets {
  std::string name;                            // robot name, for the metadata
  std::map<std::string, double> chain_length;  // m: leg, arm, trunk
  std::map<std::string, Vec3> home_position;   // m, world frame: waist, com, lhand, rhand
};

// The robot side of retargeting (Eq. 10) from the model: chain lengths (robot.yaml chains)
// and the home position of every retargeted body point (body_points.h: waist, CoM, both
// hands; world frame, m).
RobotTargets RobotTargetsOf(const robot::RobotModel& model);

// What the hands' displacement is measured against (header comment).
enum class HandsFrame { kPelvis, kFloor };

struct RetargetOptions {
  int samples = 100;  // N phase samples z_k = k / (N - 1)
  HandsFrame hands_frame = HandsFrame::kPelvis;
  // Quantity -> chains whose summed lengths give its ratio.
  std::map<std::string, std::vector<std::string>> quantity_chains = {
      {"waist", {"leg"}}, {"com", {"leg"}}, {"hands", {"arm", "trunk"}}};
};

// The human chains this module knows (leg, arm, trunk) and their lengths in `rec` at
// `frame` (m), as defined above.
std::map<std::string, double> HumanChainLengths(const mocap::Recording& rec,
                                                const mocap::SkeletonRoles& roles, int frame);

// Retargets one lift window of `rec` (any world frame; the CoM is computed with the
// de Leva body model when the file has none). Throws wbmo::Error when a chain needed
// by a quantity is missing on the robot side or unknown on the human side, or a home
// position (waist, com, lhand, rhand) is missing.
Demonstration Retarget(const mocap::Recording& rec, const mocap::SkeletonRoles& roles,
                       const mocap::LiftWindow& window, const RobotTargets& robot,
                       const RetargetOptions& options = {});

}  // namespace wbmo::retarget
