// Effort accounting: the torque that MuJoCo's joint-limit constraints put on a joint resting
// on its stop (robot::JointLimitTorques), which the paper's Eq. 13 must not get for free.
#include <cmath>

#include <gtest/gtest.h>

#include "robot/test_robot.h"
#include "wbmo/robot/robot_data.h"

namespace wbmo::robot {
namespace {

using testing::Icub;

TEST(JointLimitTorques, AJointPushedOntoItsStopShowsTheStopsTorque) {
  const RobotModel& model = Icub();
  RobotData data(model);
  ResetToHome(model, &data);
  const int elbow = model.JointIndex("l_elbow");
  const Joint& j = model.joints()[static_cast<std::size_t>(elbow)];
  // An external 6 N m on the elbow towards its lower stop, the servo holding the lower limit:
  // the forearm rests on the stop and the stop carries the load.
  Eigen::VectorXd target(static_cast<Eigen::Index>(model.joints().size()));
  JointPositions(model, data, target);
  target[elbow] = j.lower;
  SetServoTargets(model, &data, target);
  data.mj()->qfrc_applied[j.dof_adr] = -6.0;
  for (int i = 0; i < 1000; ++i) mj_step(model.mj(), data.mj());
  Eigen::VectorXd limit(target.size()), actuator(target.size());
  JointLimitTorques(model, data, limit);
  JointTorques(model, data, actuator);
  // The elbow rests on its stop, and the stop's torque is the whole constraint torque on that
  // dof (no contact acts through the elbow).
  EXPECT_NEAR(data.mj()->qpos[j.qpos_adr], j.lower, 0.02);
  EXPECT_GT(std::abs(limit[elbow]), 1.0);
  EXPECT_NEAR(limit[elbow], data.mj()->qfrc_constraint[j.dof_adr], 1e-9);
  EXPECT_GT(limit[elbow], 1.0);  // pushing back against the applied torque
  // Joints away from their limits get none.
  const int knee = model.JointIndex("l_knee");
  EXPECT_EQ(limit[knee], 0.0);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(JointLimitTorques(model, data, wrong), Error);
}

}  // namespace
}  // namespace wbmo::robot
