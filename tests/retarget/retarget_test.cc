#include "wbmo/retarget/retarget.h"

#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "retarget/test_robot.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/body_model.h"
#include "wbmo/mocap/bvh.h"
#include "wbmo/mocap/floor_frame.h"

namespace wbmo::retarget {
namespace {

using ::testing::HasSubstr;

struct Case {
  mocap::Recording rec;
  mocap::SkeletonRoles roles;
  mocap::LiftWindow window;
};

Case Load(const std::string& id, double at, const mocap::BvhOptions& opt = {}) {
  Case c;
  c.rec = mocap::ReadBvh(test::CmuClip(id), opt);
  c.roles = mocap::DefaultRoles(c.rec);
  c.window = mocap::SelectLifts(
      c.rec, c.roles, mocap::ParseWindowSpec(at < 0 ? "auto" : fmt::format("auto@{}", at), {}), {},
      {})[0];
  return c;
}

TEST(Retarget, RatiosAreTheLengthQuotients) {
  const Case c = Load("26_11", -1);
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration d = Retarget(c.rec, c.roles, c.window, robot);
  const auto human = HumanChainLengths(c.rec, c.roles, c.window.begin);
  for (const char* chain : {"leg", "arm", "trunk"}) {
    EXPECT_DOUBLE_EQ(d.ratio.at(chain), robot.chain_length.at(chain) / human.at(chain)) << chain;
    EXPECT_DOUBLE_EQ(d.human_length.at(chain), human.at(chain));
    EXPECT_DOUBLE_EQ(d.robot_length.at(chain), robot.chain_length.at(chain));
  }
  EXPECT_DOUBLE_EQ(d.ratio.at("waist"), robot.chain_length.at("leg") / human.at("leg"));
  EXPECT_DOUBLE_EQ(d.ratio.at("com"), robot.chain_length.at("leg") / human.at("leg"));
  EXPECT_DOUBLE_EQ(d.ratio.at("hands"),
                   (robot.chain_length.at("arm") + robot.chain_length.at("trunk")) /
                       (human.at("arm") + human.at("trunk")));
  EXPECT_EQ(d.chains.at("hands"), "arm+trunk");
  EXPECT_EQ(d.chains.at("waist"), "leg");
  // An adult: leg (with the ankle height) 0.85-1.0 m, arm 0.45-0.7 m; the CMU trunk chain
  // (root joint "Hips", ~0.1 m above the hip centres, to the shoulders) 0.25-0.5 m.
  EXPECT_GT(human.at("leg"), 0.85);
  EXPECT_LT(human.at("leg"), 1.0);
  EXPECT_GT(human.at("arm"), 0.45);
  EXPECT_LT(human.at("arm"), 0.7);
  EXPECT_GT(human.at("trunk"), 0.25);
  EXPECT_LT(human.at("trunk"), 0.5);
  EXPECT_EQ(d.com_source, "de Leva 1996");
  EXPECT_EQ(d.source, "data/cmu/26_11.bvh");
}

TEST(Retarget, StartsAtTheRobotHomePosition) {
  const Case c = Load("13_29", 17.0);
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration d = Retarget(c.rec, c.roles, c.window, robot);
  ASSERT_EQ(d.samples(), 100);
  EXPECT_EQ(d.phase(0), 0.0);
  EXPECT_EQ(d.phase(99), 1.0);
  for (const auto& q : Quantities()) {
    const Eigen::Matrix3Xd y = d.Trajectory(q);
    EXPECT_LT((y.col(0) - robot.home_position.at(q)).norm(), 1e-12) << q;
  }
  EXPECT_NEAR(d.duration, c.window.t1 - c.window.t0, 1e-12);
}

TEST(Retarget, BothRobotHandsFollowThePickingHandInXAndZ) {
  const Case c = Load("13_29", 17.0);  // bend-over 1: right hand picks, left stays high
  ASSERT_EQ(c.window.picking_hand, "right");
  const RobotTargets robot = test::IcubLikeTargets();
  RetargetOptions floor;
  floor.hands_frame = HandsFrame::kFloor;  // the floor-frame rule, checked at the end
  const Demonstration d = Retarget(c.rec, c.roles, c.window, robot, floor);
  EXPECT_EQ(d.picking_hand, "right");
  const Eigen::Matrix3Xd l = d.Trajectory("lhand"), r = d.Trajectory("rhand");
  const Vec3 l0 = robot.home_position.at("lhand"), r0 = robot.home_position.at("rhand");
  for (int k = 0; k < d.samples(); ++k) {
    EXPECT_NEAR(l(0, k) - l0.x(), r(0, k) - r0.x(), 1e-12);  // same X (Eq. 11)
    EXPECT_NEAR(l(2, k) - l0.z(), r(2, k) - r0.z(), 1e-12);  // same Z (Eq. 12)
    EXPECT_EQ(l(1, k), l0.y());                              // Y at home
    EXPECT_EQ(r(1, k), r0.y());
  }
  // The robot hands go down (the human right hand went to the floor), the human left not.
  const Eigen::Matrix3Xd hl = d.Trajectory("human_lhand"), hr = d.Trajectory("human_rhand");
  EXPECT_LT(hr.row(2).minCoeff(), 0.4);
  EXPECT_GT(hl.row(2).minCoeff(), 0.8);
  EXPECT_LT(r.row(2).minCoeff(), r0.z() - 0.2);
  // Robot hand Z drop = k_hands times the human picking hand's drop.
  EXPECT_NEAR(r0.z() - r.row(2).minCoeff(), d.ratio.at("hands") * (hr(2, 0) - hr.row(2).minCoeff()),
              1e-12);
}

TEST(Retarget, HandsRelativeToThePelvisScaleEachPartByItsOwnChain) {
  // Eq. 10 "relative to a base link": D = k_hands (h(z) - h(0)) + k_waist (p(z) - p(0)) with
  // h = hand - pelvis and p = pelvis, worked out by hand at every sample from the human
  // trajectories the demonstration carries; and the floor rule k_hands (hand(z) - hand(0)).
  const Case c = Load("26_10", -1);
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration d = Retarget(c.rec, c.roles, c.window, robot);  // default: pelvis
  RetargetOptions floor;
  floor.hands_frame = HandsFrame::kFloor;
  const Demonstration f = Retarget(c.rec, c.roles, c.window, robot, floor);
  const Eigen::Matrix3Xd hp = d.Trajectory("human_waist");
  const Eigen::Matrix3Xd hh =
      d.Trajectory(d.picking_hand == "left" ? "human_lhand" : "human_rhand");
  const double kh = d.ratio.at("hands"), kw = d.ratio.at("waist");
  ASSERT_GT(kh, kw + 0.05);  // the case where the two rules differ
  const Vec3 l0 = robot.home_position.at("lhand");
  double deepest_pelvis = 0.0, deepest_floor = 0.0;
  for (int k = 0; k < d.samples(); ++k) {
    for (int a : {0, 2}) {
      const double rel = (hh(a, k) - hp(a, k)) - (hh(a, 0) - hp(a, 0));
      const double expected = kh * rel + kw * (hp(a, k) - hp(a, 0));
      EXPECT_NEAR(d.Trajectory("lhand")(a, k) - l0[a], expected, 1e-12) << k;
      EXPECT_NEAR(f.Trajectory("lhand")(a, k) - l0[a], kh * (hh(a, k) - hh(a, 0)), 1e-12) << k;
    }
    deepest_pelvis = std::min(deepest_pelvis, d.Trajectory("lhand")(2, k) - l0.z());
    deepest_floor = std::min(deepest_floor, f.Trajectory("lhand")(2, k) - l0.z());
  }
  // The pelvis drops in this lift, and its share is no longer over-scaled by k_hands.
  EXPECT_LT(hp.row(2).minCoeff(), hp(2, 0) - 0.02);
  EXPECT_GT(deepest_pelvis, deepest_floor);
}

// A stick figure built point by point, whose every retargeted number is derived by hand.
// Person frame (X forward, Y left, Z up), standing at frame 0:
//   feet    ankle (0, +-0.1, 0.08), ball (0.15, +-0.1, 0), toe (0.20, +-0.1, 0): floor z = 0;
//           the floor frame's origin, midway between the sole centres (ankle + ball) / 2, is
//           at (0.075, 0, 0)
//   legs    knee z 0.50, hip (0, +-0.1, 0.90)       leg   = 0.40 + 0.42 + 0.08     = 0.90
//   trunk   pelvis (0, 0, 1.00), shoulders (0, +-0.2, 1.45)   trunk = 0.45
//   arms    hanging: elbow z 1.15, wrist 0.88, palm 0.80      arm   = 0.30 + 0.27 + 0.08 = 0.65
//   head    neck (0, 0, 1.50), vertex (0, 0, 1.70)
// Over the 1 s window (101 frames at 100 Hz), with s(t) = sin^2(pi t), the pelvis moves by
// P(t) = (0.05, 0, -0.30) s and carries the whole upper body; the right palm moves by a further
// H(t) = (0.20, 0.05, -0.25) s relative to the pelvis; the file's CoM moves by (0.03, 0, -0.20) s;
// the feet and legs stay. The person stands at (2, -1, 0.3) in the world, facing world +Y.
// With the robot of test_robot.h (leg 0.4995, arm 0.367, trunk 0.175):
//   k_waist = k_com = 0.4995 / 0.90,  k_hands = (0.367 + 0.175) / (0.65 + 0.45)
//   robot waist(t) = home + k_waist P(t),  CoM(t) = home + k_waist (0.03, 0, -0.20) s
//   both hands(t)  = home + (Dx, 0, Dz),  D = k_hands H + k_waist P   (pelvis frame)
//                                         D = k_hands (H + P)          (floor frame)
struct StickFigure {
  mocap::Recording rec;
  mocap::SkeletonRoles roles;
  mocap::LiftWindow window;
};

StickFigure MakeStickFigure() {
  const std::map<std::string, Vec3> stand = {
      {"pelvis", {0, 0, 1.00}},           {"neck", {0, 0, 1.50}},
      {"head", {0, 0, 1.70}},             {"left_shoulder", {0, 0.2, 1.45}},
      {"right_shoulder", {0, -0.2, 1.45}}, {"left_elbow", {0, 0.2, 1.15}},
      {"right_elbow", {0, -0.2, 1.15}},   {"left_wrist", {0, 0.2, 0.88}},
      {"right_wrist", {0, -0.2, 0.88}},   {"left_hand", {0, 0.2, 0.80}},
      {"right_hand", {0, -0.2, 0.80}},    {"left_hip", {0, 0.1, 0.90}},
      {"right_hip", {0, -0.1, 0.90}},     {"left_knee", {0, 0.1, 0.50}},
      {"right_knee", {0, -0.1, 0.50}},    {"left_ankle", {0, 0.1, 0.08}},
      {"right_ankle", {0, -0.1, 0.08}},   {"left_ball", {0.15, 0.1, 0}},
      {"right_ball", {0.15, -0.1, 0}},    {"left_toe", {0.20, 0.1, 0}},
      {"right_toe", {0.20, -0.1, 0}}};
  const std::set<std::string> legs = {"left_hip",    "right_hip",  "left_knee", "right_knee",
                                      "left_ankle",  "right_ankle", "left_ball", "right_ball",
                                      "left_toe",    "right_toe"};
  const int F = 101;
  StickFigure f;
  f.rec.source = "stick_figure.bvh";
  f.rec.format = "bvh";
  f.rec.frame_rate = f.rec.file_frame_rate = 100.0;
  f.rec.com.resize(3, F);
  std::map<std::string, std::string> specs;
  for (const auto& [role, p0] : stand) {
    mocap::Segment seg;
    seg.name = role;
    seg.id = static_cast<int>(f.rec.segments.size()) + 1;
    f.rec.segments.push_back(seg);
    Eigen::Matrix3Xd x(3, F);
    Eigen::Matrix4Xd q(4, F);
    for (int k = 0; k < F; ++k) {
      const double s = std::pow(std::sin(M_PI * k / (F - 1.0)), 2);
      x.col(k) = p0;
      if (!legs.count(role)) x.col(k) += s * Vec3(0.05, 0, -0.30);
      if (role == "right_hand") x.col(k) += s * Vec3(0.20, 0.05, -0.25);
      f.rec.com.col(k) = Vec3(0.01, 0, 0.95) + s * Vec3(0.03, 0, -0.20);
      q.col(k) << 1, 0, 0, 0;
    }
    f.rec.position.push_back(x);
    f.rec.orientation.push_back(q);
    specs[role] = role;
  }
  // Into the world: facing +Y (a quarter turn about Z), standing at (2, -1, 0.3).
  mocap::TransformRecording(&f.rec, Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix(),
                            Vec3(2.0, -1.0, 0.3));
  f.roles = mocap::ResolveRoles(f.rec, specs, {"stick_figure.bvh", 0, "roles"});
  f.window.begin = 0;
  f.window.end = F - 1;
  f.window.t0 = 0.0;
  f.window.t1 = 1.0;
  f.window.picking_hand = "right";
  f.window.accepted = true;
  return f;
}

TEST(Retarget, StickFigureGivesTheHandDerivedTrajectories) {
  const StickFigure f = MakeStickFigure();
  const RobotTargets robot = test::IcubLikeTargets();
  RetargetOptions at_frames;  // phase samples on the frames: no interpolation
  at_frames.samples = 101;
  const Demonstration d = Retarget(f.rec, f.roles, f.window, robot, at_frames);
  RetargetOptions floor = at_frames;
  floor.hands_frame = HandsFrame::kFloor;
  const Demonstration e = Retarget(f.rec, f.roles, f.window, robot, floor);

  EXPECT_NEAR(d.human_length.at("leg"), 0.90, 1e-12);
  EXPECT_NEAR(d.human_length.at("arm"), 0.65, 1e-12);
  EXPECT_NEAR(d.human_length.at("trunk"), 0.45, 1e-12);
  const double kw = 0.4995 / 0.90, kh = (0.367 + 0.175) / (0.65 + 0.45);
  EXPECT_NEAR(d.ratio.at("waist"), kw, 1e-12);
  EXPECT_NEAR(d.ratio.at("com"), kw, 1e-12);
  EXPECT_NEAR(d.ratio.at("hands"), kh, 1e-12);
  EXPECT_EQ(d.picking_hand, "right");

  const auto& home = robot.home_position;
  for (int k = 0; k < d.samples(); ++k) {
    const double s = std::pow(std::sin(M_PI * k / 100.0), 2);
    const Vec3 P = s * Vec3(0.05, 0, -0.30), H = s * Vec3(0.20, 0.05, -0.25);
    const Vec3 C = s * Vec3(0.03, 0, -0.20);
    auto at = [&](const Demonstration& x, const std::string& q) -> Vec3 {
      return x.Trajectory(q).col(k);
    };
    EXPECT_LT((at(d, "waist") - (home.at("waist") + kw * P)).norm(), 1e-12) << k;
    EXPECT_LT((at(d, "com") - (home.at("com") + kw * C)).norm(), 1e-12) << k;
    Vec3 D = kh * H + kw * P, D_floor = kh * (H + P);
    D.y() = D_floor.y() = 0.0;  // Y stays at each hand's home
    for (const char* hand : {"lhand", "rhand"}) {
      EXPECT_LT((at(d, hand) - (home.at(hand) + D)).norm(), 1e-12) << hand << " " << k;
      EXPECT_LT((at(e, hand) - (home.at(hand) + D_floor)).norm(), 1e-12) << hand << " " << k;
    }
    // The human side, in the floor frame: the person-frame coordinates above, less its origin.
    EXPECT_LT((at(d, "human_rhand") - (Vec3(-0.075, -0.2, 0.80) + P + H)).norm(), 1e-12) << k;
    EXPECT_LT((at(d, "human_lhand") - (Vec3(-0.075, 0.2, 0.80) + P)).norm(), 1e-12) << k;
  }
  // At the lowest point (t = 0.5): the hands drop k_hands 0.25 + k_waist 0.30 = 0.289 m with
  // the pelvis rule, against k_hands 0.55 = 0.271 m with the floor rule (k_hands < k_waist).
  EXPECT_NEAR(home.at("rhand").z() - d.Trajectory("rhand")(2, 50), kh * 0.25 + kw * 0.30, 1e-12);
  EXPECT_NEAR(home.at("rhand").z() - e.Trajectory("rhand")(2, 50), kh * 0.55, 1e-12);
}

TEST(Retarget, ScaledAndMovedRecordingGivesTheSameRobotTrajectory) {
  // The same motion, performed by a person 0.8 times the size, elsewhere and facing
  // elsewhere: the ratios absorb the size and the floor frame the place and heading.
  const Case a = Load("26_10", -1);
  mocap::Recording b = mocap::ReadBvh(test::CmuClip("26_10"), {.scale = 0.8 * mocap::kCmuUnit});
  mocap::TransformRecording(&b, Eigen::AngleAxisd(-1.3, Vec3::UnitZ()).toRotationMatrix(),
                            Vec3(-2.0, 5.0, 0.3));
  const mocap::SkeletonRoles roles_b = mocap::DefaultRoles(b);
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration da = Retarget(a.rec, a.roles, a.window, robot);
  const Demonstration db = Retarget(b, roles_b, a.window, robot);
  for (const auto& q : Quantities())
    EXPECT_LT((da.Trajectory(q) - db.Trajectory(q)).cwiseAbs().maxCoeff(), 1e-9) << q;
  EXPECT_NEAR(db.ratio.at("leg"), da.ratio.at("leg") / 0.8, 1e-12);
  // The human trajectories do scale.
  EXPECT_NEAR(db.Trajectory("human_com")(2, 0), 0.8 * da.Trajectory("human_com")(2, 0), 1e-9);
}

TEST(Retarget, FileCoMIsUsedWhenPresent) {
  Case c = Load("26_11", -1);
  mocap::Recording with = c.rec;
  with.com = mocap::ComputeCom(with, c.roles);
  with.com.row(2).array() += 0.01;  // a CoM that differs from ours by 1 cm
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration d = Retarget(with, c.roles, c.window, robot);
  EXPECT_EQ(d.com_source, "file");
  const Demonstration e = Retarget(c.rec, c.roles, c.window, robot);
  EXPECT_NEAR(d.Column("human_com_z")(0), e.Column("human_com_z")(0) + 0.01, 1e-12);
}

TEST(Retarget, MissingRobotDataIsAClearError) {
  const Case c = Load("26_11", -1);
  RobotTargets robot = test::IcubLikeTargets();
  robot.chain_length.erase("trunk");
  try {
    Retarget(c.rec, c.roles, c.window, robot);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs the robot chain 'trunk'"));
  }
  robot = test::IcubLikeTargets();
  robot.chain_length["tail"] = 0.3;
  EXPECT_THROW(Retarget(c.rec, c.roles, c.window, robot), Error);
  robot = test::IcubLikeTargets();
  robot.home_position.erase("com");
  EXPECT_THROW(Retarget(c.rec, c.roles, c.window, robot), Error);
  mocap::LiftWindow empty = c.window;
  empty.end = empty.begin;
  EXPECT_THROW(Retarget(c.rec, c.roles, empty, test::IcubLikeTargets()), Error);
}

}  // namespace
}  // namespace wbmo::retarget
