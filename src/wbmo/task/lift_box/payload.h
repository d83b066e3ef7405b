// The virtual box of the lift-box task (paper Section IV-A): the grasp region (Eqs. 15-16)
// and the box's weight on the hands once it is grasped.
//
// The paper's box is virtual: when both hands first enter the grasp region a 1 kg load is
// added to the robot. Here the load is two external forces, 0.5 m g each, applied at the
// hand frames (palm centres) through mjData::xfrc_applied of the hand bodies; the shared
// mjModel is never written and the controller's model has no extra degree of freedom. The
// box is a non-colliding mocap body of the MJCF (named by the experiment config, not by the
// robot model: the robot does not know what it carries) that follows the hands, for the
// video only.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::task {

// Eqs. 15-16: both hands in front (X > x_min) and low (Z < z_max), world frame, metres.
struct GraspRegion {
  double x_min = 0.15;  // Eq. 15
  double z_max = 0.30;  // Eq. 16
};

// Graded form of Eqs. 15-16 at one instant, m:
//   c = max over hands h of max(x_min - X_h, Z_h - z_max).
// The grasp region holds for both hands iff c < 0; c is the distance (along the worse axis
// of the worse hand) still to go when c > 0. p_W_lhand, p_W_rhand: hand frame positions.
double GraspViolation(const GraspRegion& region, const Vec3& p_W_lhand, const Vec3& p_W_rhand);

// Writes into xfrc_applied[body] (MuJoCo applies it at the body's centre of mass xipos, in
// world coordinates) the wrench equivalent to the force f_W (N, world) acting at point p_W
// (m, world): force f_W, torque (p_W - xipos) x f_W (N m). Uses the current xipos.
void SetPointForce(const mjModel* m, mjData* d, int body, const Vec3& f_W, const Vec3& p_W);

// The box of mass `mass` (kg) once grasped: half its weight on each hand at the hand frame,
// and the mocap body carried with the hands. Holds no pointer to mjData; every call takes it.
class Payload {
 public:
  // `box_body`: the MJCF mocap body drawn as the box (the experiment config's payload.body;
  // "" = none). Throws wbmo::Error naming the model file when it is missing or not mocap.
  Payload(const robot::RobotModel& model, double mass, const std::string& box_body);

  bool attached() const { return attached_; }
  int box_mocap() const { return box_mocap_; }  // index into mjData::mocap_pos, -1: none
  double mass() const { return mass_; }

  // Puts the box mocap body at its model position and clears the hand forces.
  void Reset(mjData* d);
  // Attaches the box now: remembers the box offset from the hands' midpoint.
  void Attach(mjData* d);
  // If attached: sets the two hand wrenches (0.5 mass g down at each hand frame, with the
  // moment about each body's CoM) and moves the box with the hands (it slides from its
  // place at the grasp to the palms' midpoint within ~0.3 s, for the video). Call before
  // each physics step (needs the current site_xpos / xipos). No-op when not attached.
  void Apply(mjData* d);

 private:
  Vec3 HandsMidpoint(const mjData* d) const;

  const mjModel* m_;
  double mass_;
  int hand_body_[2];
  int hand_site_[2];
  int box_mocap_ = -1;
  int box_body_ = -1;
  bool attached_ = false;
  Vec3 box_offset_ = Vec3::Zero();
};

}  // namespace wbmo::task
