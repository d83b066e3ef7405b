// The shipped iCub-sized model and the robot.yaml loader.
#include <cmath>
#include <fstream>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "robot/test_robot.h"

namespace wbmo::robot {
namespace {

using ::testing::AllOf;
using testing::DataDir;
using testing::ErrorOf;
using ::testing::HasSubstr;
using testing::Icub;
using testing::IcubDir;

constexpr double kDeg = M_PI / 180.0;

TEST(IcubModel, MassHeightAndComAsPublished) {
  const RobotModel& model = Icub();
  // PAPER.md "iCub facts": 33.06 kg, ~1.07 m, CoM 0.543 m; issue 2 ranges.
  EXPECT_NEAR(model.Mass(), 33.0, 0.5);
  EXPECT_GE(model.height(), 1.04);
  EXPECT_LE(model.height(), 1.10);
  EXPECT_GE(model.com_height(), 0.50);
  EXPECT_LE(model.com_height(), 0.58);
  EXPECT_EQ(model.nq(), 7 + 28);
  EXPECT_EQ(model.nv(), 6 + 28);
  EXPECT_EQ(model.joints().size(), 28u);
  EXPECT_DOUBLE_EQ(model.timestep(), 0.001);
}

TEST(IcubModel, HomePostureInTheWorldFrame) {
  const RobotModel& model = Icub();
  RobotData data(model);
  auto pos = [&](const std::string& role) -> Vec3 {
    return FramePose(model, data, model.FrameId(role)).translation();
  };
  const Vec3 lf = pos("left_foot"), rf = pos("right_foot");
  // Origin on the floor midway between the sole centres; soles flat on the floor.
  EXPECT_NEAR(lf.z(), 0.0, 1e-9);
  EXPECT_NEAR(rf.z(), 0.0, 1e-9);
  EXPECT_NEAR((0.5 * (lf + rf)).head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(lf.y(), 0.07, 1e-3);  // hip centres 0.140 m apart
  for (const char* foot : {"left_foot", "right_foot"}) {
    const Mat3 R = FramePose(model, data, model.FrameId(foot)).linear();
    EXPECT_NEAR((R - Mat3::Identity()).norm(), 0.0, 1e-9) << foot;
  }
  // Hands at Z 0.45-0.55 m (Eq. 17 needs them above 0.40 m), slightly forward.
  for (const char* hand : {"left_hand", "right_hand"}) {
    EXPECT_GE(pos(hand).z(), 0.45) << hand;
    EXPECT_LE(pos(hand).z(), 0.55) << hand;
    EXPECT_GT(pos(hand).x(), 0.0) << hand;
  }
  EXPECT_NEAR(pos("left_hand").x(), pos("right_hand").x(), 1e-12);
  EXPECT_NEAR(pos("left_hand").y(), -pos("right_hand").y(), 1e-12);
  EXPECT_GT(pos("head").z(), 0.9);
  // CoM over the support polygon, near the sole centres.
  const Vec3 com = model.home_com();
  EXPECT_LT(std::abs(com.x()), 0.03);
  EXPECT_LT(std::abs(com.y()), 1e-9);
  EXPECT_DOUBLE_EQ(com.z(), model.com_height());
  ::testing::Test::RecordProperty("home_hand_z", std::to_string(pos("left_hand").z()));
}

// Published ranges (deg) and torque limits (N m) of PAPER.md; torso, neck and arm
// torques and the neck ranges are our documented choices (models/icub/README.md).
struct Expected {
  double lo, hi, torque, velocity;
  const char* group;
};
const std::map<std::string, Expected>& ExpectedJoints() {
  static const std::map<std::string, Expected> e = {
      {"hip_pitch", {-45, 134, 55.5, 5.1, "hips"}},
      {"hip_roll", {-20, 120, 37, 7.6, "hips"}},
      {"hip_yaw", {-80, 80, 37, 7.6, "hips"}},
      {"knee", {-124, 4, 37, 7.6, "knees"}},
      {"ankle_pitch", {-35, 35, 37, 7.6, "ankles"}},
      {"ankle_roll", {-25, 25, 37, 7.6, "ankles"}},
      {"torso_pitch", {-20, 70, 55.5, 5.1, "torso"}},
      {"torso_roll", {-30, 30, 37, 5.1, "torso"}},
      {"torso_yaw", {-50, 50, 37, 5.1, "torso"}},
      {"neck_pitch", {-40, 30, 8, 7.0, "neck"}},
      {"neck_roll", {-20, 20, 8, 7.0, "neck"}},
      {"neck_yaw", {-45, 45, 8, 7.0, "neck"}},
      {"shoulder_pitch", {-95.5, 10, 25, 7.0, "shoulders"}},
      {"shoulder_roll", {0, 160.8, 25, 7.0, "shoulders"}},
      {"shoulder_yaw", {-37, 80, 25, 7.0, "shoulders"}},
      {"elbow", {15, 106, 15, 7.0, "elbows"}},
      {"wrist_prosup", {-60, 60, 3, 7.0, "wrists"}},
  };
  return e;
}

TEST(IcubModel, JointRangesLimitsAndGroupsAsDocumented) {
  const RobotModel& model = Icub();
  const YAML::Node yaml = YAML::LoadFile(IcubDir() + "/robot.yaml");
  int checked = 0;
  for (const Joint& j : model.joints()) {
    std::string key = j.name;
    if (key.rfind("l_", 0) == 0 || key.rfind("r_", 0) == 0) key = key.substr(2);
    ASSERT_TRUE(ExpectedJoints().count(key)) << j.name;
    const Expected& e = ExpectedJoints().at(key);
    EXPECT_NEAR(j.lower, e.lo * kDeg, 1e-9) << j.name;
    EXPECT_NEAR(j.upper, e.hi * kDeg, 1e-9) << j.name;
    EXPECT_DOUBLE_EQ(j.torque_limit, e.torque) << j.name;
    EXPECT_DOUBLE_EQ(j.velocity_limit, e.velocity) << j.name;
    // The same numbers as robot.yaml documents them.
    EXPECT_DOUBLE_EQ(j.torque_limit, yaml["limits"][j.name]["torque"].as<double>()) << j.name;
    EXPECT_DOUBLE_EQ(j.velocity_limit, yaml["limits"][j.name]["velocity"].as<double>()) << j.name;
    // The MuJoCo actuator enforces the torque limit.
    const mjModel* m = model.mj();
    EXPECT_TRUE(m->actuator_forcelimited[j.actuator_id]);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * j.actuator_id + 1], e.torque);
    EXPECT_THAT(j.groups, ::testing::ElementsAre(e.group)) << j.name;
    EXPECT_GT(j.kp, 0.0);
    EXPECT_GT(j.kv, 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 28);
  EXPECT_EQ(model.GroupJoints("hips").size(), 6u);
  EXPECT_EQ(model.GroupJoints("torso").size(), 3u);
  EXPECT_EQ(model.GroupJoints("shoulders").size(), 6u);
  EXPECT_EQ(model.GroupJoints("knees").size(), 2u);
  EXPECT_EQ(model.GroupJoints("ankles").size(), 4u);
  EXPECT_EQ(model.GroupJoints("elbows").size(), 2u);
  EXPECT_EQ(model.GroupJoints("wrists").size(), 2u);
  EXPECT_EQ(model.GroupJoints("neck").size(), 3u);
  EXPECT_THROW(model.GroupJoints("tail"), Error);
}

TEST(IcubModel, ChainsFramesAndPayload) {
  const RobotModel& model = Icub();
  // PAPER.md: thigh 0.2345, shank 0.2005, ankle-sole 0.0645 (sole centre 0.03 ahead);
  // upper arm 0.160, forearm 0.143, wrist-hand 0.064; shoulders 0.175 above the root.
  EXPECT_NEAR(model.ChainLength("leg"), 0.2345 + 0.2005 + std::hypot(0.0645, 0.03), 1e-6);
  EXPECT_NEAR(model.ChainLength("arm"), 0.160 + 0.143 + 0.064, 1e-9);
  EXPECT_NEAR(model.ChainLength("trunk"), 0.175, 1e-9);
  EXPECT_THROW(model.ChainLength("tail"), Error);
  for (const auto& role : FrameRoles()) EXPECT_GE(model.FrameId(role), 0) << role;
  EXPECT_THROW(model.FrameId("left_knee"), Error);
  EXPECT_EQ(model.frames().at("left_hand"), "l_palm");

  // The lift task's box in the MJCF: a 1 kg mocap body, no degrees of freedom, colliding
  // with nothing, on the floor 0.20-0.25 m in front of the ankles.
  const mjModel* m = model.mj();
  const int box = mj_name2id(m, mjOBJ_BODY, "box");
  ASSERT_GE(box, 0);
  EXPECT_GE(m->body_mocapid[box], 0);
  EXPECT_EQ(m->body_jntnum[box], 0);
  EXPECT_NEAR(m->body_mass[box], 1.0, 1e-12);
  const int g = m->body_geomadr[box];
  EXPECT_EQ(m->geom_contype[g], 0);
  EXPECT_EQ(m->geom_conaffinity[g], 0);
  EXPECT_NEAR(m->geom_size[3 * g + 2], 0.075, 1e-12);
  RobotData data(model);
  const double ankle_x = data.mj()->xpos[3 * mj_name2id(m, mjOBJ_BODY, "l_ankle_1")];
  const double box_x = data.mj()->xpos[3 * box];
  EXPECT_GE(box_x - ankle_x, 0.20);
  EXPECT_LE(box_x - ankle_x, 0.25);
  EXPECT_NEAR(data.mj()->xpos[3 * box + 2], 0.075, 1e-12);
  // The hand sites are on different bodies (the box's weight goes to each).
  EXPECT_NE(m->site_bodyid[model.FrameId("left_hand")], m->site_bodyid[model.FrameId("right_hand")]);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "side"), 0);
}

