// A URDF robot: free joint, PD servos, sites and floor added on load (urdf_import.h).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

namespace fs = std::filesystem;

// A copy of tests/data/robot/urdf_biped with its robot.urdf edited by `edit`, in a folder
// removed at destruction.
class EditedBiped {
 public:
  EditedBiped(const std::string& tag, const std::function<std::string(std::string)>& edit)
      : dir_(fs::temp_directory_path() /
             ("wbmo_urdftest_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path src = fs::path(DataDir()) / "urdf_biped";
    fs::copy_file(src / "robot.yaml", dir_ / "robot.yaml");
    std::ifstream in(src / "robot.urdf");
    std::stringstream ss;
    ss << in.rdbuf();
    std::ofstream(dir_ / "robot.urdf") << edit(ss.str());
  }
  ~EditedBiped() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string dir() const { return dir_.string(); }

 private:
  fs::path dir_;
};

std::string InsertBefore(std::string text, const std::string& at, const std::string& what) {
  const std::size_t p = text.find(at);
  if (p == std::string::npos) throw std::runtime_error("test: '" + at + "' not found");
  return text.insert(p, what);
}

// The model in MuJoCo's binary format (mj_saveModel), for comparing two models.
std::vector<char> Bytes(const mjModel* m) {
  std::vector<char> buffer(static_cast<std::size_t>(mj_sizeModel(m)));
  mj_saveModel(m, nullptr, buffer.data(), static_cast<int>(buffer.size()));
  return buffer;
}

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

TEST(Urdf, RobotTagInACommentChangesNothing) {
  // The extension goes into the <robot> element, not into a comment that mentions one.
  const EditedBiped edited("comment", [](std::string urdf) {
    return InsertBefore(std::move(urdf), "<robot name=\"urdf_biped\">",
                        "<!-- An older copy: <robot name=\"old\"> <link name=\"x\"/> -->\n");
  });
  const RobotModel model = RobotModel::Load(edited.dir());
  const RobotModel shipped = RobotModel::Load(DataDir() + "/urdf_biped");
  EXPECT_EQ(Bytes(model.mj()), Bytes(shipped.mj()));
  for (const auto& role : FrameRoles()) EXPECT_GE(model.FrameId(role), 0) << role;
}

TEST(Urdf, ALinkNamedFloorIsABodyAndTheFloorPlaneIsStillAdded) {
  // MuJoCo names are per object type: the link becomes a body "floor" of the robot and the
  // importer's floor is the plane geom "floor" of the world body, as for any URDF.
  const EditedBiped edited("floor", [](std::string urdf) {
    return InsertBefore(std::move(urdf), "</robot>",
                        "  <link name=\"floor\"/>\n"
                        "  <joint name=\"floor_fixed\" type=\"fixed\">\n"
                        "    <parent link=\"base\"/><child link=\"floor\"/><origin xyz=\"0 0 "
                        "-0.05\"/>\n"
                        "  </joint>\n");
  });
  const RobotModel model = RobotModel::Load(edited.dir());
  const mjModel* m = model.mj();
  const int body = mj_name2id(m, mjOBJ_BODY, "floor");
  ASSERT_GE(body, 0);
  EXPECT_EQ(m->body_parentid[body], mj_name2id(m, mjOBJ_BODY, "base"));
  const int plane = mj_name2id(m, mjOBJ_GEOM, "floor");
  ASSERT_GE(plane, 0);
  EXPECT_EQ(m->geom_type[plane], mjGEOM_PLANE);
  EXPECT_EQ(m->geom_bodyid[plane], 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_LIGHT, "top"), 0);
  EXPECT_TRUE(SimulateStanding(model, 1.0).standing);
}

TEST(Urdf, MalformedXmlNamesTheFileAndLine) {
  const EditedBiped edited("malformed", [](std::string urdf) {
    return InsertBefore(std::move(urdf), "<link name=\"torso\">", "<link name=\"broken\">\n");
  });
  const std::string err = ErrorOf([&] { RobotModel::Load(edited.dir()); });
  EXPECT_THAT(err, HasSubstr("robot.urdf:"));
  EXPECT_THAT(err, HasSubstr("not well-formed XML"));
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
