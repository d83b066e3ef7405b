// Dynamics of the shipped model: standing still, and the squat-reach posture the
// lift-box experiment needs (hands at X > 0.15, Z < 0.30 on flat feet, CoM over the
// feet) exists within the joint limits and can be held in simulation with the box.
#include <cmath>
#include <cstdio>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "robot/test_robot.h"
#include "wbmo/robot/standing.h"

namespace wbmo::robot {
namespace {

using testing::Icub;

TEST(Standing, HoldsHomeForTenSecondsWithoutDrift) {
  const RobotModel& model = Icub();
  const StandResult r = SimulateStanding(model, 10.0);
  EXPECT_EQ(r.steps, 10000);
  EXPECT_NEAR(r.seconds, 10.0, 1e-9);
  EXPECT_LT(r.base_drift, 0.01);
  EXPECT_GT(r.min_base_height, model.home_qpos()[2] - 0.01);
  EXPECT_LT(r.max_tilt, 0.02);
  EXPECT_FALSE(r.touched_floor);
  EXPECT_TRUE(r.standing);
}

TEST(Standing, FallsWithoutActuation) {
  // The standing check can fail: with the servos switched off the robot collapses.
  const RobotModel& model = Icub();
  RobotData data(model);
  mjModel* m = mj_copyModel(nullptr, model.mj());
  m->opt.disableflags |= mjDSBL_ACTUATION;
  for (int k = 0; k < 3000; ++k) mj_step(m, data.mj());
  EXPECT_LT(data.mj()->qpos[2], 0.8 * model.home_qpos()[2]);
  mj_deleteModel(m);
}

// A squat-reach posture by damped least squares on the tasks: both soles at their home
// pose (flat), hands at (x, +-y, z), CoM over the sole centres, waist lowered, a weak
// pull to the starting crouch; joints clamped into their ranges after every step.
struct SquatTargets {
  double hand_x = 0.20, hand_y = 0.09, hand_z = 0.25;  // m, world
  double com_x = 0.0;                                  // m
  double waist_height = 0.467;                         // m, world (0.15 m below straight legs)
};

Eigen::VectorXd SolveSquatReach(const RobotModel& model, const SquatTargets& t) {
  const mjModel* m = model.mj();
  const int nv = model.nv();
  RobotData data(model);
  Eigen::VectorXd q = model.home_qpos();
  ForwardKinematics(model, &data, q);
  const int lf = model.FrameId("left_foot"), rf = model.FrameId("right_foot");
  const int lh = model.FrameId("left_hand"), rh = model.FrameId("right_hand");
  const int waist = model.FrameId("waist");
  const Eigen::Isometry3d X_lf = FramePose(model, data, lf), X_rf = FramePose(model, data, rf);
  const double waist_z = t.waist_height;
  // Start from a hand-chosen crouch (deep knees, torso forward, arms forward) so the
  // clamped iteration does not settle in a straight-legged stoop.
  const std::map<std::string, double> guess = {{"hip_pitch", 1.3},       {"knee", -1.6},
                                               {"ankle_pitch", 0.55},    {"torso_pitch", 0.6},
                                               {"shoulder_pitch", -1.2}, {"elbow", 0.4}};
  for (const Joint& j : model.joints()) {
    const std::string key = j.name.size() > 2 && j.name[1] == '_' ? j.name.substr(2) : j.name;
    if (guess.count(key)) q[j.qpos_adr] = guess.at(key);
  }
  // The base pitches forward by hip + knee + ankle pitch so the feet stay flat.
  const double beta = 1.3 - 1.6 + 0.55;
  q.segment<4>(3) << std::cos(beta / 2), 0.0, std::sin(beta / 2), 0.0;
  ForwardKinematics(model, &data, q);
  q.head<3>() += X_lf.translation() - FramePose(model, data, lf).translation();
  const Eigen::VectorXd q_guess = q;
  MatRM J(6, nv), Jc(3, nv);
  for (int it = 0; it < 400; ++it) {
    ForwardKinematics(model, &data, q);
    Mat H = Mat::Zero(nv, nv);
    Vec g = Vec::Zero(nv);
    auto add = [&](const Mat& Jt, const Vec& e, double w) {
      H += w * Jt.transpose() * Jt;
      g += w * Jt.transpose() * e;
    };
    for (const auto& [id, X] : {std::pair{lf, X_lf}, std::pair{rf, X_rf}}) {
      const Eigen::Isometry3d Xc = FramePose(model, data, id);
      const Eigen::AngleAxisd dR(X.linear() * Xc.linear().transpose());
      Vec e(6);
      e << X.translation() - Xc.translation(), dR.angle() * dR.axis();
      FrameJacobian(model, &data, id, J);
      add(J, e, 100.0);
    }
    for (const auto& [id, y] : {std::pair{lh, t.hand_y}, std::pair{rh, -t.hand_y}}) {
      FrameJacobian(model, &data, id, J);
      add(J.topRows(3), Vec3(t.hand_x, y, t.hand_z) - FramePose(model, data, id).translation(),
          1.0);
    }
    ComJacobian(model, &data, Jc);
    add(Jc.topRows(2), Vec(Eigen::Vector2d(t.com_x, 0.0) - CenterOfMass(model, data).head<2>()),
        10.0);
    FrameJacobian(model, &data, waist, J);
    add(J.block(2, 0, 1, nv),
        Vec::Constant(1, waist_z - FramePose(model, data, waist).translation().z()), 1.0);
    for (const Joint& j : model.joints()) {
      Mat Jj = Mat::Zero(1, nv);
      Jj(0, j.dof_adr) = 1.0;
      add(Jj, Vec::Constant(1, q_guess[j.qpos_adr] - q[j.qpos_adr]), 1e-4);
    }
    H.diagonal().array() += 1e-4;
    Vec dq = H.ldlt().solve(g);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.1) dq *= 0.1 / step;
    mj_integratePos(m, q.data(), dq.data(), 1.0);
    for (const Joint& j : model.joints())
      q[j.qpos_adr] = std::clamp(q[j.qpos_adr], j.lower + 1e-3, j.upper - 1e-3);
  }
  return q;
}

struct SquatPoint {
  Vec3 left_hand, right_hand, com, waist;
  Eigen::Isometry3d left_foot, right_foot;
};

SquatPoint Measure(const RobotModel& model, RobotData* data) {
  auto X = [&](const char* role) { return FramePose(model, *data, model.FrameId(role)); };
  return {X("left_hand").translation(),
          X("right_hand").translation(),
          CenterOfMass(model, *data),
          X("waist").translation(),
          X("left_foot"),
          X("right_foot")};
}

// Half-length and half-width of the sole boxes, m (icub.xml).
constexpr double kSoleHalfLength = 0.08;
constexpr double kSoleHalfWidth = 0.035;

TEST(SquatReach, PostureExistsWithinLimitsOnFlatFeet) {
  const RobotModel& model = Icub();
  const Eigen::VectorXd q = SolveSquatReach(model, SquatTargets{});
  RobotData data(model);
  ForwardKinematics(model, &data, model.home_qpos());
  const SquatPoint home = Measure(model, &data);
  ForwardKinematics(model, &data, q);
  const SquatPoint s = Measure(model, &data);

  // Feet flat and where they were.
  for (const auto& [now, then] :
       {std::pair{s.left_foot, home.left_foot}, std::pair{s.right_foot, home.right_foot}}) {
    EXPECT_LT((now.translation() - then.translation()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(now.linear() * then.linear().transpose()).angle(), 1e-3);
  }
  // The grasp region of Eqs. 15-16, both hands, symmetric.
  for (const Vec3& h : {s.left_hand, s.right_hand}) {
    EXPECT_GT(h.x(), 0.15);
    EXPECT_LT(h.z(), 0.30);
  }
  EXPECT_NEAR(s.left_hand.x(), s.right_hand.x(), 1e-6);
  EXPECT_NEAR(s.left_hand.z(), s.right_hand.z(), 1e-6);
  // CoM projection inside the support polygon (with a 2 cm margin in X).
  EXPECT_LT(std::abs(s.com.x() - home.left_foot.translation().x()), kSoleHalfLength - 0.02);
  EXPECT_LT(std::abs(s.com.y()), home.left_foot.translation().y() + kSoleHalfWidth);
  // Within the joint ranges.
  for (const Joint& j : model.joints()) {
    EXPECT_GE(q[j.qpos_adr], j.lower) << j.name;
    EXPECT_LE(q[j.qpos_adr], j.upper) << j.name;
  }
  // Waist at the squat-reach height, 0.15 m below the straight-leg height.
  EXPECT_NEAR(s.waist.z(), 0.467, 0.03);

  std::string joints;
  for (const Joint& j : model.joints()) joints += fmt::format("{}={:.3f} ", j.name, q[j.qpos_adr]);
  ::testing::Test::RecordProperty("squat_reach_q", joints);
  std::printf(
      "squat-reach: hands (%.3f, +-%.3f, %.3f), CoM (%.3f, %.3f, %.3f), waist z %.3f\n  %s\n",
      s.left_hand.x(), s.left_hand.y(), s.left_hand.z(), s.com.x(), s.com.y(), s.com.z(),
      s.waist.z(), joints.c_str());
}

TEST(SquatReach, ServoedSquatHoldsTheBoxAndStaysStanding) {
  const RobotModel& model = Icub();
  const mjModel* m = model.mj();
  const Eigen::VectorXd q_squat = SolveSquatReach(model, SquatTargets{});
  RobotData data(model);
  mjData* d = data.mj();
  const SquatPoint home = Measure(model, &data);
  const int n = static_cast<int>(model.joints().size());
  Eigen::VectorXd q0(n), q1(n), target(n), tau(n);
  JointPositions(model, data, q0);
  for (int i = 0; i < n; ++i) q1[i] = q_squat[model.joints()[i].qpos_adr];

  // 2 s smooth move to the squat, 0.5 s settle, then 1.5 s holding the 1 kg box's weight
  // on the hands.
  const double box_weight = m->body_mass[mj_name2id(m, mjOBJ_BODY, "box")] * kGravity;
  double max_ratio = 0.0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    const double t = k * m->opt.timestep;
    const double u = std::min(1.0, t / 2.0);
    const double s = u * u * (3 - 2 * u);
    target = q0 + s * (q1 - q0);
    SetServoTargets(model, &data, target);
    if (t >= 2.5) {
      for (const char* hand : {"left_hand", "right_hand"})
        d->xfrc_applied[6 * m->site_bodyid[model.FrameId(hand)] + 2] = -0.5 * box_weight;
    }
    mj_step(m, d);
    JointTorques(model, data, tau);
    if (t >= 2.5) {
      for (int i = 0; i < n; ++i)
        max_ratio = std::max(max_ratio, std::abs(tau[i]) / model.joints()[i].torque_limit);
    }
    ASSERT_GT(d->qpos[2], 0.3) << "fell at t = " << t;
  }
  mj_forward(m, d);
  const SquatPoint s = Measure(model, &data);
  for (const Vec3& h : {s.left_hand, s.right_hand}) {
    EXPECT_GT(h.x(), 0.15);
    EXPECT_LT(h.z(), 0.30);
  }
  // Feet stayed put and flat; CoM over them.
  for (const auto& [now, then] :
       {std::pair{s.left_foot, home.left_foot}, std::pair{s.right_foot, home.right_foot}}) {
    EXPECT_LT((now.translation() - then.translation()).norm(), 0.01);
    EXPECT_LT(Eigen::AngleAxisd(now.linear() * then.linear().transpose()).angle(), 0.05);
  }
  EXPECT_LT(std::abs(s.com.x()), kSoleHalfLength);
  // No servo saturated while holding the box.
  EXPECT_LT(max_ratio, 1.0);
  ::testing::Test::RecordProperty("max_torque_ratio_with_box", fmt::format("{:.3f}", max_ratio));
}

}  // namespace
}  // namespace wbmo::robot