TEST(IcubModel, LoadsFromFolderOrYaml) {
  const RobotModel a = RobotModel::Load(IcubDir() + "/robot.yaml");
  EXPECT_EQ(a.name(), "icub");
  EXPECT_EQ(a.home_qpos(), Icub().home_qpos());
  EXPECT_DOUBLE_EQ(a.Mass(), Icub().Mass());
}

TEST(IcubModel, JointTorquesAreActuatorForcesWithinLimits) {
  const RobotModel& model = Icub();
  RobotData data(model);
  for (int k = 0; k < 200; ++k) mj_step(model.mj(), data.mj());
  Eigen::VectorXd tau(model.joints().size());
  JointTorques(model, data, tau);
  double sum = 0.0;
  for (std::size_t i = 0; i < model.joints().size(); ++i) {
    const Joint& j = model.joints()[i];
    EXPECT_EQ(tau[static_cast<Eigen::Index>(i)], data.mj()->actuator_force[j.actuator_id]);
    EXPECT_LE(std::abs(tau[static_cast<Eigen::Index>(i)]), j.torque_limit + 1e-12) << j.name;
    sum += std::abs(tau[static_cast<Eigen::Index>(i)]);
  }
  EXPECT_GT(sum, 0.5);  // gravity is being held
  // Servo targets are clamped into the range.
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.joints().size(), 100.0);
  SetServoTargets(model, &data, q);
  const Joint& knee = model.joints()[model.JointIndex("l_knee")];
  EXPECT_DOUBLE_EQ(data.mj()->ctrl[knee.actuator_id], knee.upper);
}

