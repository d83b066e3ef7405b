// The robot as wbmo sees it: a MuJoCo model plus the description in robot.yaml
// (frame roles, joint groups, limits, home posture, retargeting chains).
//
// Pattern (DESIGN.md 1): RobotModel is constant after Load() and may be shared
// read-only by many threads; every algorithm takes (const RobotModel&, RobotData*)
// where RobotData (robot_data.h) is one thread's working memory.
//
// Conventions (models/icub/README.md):
//   World frame W: origin on the floor midway between the sole centres at home,
//   X forward, Z up. The floating base is the first joint (freejoint on the
//   waist body): qpos[0..2] = p_W_waist (m), qpos[3..6] = unit quaternion
//   (w, x, y, z); qvel[0..2] = linear velocity of the waist in W, qvel[3..5] =
//   angular velocity in the waist's local frame (MuJoCo's free-joint convention).
//   Hinge joints: angles in rad, positive pitch = bending forward (flexion),
//   see the README for every axis.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "wbmo/common/types.h"

namespace wbmo::robot {


// The six frame roles every robot.yaml must map to MuJoCo sites.
inline const std::vector<std::string>& FrameRoles() {
  static const std::vector<std::string> roles = {"left_foot", "right_foot", "waist",
                                                 "head",      "left_hand",  "right_hand"};
  return roles;
}
// One actuated hinge joint (one PD position servo drives it).
struct Joint {
  std::string name;
  int joint_id = -1;                // MuJoCo joint id
  int qpos_adr = -1;                // index into qpos
  int dof_adr = -1;                 // index into qvel / the Jacobian columns
  int actuator_id = -1;             // MuJoCo actuator id (ctrl[actuator_id] = position target, rad)
  double lower = 0.0;               // rad
  double upper = 0.0;               // rad
  double velocity_limit = 0.0;      // rad/s
  double torque_limit = 0.0;        // N m (= the actuator's force limit)
  double kp = 0.0;                  // servo stiffness, N m / rad
  double kv = 0.0;                  // servo damping, N m s / rad
  std::vector<std::string> groups;  // robot.yaml groups the joint belongs to
};

class RobotModel {
 public:
  // Loads robot.yaml (or <folder>/robot.yaml) and the model file it names (MJCF or
  // URDF; a URDF gets a freejoint and PD servos, see robot_model.cc). Validates every
  // role, group member, chain point, limit and home joint; unknown keys are errors.
  // Throws wbmo::Error naming the file, line and key.
  // `edit`, when given, changes the freshly loaded mjModel before any check or derived
  // quantity (e.g. the experiment's physics settings, sim::ApplyPhysics); mjcf() stays the
  // file's text.
  static RobotModel Load(const std::filesystem::path& robot_yaml_or_folder,
                         const std::function<void(mjModel*)>& edit = {});

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;
  ~RobotModel();

  const mjModel* mj() const { return model_.get(); }
  int nq() const { return model_->nq; }
  int nv() const { return model_->nv; }
  double timestep() const { return model_->opt.timestep; }  // s

  // Actuated hinge joints in model (qpos) order.
  const std::vector<Joint>& joints() const { return joints_; }
  // Index into joints() of a joint name; throws wbmo::Error if unknown.
  int JointIndex(const std::string& name) const;

  // MuJoCo site id of a role (FrameRoles()); throws wbmo::Error if unknown.
  int FrameId(const std::string& role) const;
  // role -> site name.
  const std::map<std::string, std::string>& frames() const { return frames_; }
  // Indices into joints() of a group's members (in model order); throws wbmo::Error listing
  // the robot's groups if unknown. Groups are robot.yaml's (any names, e.g. hips, knees).
  std::vector<int> GroupJoints(const std::string& group) const;
  std::vector<std::string> GroupNames() const;

  // Home posture: nq, floating base included; the base is placed so that the
  // lowest sole touches the floor (Z = 0) and the midpoint of the sole centres
  // is at the world origin.
  const Eigen::VectorXd& home_qpos() const { return home_qpos_; }

  double Mass() const { return mass_; }  // total mass, kg
  double height() const {
    return height_;
  }                                                  // standing height at home, m (top of
                                                     // the highest geom above the floor)
  double com_height() const { return com_height_; }  // Z of the CoM at home, m
  Vec3 home_com() const { return home_com_; }        // p_W_com at home, m

  // Retargeting limb chains (paper Eq. 10), e.g. leg, arm, trunk: ordered body or
  // site names from robot.yaml.
  const std::map<std::string, std::vector<std::string>>& chains() const { return chains_; }
  // Sum of the distances between consecutive chain points at home, m; throws if unknown.
  double ChainLength(const std::string& chain) const;

  // The MuJoCo model as MJCF text, written back by MuJoCo right after loading it
  // (mj_saveLastXML, robot/mjcf.h): one file with its <include>s inlined, a URDF robot's
  // converted model, numbers with 6 significant digits; robot.yaml's torque limits for
  // actuators without a forcerange are not in it. Empty when MuJoCo could not write it. For
  // exports (sim/export.h).
  const std::string& mjcf() const { return mjcf_; }

  const std::filesystem::path& yaml_file() const { return yaml_file_; }
  const std::filesystem::path& model_file() const { return model_file_; }
  const std::string& name() const { return name_; }

 private:
  struct MjModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  RobotModel() = default;

  std::unique_ptr<mjModel, MjModelDeleter> model_;
  std::vector<Joint> joints_;
  std::map<std::string, int> joint_index_;
  std::map<std::string, std::string> frames_;
  std::map<std::string, int> frame_ids_;
  std::map<std::string, std::vector<int>> groups_;
  std::map<std::string, std::vector<std::string>> chains_;
  std::map<std::string, double> chain_lengths_;
  Eigen::VectorXd home_qpos_;
  double mass_ = 0.0;
  double height_ = 0.0;
  double com_height_ = 0.0;
  Vec3 home_com_ = Vec3::Zero();
  std::filesystem::path yaml_file_;
  std::filesystem::path model_file_;
  std::string mjcf_;
  std::string name_;
};

}  // namespace wbmo::robot
