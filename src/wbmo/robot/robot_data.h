// Working memory of one thread for a RobotModel, and the kinematic algorithms
// over (const RobotModel&, RobotData*).
//
// None of the functions below allocates on the heap once RobotData is built
// (they use RobotData's scratch buffers and MuJoCo's mjData stack); the
// controller calls them every step. Jacobians are with respect to qvel (nv
// columns; for the free base: world linear velocity, then local angular
// velocity), rows world-aligned.
#pragma once

#include <memory>

#include <mujoco/mujoco.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::robot {

class RobotData {
 public:
  // Allocates the mjData and the scratch for `model`; qpos = home, qvel = 0,
  // servo targets = home, kinematics computed. `model` must outlive this object.
  explicit RobotData(const RobotModel& model);

  RobotData(RobotData&&) noexcept = default;
  RobotData& operator=(RobotData&&) noexcept = default;
  RobotData(const RobotData&) = delete;
  RobotData& operator=(const RobotData&) = delete;

  mjData* mj() { return data_.get(); }
  const mjData* mj() const { return data_.get(); }

  // Scratch (row-major 3 x nv) for Jacobians; internal to the algorithms but
  // free for callers between calls.
  MatRM& jacp() { return jacp_; }
  MatRM& jacr() { return jacr_; }

 private:
  struct MjDataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjData, MjDataDeleter> data_;
  MatRM jacp_;
  MatRM jacr_;
};

// Sets d->qpos = qpos (nq) and computes body/site poses and centres of mass
// (mj_kinematics + mj_comPos). Does not touch qvel, ctrl or time.
void ForwardKinematics(const RobotModel& model, RobotData* data, const Eigen::VectorXd& qpos);

// Pose X_W_frame of a frame (site id from RobotModel::FrameId) after ForwardKinematics
// (or mj_step / mj_forward): translation = p_W_frame (m), rotation = R_W_frame.
Eigen::Isometry3d FramePose(const RobotModel& model, const RobotData& data, int frame);

// J (6 x nv): [v_W; w_W] = J qvel for the frame origin: rows 0-2 linear velocity of the
// site origin in W (m/s), rows 3-5 angular velocity in W (rad/s). Needs kinematics current.
void FrameJacobian(const RobotModel& model, RobotData* data, int frame, Eigen::Ref<MatRM> J);

// Whole-body centre of mass p_W_com (m) = sum_b m_b p_W_b / sum_b m_b (mj_comPos result).
Vec3 CenterOfMass(const RobotModel& model, const RobotData& data);

// CoM of the robot plus a point load of `load_mass` kg at p_W_load (m): (M c + m p) / (M + m),
// M = RobotModel::Mass(). load_mass 0 gives CenterOfMass.
Vec3 CenterOfMassWithLoad(const RobotModel& model, const RobotData& data, double load_mass,
                          const Vec3& p_W_load);

// J_W_com (3 x nv): dp_W_com/dt = J qvel (m/s). Needs kinematics current.
void ComJacobian(const RobotModel& model, RobotData* data, Eigen::Ref<MatRM> J);

// tau_i = actuator_force of joints()[i] (N m) after mj_step/mj_forward; joint
// damping and armature are not included (the paper's Eq. 13 torques). tau has size
// joints().size().
void JointTorques(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::VectorXd> tau);

// tau_i = the torque MuJoCo's joint-limit constraints exert on joints()[i] (N m) in the last
// mj_step2 / mj_forward: sum over the constraint rows of type mjCNSTR_LIMIT_JOINT of that joint
// of efc_J[row, dof] * efc_force[row] (dense or sparse constraint Jacobian). It is the load a
// joint resting on its stop gets for free: a real robot's motor or structure carries it.
// 0 for a joint away from its limits. tau has size joints().size().
void JointLimitTorques(const RobotModel& model, const RobotData& data,
                       Eigen::Ref<Eigen::VectorXd> tau);

// Actuated joint angles q_i = qpos[joints()[i].qpos_adr] (rad), size joints().size().
void JointPositions(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::VectorXd> q);

// Servo targets: ctrl[joints()[i].actuator_id] = q_target[i] (rad), clamped to the joint range.
void SetServoTargets(const RobotModel& model, RobotData* data,
                     const Eigen::Ref<const Eigen::VectorXd>& q_target);

// Resets the simulation state to home: mj_resetData, qpos = home_qpos, qvel = 0,
// servo targets = home joint angles, mocap bodies at their model positions, mj_forward.
void ResetToHome(const RobotModel& model, RobotData* data);

}  // namespace wbmo::robot
