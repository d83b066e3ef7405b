// A URDF robot: free joint, PD servos, sites and floor added on load (urdf_import.h).
#include <unistd.h>

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/test_robot.h"
#include "wbmo/robot/standing.h"
#include "wbmo/robot/urdf_import.h"

namespace wbmo::robot {
namespace {

using testing::DataDir;
using testing::ErrorOf;
using ::testing::HasSubstr;

int TempFileCount() {
  int n = 0;
  const std::string prefix = "wbmo_urdf_" + std::to_string(::getpid()) + "_";
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) ++n;
  return n;
}

TEST(Urdf, LoadsWithFreeJointServosAndSites) {
  const int temp_before = TempFileCount();
  const RobotModel model = RobotModel::Load(DataDir() + "/urdf_biped");
  EXPECT_EQ(TempFileCount(), temp_before);  // temporary files removed
  const mjModel* m = model.mj();
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(model.nq(), 7 + 11);
  EXPECT_EQ(model.nv(), 6 + 11);
  ASSERT_EQ(model.joints().size(), 11u);
  EXPECT_NEAR(model.Mass(), 4 + 4 + 2 * (1 + 0.8 + 0.4 + 0.3 + 0.2), 1e-9);
  // Gains from robot.yaml, or the defaults kp = 10 tau_max, kv = 0.05 kp.
  const Joint& knee = model.joints()[model.JointIndex("l_knee")];
  EXPECT_DOUBLE_EQ(knee.kp, 400);
  EXPECT_DOUBLE_EQ(knee.kv, 8);
  EXPECT_DOUBLE_EQ(knee.torque_limit, 40);
  EXPECT_NEAR(knee.lower, -2.0, 1e-12);
  EXPECT_NEAR(knee.upper, 0.05, 1e-12);
  const Joint& elbow = model.joints()[model.JointIndex("r_elbow")];
  EXPECT_DOUBLE_EQ(elbow.kp, kDefaultUrdfKpPerTorque * 10);
  EXPECT_DOUBLE_EQ(elbow.kv, kDefaultUrdfKvPerKp * kDefaultUrdfKpPerTorque * 10);
  EXPECT_DOUBLE_EQ(m->dof_armature[elbow.dof_adr], kDefaultUrdfArmature);
  EXPECT_TRUE(m->actuator_forcelimited[elbow.actuator_id]);
  EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * elbow.actuator_id + 1], 10);
  // Fixed frame links survive as bodies carrying the role sites.
  RobotData data(model);
  for (const auto& role : FrameRoles()) EXPECT_GE(model.FrameId(role), 0) << role;
  const Vec3 lf = FramePose(model, data, model.FrameId("left_foot")).translation();
  EXPECT_NEAR(lf.z(), 0.0, 1e-9);
  EXPECT_NEAR(lf.y(), 0.05, 1e-9);
  EXPECT_NEAR(model.ChainLength("arm"), 0.28, 1e-9);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "floor"), 0);
}

TEST(Urdf, StandsAndItsJacobiansMatchFiniteDifferences) {
  const RobotModel model = RobotModel::Load(DataDir() + "/urdf_biped/robot.yaml");
  const StandResult r = SimulateStanding(model, 2.0);
  EXPECT_TRUE(r.standing);
  EXPECT_LT(r.base_drift, 0.01);

  RobotData data(model);
  Rng rng(7);
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
    for (const auto& role : FrameRoles()) {
      const int f = model.FrameId(role);
      ForwardKinematics(model, &data, q);
      MatRM J(6, model.nv()), Jfd(6, model.nv());
      FrameJacobian(model, &data, f, J);
      for (int k = 0; k < model.nv(); ++k) {
        Eigen::VectorXd dv = Eigen::VectorXd::Zero(model.nv());
        dv[k] = 1;
        Eigen::VectorXd qp = q, qm = q;
        mj_integratePos(model.mj(), qp.data(), dv.data(), h);
        mj_integratePos(model.mj(), qm.data(), dv.data(), -h);
        ForwardKinematics(model, &data, qp);
        const Eigen::Isometry3d Xp = FramePose(model, data, f);
        ForwardKinematics(model, &data, qm);
        const Eigen::Isometry3d Xm = FramePose(model, data, f);
        const Eigen::AngleAxisd dR(Xp.linear() * Xm.linear().transpose());
        Jfd.block<3, 1>(0, k) = (Xp.translation() - Xm.translation()) / (2 * h);
        Jfd.block<3, 1>(3, k) = dR.angle() * dR.axis() / (2 * h);
      }
      EXPECT_LT((J - Jfd).norm() / J.norm(), 1e-6) << role;
    }
  }
}

TEST(Urdf, NeedsATorqueLimitPerJoint) {
  const std::string err = ErrorOf([] { RobotModel::Load(DataDir() + "/urdf_no_torque.yaml"); });
  EXPECT_THAT(err, HasSubstr("urdf_no_torque.yaml"));
  EXPECT_THAT(err, HasSubstr("limits.l_knee"));
  EXPECT_THAT(err, HasSubstr("torque limit"));
}

TEST(Urdf, GainsAreRejectedForMjcfModels) {
  // kp/kv belong to the MJCF actuators; robot.yaml may set them only for a URDF.
  const std::string err = ErrorOf([] { RobotModel::Load(DataDir() + "/mjcf_with_gains.yaml"); });
  EXPECT_THAT(err, HasSubstr("limits.l_elbow"));
  EXPECT_THAT(err, HasSubstr("only for URDF"));
}

}  // namespace
}  // namespace wbmo::robot
