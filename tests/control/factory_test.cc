// Tasks and limits from the config (control/factory.h) and the Limit contract
// (control/limits/limit.h): bounds tighten in list order, rows keep their blocks.
#include "wbmo/control/factory.h"

#include <limits>

#include <gtest/gtest.h>

#include "control/control_test_util.h"
#include "wbmo/control/limits/com_support.h"
#include "wbmo/control/limits/joint_limits.h"
#include "wbmo/control/tasks/com_task.h"
#include "wbmo/control/tasks/frame_task.h"
#include "wbmo/control/tasks/joint_task.h"

namespace wbmo::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const TaskConfig& Entry(const ControllerConfig& c, const std::string& name) {
  for (const TaskConfig& t : c.tasks)
    if (t.name == name) return t;
  throw Error("no task " + name);
}

TEST(MakeTask, BuildsEachTypeWithItsGainAndSaturation) {
  const robot::RobotModel& model = testing::IcubModel();
  const ControllerConfig& s1 = testing::S1Config();
  const auto foot = MakeTask(model, Entry(s1, "LeftFoot"));
  ASSERT_NE(dynamic_cast<const FrameTask*>(foot.get()), nullptr);
  EXPECT_EQ(foot->name(), "LeftFoot");
  EXPECT_EQ(foot->dim(), 6);
  EXPECT_EQ(static_cast<const FrameTask&>(*foot).frame(), model.FrameId("left_foot"));
  EXPECT_DOUBLE_EQ(foot->gain(), 200.0);
  EXPECT_EQ(foot->max_error(), 0.0);
  const auto waist = MakeTask(model, Entry(s1, "Waist"));
  EXPECT_EQ(waist->dim(), 1);  // z only (the paper's waist task)
  EXPECT_DOUBLE_EQ(waist->max_error(), 0.05);
  const auto com = MakeTask(model, Entry(s1, "CoM"));
  ASSERT_NE(dynamic_cast<const ComTask*>(com.get()), nullptr);
  EXPECT_EQ(com->dim(), 2);
  const auto head = MakeTask(model, Entry(s1, "Head"));
  ASSERT_NE(dynamic_cast<const JointTask*>(head.get()), nullptr);
  EXPECT_EQ(head->dim(), static_cast<int>(model.GroupJoints("neck").size()));
  TaskConfig all = Entry(s1, "Head");
  all.group = "all";
  EXPECT_EQ(MakeTask(model, all)->dim(), static_cast<int>(model.joints().size()));
}

TEST(MakeLimits, JointLimitsThenTheComSupport) {
  const robot::RobotModel& model = testing::IcubModel();
  ControllerConfig c = testing::S1Config();
  auto limits = MakeLimits(model, c);
  ASSERT_EQ(limits.size(), 1u);
  EXPECT_NE(dynamic_cast<const JointLimits*>(limits[0].get()), nullptr);
  EXPECT_EQ(limits[0]->num_rows(), 0);
  c.com_support = true;
  limits = MakeLimits(model, c);
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_NE(dynamic_cast<const JointLimits*>(limits[0].get()), nullptr);
  EXPECT_NE(dynamic_cast<const ComSupportLimit*>(limits[1].get()), nullptr);
  EXPECT_EQ(limits[1]->num_rows(), ComSupportLimit::kMaxRows);
  c.com_support = false;
  c.joint_limits.position = c.joint_limits.velocity = false;
  EXPECT_TRUE(MakeLimits(model, c).empty());
}

TEST(Limits, BoundsTightenAndRowsKeepTheirBlock) {
  const robot::RobotModel& model = testing::IcubModel();
  const int nv = model.nv();
  Rng rng(5);
  const Vec q = testing::RandomConfiguration(model, rng, 0.5);
  robot::RobotData data(model);
  robot::ForwardKinematics(model, &data, q);
  const JointLimits joints(model, JointLimitOptions{});
  // From +-inf: the joint limits alone, the base free.
  Vec lb = Vec::Constant(nv, -kInf), ub = Vec::Constant(nv, kInf);
  joints.ComputeBounds(model, data, q, 0.005, lb, ub);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(lb[i] == -kInf && ub[i] == kInf);
  for (const robot::Joint& j : model.joints()) {
    EXPECT_LE(lb[j.dof_adr], ub[j.dof_adr]) << j.name;
    EXPECT_LE(ub[j.dof_adr], j.velocity_limit) << j.name;
  }
  // From bounds another limit gave: the intersection.
  Vec lb2 = Vec::Constant(nv, -0.01), ub2 = Vec::Constant(nv, 0.01);
  joints.ComputeBounds(model, data, q, 0.005, lb2, ub2);
  for (int a = 0; a < nv; ++a) {
    EXPECT_EQ(lb2[a], std::max(lb[a], -0.01)) << a;
    EXPECT_EQ(ub2[a], std::min(ub[a], 0.01)) << a;
  }
  // The controller's rows are the CoM support's, computed at the same kinematics.
  ControllerConfig c = testing::S1Config();
  c.com_support = true;
  Controller ctl(model, c);
  ASSERT_EQ(ctl.num_limits(), 2);
  ctl.ComputeTasks(q);
  ComSupportLimit support(model, c.support);
  Mat G(ComSupportLimit::kMaxRows, nv);
  Vec h(ComSupportLimit::kMaxRows);
  robot::RobotData data2(model);
  robot::ForwardKinematics(model, &data2, q);
  support.ComputeRows(model, &data2, ctl.control_period(), G, h);
  EXPECT_EQ(ctl.inequality_matrix(), G);
  EXPECT_EQ(ctl.inequality_bound(), h);
  EXPECT_EQ(ctl.lower_bounds(), lb);
  EXPECT_EQ(ctl.upper_bounds(), ub);
}

}  // namespace
}  // namespace wbmo::control