// Each bad robot.yaml of tests/data/robot gives one clear error naming file and key.
struct BadCase {
  const char* file;
  std::vector<std::string> expected;
  bool names_yaml = true;  // false: the error is in the model file, which it names
};

class BadRobotYaml : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadRobotYaml, ErrorNamesFileAndKey) {
  const BadCase& c = GetParam();
  const std::string path = DataDir() + "/" + c.file;
  ASSERT_TRUE(std::ifstream(path).good()) << path;
  const std::string err = ErrorOf([&] { RobotModel::Load(path); });
  if (c.names_yaml) {
    EXPECT_THAT(err, HasSubstr(c.file)) << err;
  }
  for (const auto& s : c.expected) EXPECT_THAT(err, HasSubstr(s)) << err;
}

INSTANTIATE_TEST_SUITE_P(
    Robot, BadRobotYaml,
    ::testing::Values(
        BadCase{"missing_role.yaml", {"frames.right_hand", "required key is missing"}},
        BadCase{"unknown_role_site.yaml", {":13: frames.left_hand", "no site named 'l_glove'"}},
        BadCase{"unknown_joint_in_group.yaml", {"groups.knees[1]", "unknown joint 'r_knees'"}},
        BadCase{"reserved_group.yaml", {"groups.all", "other than 'all'"}},
        BadCase{"unknown_key.yaml", {"colour", "unknown key"}},
        BadCase{"unknown_nested_key.yaml", {"limits.l_knee.effort", "unknown key"}},
        BadCase{"missing_model.yaml", {"model", "does not exist", "no_such_robot.xml"}},
        BadCase{"bad_chain_point.yaml", {"chains.arm[2]", "no body or site named 'l_wrist'"}},
        BadCase{"short_chain.yaml", {"chains.trunk", "at least two"}},
        BadCase{"home_out_of_range.yaml", {"home.l_knee", "outside"}},
        BadCase{"home_unknown_joint.yaml", {"home.l_tail", "unknown joint"}},
        BadCase{"missing_limit.yaml", {"limits", "missing entry for joint 'neck_yaw'"}},
        BadCase{"torque_mismatch.yaml", {"limits.l_hip_pitch.torque", "differs"}},
        BadCase{"syntax_error.yaml", {"YAML syntax error"}},
        BadCase{"not_a_servo/robot.yaml", {"tiny.xml", "l_knee", "not a PD position servo"}, false},
        BadCase{"no_free_joint/robot.yaml", {"tiny.xml", "free joint"}, false}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(RobotYaml, MissingRobotFolderIsAnError) {
  const std::string err = ErrorOf([] { RobotModel::Load("/nonexistent/robot"); });
  EXPECT_THAT(err, AllOf(HasSubstr("/nonexistent/robot"), HasSubstr("no such robot")));
}

}  // namespace
}  // namespace wbmo::robot
