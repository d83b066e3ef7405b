#include "wbmo/robot/robot_data.h"

#include <algorithm>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::robot {
namespace {

// Root body of the floating base (the body carrying joint 0, the free joint).
int RootBody(const mjModel* m) { return m->jnt_bodyid[0]; }

void CheckShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw Error(fmt::format("{}: expected a {} x {} matrix, got {} x {}", what, want_rows,
                            want_cols, rows, cols));
}

}  // namespace

RobotData::RobotData(const RobotModel& model)
    : data_(mj_makeData(model.mj())), jacp_(3, model.nv()), jacr_(3, model.nv()) {
  if (!data_) throw Error("RobotData: MuJoCo could not allocate mjData");
  jacp_.setZero();
  jacr_.setZero();
  ResetToHome(model, this);
}

void ForwardKinematics(const RobotModel& model, RobotData* data, const Eigen::VectorXd& qpos) {
  const mjModel* m = model.mj();
  if (qpos.size() != m->nq)
    throw Error(fmt::format("ForwardKinematics: qpos has {} entries, the model nq = {}",
                            qpos.size(), m->nq));
  mjData* d = data->mj();
  mju_copy(d->qpos, qpos.data(), m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

Eigen::Isometry3d FramePose(const RobotModel& model, const RobotData& data, int frame) {
  (void)model;
  const mjData* d = data.mj();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Map<const Vec3>(d->site_xpos + 3 * frame);
  X.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * frame);
  return X;
}

void FrameJacobian(const RobotModel& model, RobotData* data, int frame, Eigen::Ref<MatRM> J) {
  const mjModel* m = model.mj();
  CheckShape("FrameJacobian", J.rows(), J.cols(), 6, m->nv);
  mj_jacSite(m, data->mj(), data->jacp().data(), data->jacr().data(), frame);
  J.topRows<3>() = data->jacp();
  J.bottomRows<3>() = data->jacr();
}

Vec3 CenterOfMass(const RobotModel& model, const RobotData& data) {
  const int b = RootBody(model.mj());
  return Eigen::Map<const Vec3>(data.mj()->subtree_com + 3 * b);
}

void ComJacobian(const RobotModel& model, RobotData* data, Eigen::Ref<MatRM> J) {
  const mjModel* m = model.mj();
  CheckShape("ComJacobian", J.rows(), J.cols(), 3, m->nv);
  mj_jacSubtreeCom(m, data->mj(), data->jacp().data(), RootBody(m));
  J = data->jacp();
}

void JointTorques(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::VectorXd> tau) {
  const auto& joints = model.joints();
  if (tau.size() != static_cast<Eigen::Index>(joints.size()))
    throw Error(fmt::format("JointTorques: tau has {} entries, the robot has {} joints", tau.size(),
                            joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i)
    tau[static_cast<Eigen::Index>(i)] = data.mj()->actuator_force[joints[i].actuator_id];
}

Vec3 CenterOfMassWithLoad(const RobotModel& model, const RobotData& data, double load_mass,
                          const Vec3& p_W_load) {
  const Vec3 c = CenterOfMass(model, data);
  if (load_mass <= 0.0) return c;
  return (model.Mass() * c + load_mass * p_W_load) / (model.Mass() + load_mass);
}

void JointLimitTorques(const RobotModel& model, const RobotData& data,
                       Eigen::Ref<Eigen::VectorXd> tau) {
  const auto& joints = model.joints();
  if (tau.size() != static_cast<Eigen::Index>(joints.size()))
    throw Error(fmt::format("JointLimitTorques: tau has {} entries, the robot has {} joints",
                            tau.size(), joints.size()));
  tau.setZero();
  const mjModel* m = model.mj();
  const mjData* d = data.mj();
  const bool sparse = mj_isSparse(m);
  for (int r = 0; r < d->nefc; ++r) {
    if (d->efc_type[r] != mjCNSTR_LIMIT_JOINT) continue;
    const int joint = d->efc_id[r];
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (joints[i].joint_id != joint) continue;
      const int dof = joints[i].dof_adr;
      double j = 0.0;
      if (sparse) {
        for (int a = d->efc_J_rowadr[r]; a < d->efc_J_rowadr[r] + d->efc_J_rownnz[r]; ++a)
          if (d->efc_J_colind[a] == dof) j = d->efc_J[a];
      } else {
        j = d->efc_J[static_cast<std::size_t>(r) * static_cast<std::size_t>(m->nv) +
                     static_cast<std::size_t>(dof)];
      }
      tau[static_cast<Eigen::Index>(i)] += j * d->efc_force[r];
      break;
    }
  }
}

void JointPositions(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::VectorXd> q) {
  const auto& joints = model.joints();
  if (q.size() != static_cast<Eigen::Index>(joints.size()))
    throw Error(fmt::format("JointPositions: q has {} entries, the robot has {} joints", q.size(),
                            joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i)
    q[static_cast<Eigen::Index>(i)] = data.mj()->qpos[joints[i].qpos_adr];
}

void SetServoTargets(const RobotModel& model, RobotData* data,
                     const Eigen::Ref<const Eigen::VectorXd>& q_target) {
  const auto& joints = model.joints();
  if (q_target.size() != static_cast<Eigen::Index>(joints.size()))
    throw Error(fmt::format("SetServoTargets: {} targets, the robot has {} joints", q_target.size(),
                            joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = joints[i];
    data->mj()->ctrl[j.actuator_id] =
        std::clamp(q_target[static_cast<Eigen::Index>(i)], j.lower, j.upper);
  }
}

void ResetToHome(const RobotModel& model, RobotData* data) {
  const mjModel* m = model.mj();
  mjData* d = data->mj();
  mj_resetData(m, d);
  mju_copy(d->qpos, model.home_qpos().data(), m->nq);
  for (const Joint& j : model.joints()) d->ctrl[j.actuator_id] = d->qpos[j.qpos_adr];
  mj_forward(m, d);
}

}  // namespace wbmo::robot
