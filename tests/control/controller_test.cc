#include "wbmo/control/controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "control/control_test_util.h"
#include "wbmo/control/tasks/frame_task.h"

namespace wbmo::control {
namespace {

using testing::ClosedLoop;
using ::testing::HasSubstr;
using testing::S1Config;
using testing::SitePos;
using testing::WithStack;

// The position reference of frame task `task` (m, World).
Vec3 PositionReference(const Controller& ctl, const std::string& task) {
  return static_cast<const FrameTask&>(ctl.task(ctl.TaskIndex(task))).position_reference();
}

// Level-k task rows times dq.
Vec Achieved(const Controller& ctl, int k, const Vec& dq) {
  return ctl.weighted_jacobian().middleRows(ctl.level_row0(k), ctl.level_rows(k)) * dq;
}

// Unreachable references: both hands 1 m down and 0.6 m forward, the waist 0.4 m down, at
// ramp s = 1 (from the values at home, s = 0).
struct FarReferences {
  explicit FarReferences(const Controller& ctl)
      : lz(ctl.Reference("LeftHand", "z")),
        rz(ctl.Reference("RightHand", "z")),
        lx(ctl.Reference("LeftHand", "x")),
        rx(ctl.Reference("RightHand", "x")),
        wz(ctl.Reference("Waist", "z")),
        z_hand(SitePos(ctl, "left_hand").z()),
        z_waist(SitePos(ctl, "waist").z()) {}
  // The references at ramp s with feed-forward velocities v_hand_z, v_hand_x, v_waist (m/s).
  void Set(Controller* ctl, double s, double v_hand_z, double v_hand_x, double v_waist) const {
    ctl->SetReference(lz, z_hand - 1.0 * s, v_hand_z);
    ctl->SetReference(rz, z_hand - 1.0 * s, v_hand_z);
    ctl->SetReference(lx, 0.6 * s, v_hand_x);
    ctl->SetReference(rx, 0.6 * s, v_hand_x);
    ctl->SetReference(wz, z_waist - 0.4 * s, v_waist);
  }
  ReferenceHandle lz, rz, lx, rx, wz;
  double z_hand, z_waist;
};

TEST(Controller, NoTaskGivesZeroVelocity) {
  ControllerConfig c;
  Controller ctl(testing::IcubModel(), c);
  Rng rng(1);
  const Vec q = testing::RandomConfiguration(testing::IcubModel(), rng, 0.5);
  const StepResult& r = ctl.Step(q);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.dq.size(), testing::IcubModel().nv());
  EXPECT_EQ(r.dq.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Controller, SatisfiedTasksWithZeroReferenceVelocityGiveZeroVelocity) {
  Controller ctl(testing::IcubModel(), S1Config());
  Rng rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec q = trial == 0 ? testing::IcubModel().home_qpos()
                             : testing::RandomConfiguration(testing::IcubModel(), rng, 0.5);
    ctl.HoldCurrent(q);
    const StepResult& r = ctl.Step(q);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_LT(r.dq.cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST(Controller, ALowerLevelNeverChangesWhatAHigherLevelAchieves) {
  const robot::RobotModel& model = testing::IcubModel();
  const ControllerConfig s1 = S1Config();
  Controller one(model, WithStack(s1, "LeftFoot + RightFoot + Head + Waist"));
  Controller two(model, s1);
  Controller three(model, WithStack(s1,
                                    "(LeftFoot + RightFoot + Head + Waist) / "
                                    "(LeftHand + RightHand) / CoM"));
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec q = testing::RandomConfiguration(model, rng, 0.4);
    // References displaced from the current values, with feed-forward velocities.
    Controller* ctls[3] = {&one, &two, &three};
    const double dz = rng.Uniform(-0.05, 0.05), dx = rng.Uniform(-0.05, 0.05);
    const double vz = rng.Uniform(-0.2, 0.2);
    for (Controller* c : ctls) {
      c->HoldCurrent(q);
      c->SetReference(c->Reference("Waist", "z"), PositionReference(*c, "Waist").z() + dz, vz);
      c->SetReference(c->Reference("LeftHand", "x"), PositionReference(*c, "LeftHand").x() + dx,
                      0.1);
    }
    const Vec dq1 = one.Step(q).dq;
    ASSERT_TRUE(one.result().ok) << one.result().reason;
    const Vec dq2 = two.Step(q).dq;
    ASSERT_TRUE(two.result().ok) << two.result().reason;
    const Vec dq3 = three.Step(q).dq;
    ASSERT_TRUE(three.result().ok) << three.result().reason;
    const Vec a1 = Achieved(one, 0, dq1);
    EXPECT_LT((Achieved(two, 0, dq2) - a1).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT((Achieved(three, 0, dq3) - a1).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    // And level 2 of the three-level stack (hands) keeps its value when the CoM is added.
    Controller two_hands(model, WithStack(s1,
                                          "(LeftFoot + RightFoot + Head + Waist) / "
                                          "(LeftHand + RightHand)"));
    two_hands.HoldCurrent(q);
    two_hands.SetReference(two_hands.Reference("Waist", "z"), PositionReference(three, "Waist").z(),
                           vz);
    two_hands.SetReference(two_hands.Reference("LeftHand", "x"),
                           PositionReference(three, "LeftHand").x(), 0.1);
    const Vec dqh = two_hands.Step(q).dq;
    ASSERT_TRUE(two_hands.result().ok);
    EXPECT_LT((Achieved(three, 1, dq3) - Achieved(two_hands, 1, dqh)).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Controller, ConflictingTasksInOneLevelFollowWeightedLeastSquares) {
  const robot::RobotModel& model = testing::IcubModel();
  // Two joint tasks on the same joint with different references and weights 1 and 3: the
  // joint rate is the weighted mean of the two desired rates.
  const std::string yaml =
      "regularization: 1.0e-10\n"
      "tasks:\n"
      "  A: {type: joints, joints: [torso_pitch], gain: 10}\n"
      "  B: {type: joints, joints: [torso_pitch], gain: 10, weight: 3}\n"
      "  L: {type: frame, frame: left_hand, axes: [x, z]}\n"
      "  R: {type: frame, frame: right_hand, axes: [x, z], gain: 5}\n"
      "stack: \"A + B + 2*L + 0.5*R\"\n";
  Controller ctl(model, LoadControllerConfig(YamlMap::LoadString(yaml, "wls.yaml")));
  const Vec q = model.home_qpos();
  ctl.HoldCurrent(q);
  const int jt = model.JointIndex("torso_pitch");
  const double q0 = q[model.joints()[static_cast<std::size_t>(jt)].qpos_adr];
  ctl.SetReference(ctl.Reference("A", "torso_pitch"), q0 + 0.02, 0.0);
  ctl.SetReference(ctl.Reference("B", "torso_pitch"), q0 - 0.02, 0.0);
  ctl.SetReference(ctl.Reference("L", "x"), SitePos(ctl, "left_hand").x() + 0.01, 0.05);
  ctl.SetReference(ctl.Reference("R", "z"), SitePos(ctl, "right_hand").z() - 0.01, 0.0);
  const StepResult& r = ctl.Step(q);
  ASSERT_TRUE(r.ok) << r.reason;
  // Direct weighted least squares: min sum w ||J dq - v||^2 + eps ||dq||^2.
  const MatRM& A = ctl.weighted_jacobian();
  const Vec& b = ctl.weighted_target();
  Mat H = A.transpose() * A;
  H.diagonal().array() += 1e-10;
  const Vec dq_ref = H.ldlt().solve(A.transpose() * b);
  // H is ill-conditioned (eps = 1e-10 on the task-free directions): compare what the tasks
  // achieve and the objective, not dq itself.
  EXPECT_LT((A * r.dq - A * dq_ref).cwiseAbs().maxCoeff(), 1e-8);
  auto objective = [&](const Vec& dq) {
    return (A * dq - b).squaredNorm() + 1e-10 * dq.squaredNorm();
  };
  EXPECT_LE(objective(r.dq), objective(dq_ref) + 1e-12);
  // Weighted mean of the two joint tasks (their rows of A are sqrt(w) e_j).
  const int dof = model.joints()[static_cast<std::size_t>(jt)].dof_adr;
  const double v_a = 10 * 0.02, v_b = 10 * -0.02;
  EXPECT_NEAR(r.dq[dof], (1 * v_a + 3 * v_b) / 4, 1e-6);
}

TEST(Controller, LimitsAreNeverViolated) {
  const robot::RobotModel& model = testing::IcubModel();
  ClosedLoop loop(S1Config());
  const Controller& ctl = loop.ctl;
  const Vec& q = loop.q;
  // References far away (unreachable), fast: joints pile up against their limits.
  const FarReferences far(ctl);
  int steps_at_limit = 0;
  for (int k = 0; k < 600; ++k) {
    far.Set(&loop.ctl, std::min(1.0, k / 200.0), -1.0, 1.0, -0.5);
    const StepResult& r = loop.Advance();
    ASSERT_TRUE(r.ok) << "step " << k << ": " << r.reason;
    bool at_limit = false;
    for (const robot::Joint& j : model.joints()) {
      const double v = r.dq[j.dof_adr];
      ASSERT_LE(std::abs(v), j.velocity_limit * (1 + 1e-9)) << j.name << " step " << k;
      ASSERT_GE(v, ctl.lower_bounds()[j.dof_adr] - 1e-9) << j.name;
      ASSERT_LE(v, ctl.upper_bounds()[j.dof_adr] + 1e-9) << j.name;
    }
    for (const robot::Joint& j : model.joints()) {
      ASSERT_GE(q[j.qpos_adr], j.lower - 1e-9) << j.name << " step " << k;
      ASSERT_LE(q[j.qpos_adr], j.upper + 1e-9) << j.name << " step " << k;
      at_limit |= q[j.qpos_adr] < j.lower + 1e-6 || q[j.qpos_adr] > j.upper - 1e-6;
    }
    steps_at_limit += at_limit;
  }
  EXPECT_GT(steps_at_limit, 100) << "the test should drive joints into their limits";
}

// Unreachable references held still (hands 1 m down and 0.6 m forward, waist 0.4 m down):
// the configuration must settle against its limits, not chatter between the velocity
// limits tick by tick (with eps = 1e-8 on level 2 and no error saturation it does: the
// shoulder yaws flip between +-7 rad/s).
TEST(Controller, UnreachableReferencesSettleWithoutChatter) {
  auto run = [&](const ControllerConfig& c) {
    ClosedLoop loop(c);
    const FarReferences far(loop.ctl);
    double late = 0.0;  // max |dq| over the last 200 ticks
    for (int k = 0; k < 1200; ++k) {
      far.Set(&loop.ctl, std::min(1.0, k / 400.0), 0.0, 0.0, 0.0);
      const StepResult& r = loop.Advance();
      EXPECT_TRUE(r.ok) << r.reason;
      if (k >= 1000) late = std::max(late, r.dq.cwiseAbs().maxCoeff());
    }
    return late;
  };
  const ControllerConfig s1 = S1Config();
  EXPECT_LT(run(s1), 0.05);
  ControllerConfig undamped = s1;
  undamped.regularization = {1e-8};
  for (auto& t : undamped.tasks) t.max_error = 0.0;
  EXPECT_GT(run(undamped), 1.0) << "the chatter this test guards against has gone away";
}

// The paper's stack on the iCub model, kinematics only: waist 15 cm down, CoM 5 cm back (the
// hips move back in the squat; 5 cm forward is out of this model's torso-pitch and ankle
// ranges with the hands 30 cm down), both hands 30 cm down, smooth 4 s profiles (the
// paper's duration) then a 1 s hold. The feet, at deadbeat gain (1/T), stay within the
// one-step integration error of mj_integratePos (second order in T dq).
TEST(Controller, ClosedLoopKinematicTrackingWithS1) {
  const robot::RobotModel& model = testing::IcubModel();
  // Hard priority with a vanishing damping on level 1: the feet must stay put to 1 um. (The
  // shipped eps_1 = 1e-4 trades a documented drift for conditioning: 2 um here.)
  ControllerConfig config = S1Config();
  config.regularization = {1e-8, config.regularization.back()};
  ClosedLoop loop(config);
  Controller& ctl = loop.ctl;
  const double T = ctl.control_period();
  const Vec3 lf0 = SitePos(ctl, "left_foot"), rf0 = SitePos(ctl, "right_foot");
  const double waist0 = SitePos(ctl, "waist").z();
  const double com0 = robot::CenterOfMass(model, ctl.data()).x();
  const double lh0 = SitePos(ctl, "left_hand").z(), rh0 = SitePos(ctl, "right_hand").z();
  const auto wz = ctl.Reference("Waist", "z"), cx = ctl.Reference("CoM", "x");
  const auto lz = ctl.Reference("LeftHand", "z"), rz = ctl.Reference("RightHand", "z");
  const double move = 4.0, hold = 1.0;
  const int steps = static_cast<int>(std::lround((move + hold) / T));
  double foot_drift = 0.0;
  double w_ref = 0, c_ref = 0, l_ref = 0, r_ref = 0;
  for (int k = 0; k <= steps; ++k) {
    const double tau = std::min(1.0, k * T / move);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double ds = k * T < move ? 30 * tau * tau * (1 - tau) * (1 - tau) / move : 0.0;
    w_ref = waist0 - 0.15 * s;
    c_ref = com0 - 0.05 * s;
    l_ref = lh0 - 0.30 * s;
    r_ref = rh0 - 0.30 * s;
    ctl.SetReference(wz, w_ref, -0.15 * ds);
    ctl.SetReference(cx, c_ref, -0.05 * ds);
    ctl.SetReference(lz, l_ref, -0.30 * ds);
    ctl.SetReference(rz, r_ref, -0.30 * ds);
    const StepResult& r = loop.Advance();  // the errors below are of the last step's q
    ASSERT_TRUE(r.ok) << "step " << k << ": " << r.reason;
    foot_drift = std::max({foot_drift, (SitePos(ctl, "left_foot") - lf0).norm(),
                           (SitePos(ctl, "right_foot") - rf0).norm()});
  }
  const double e_w = std::abs(SitePos(ctl, "waist").z() - w_ref);
  const double e_c = std::abs(robot::CenterOfMass(model, ctl.data()).x() - c_ref);
  const double e_l = std::abs(SitePos(ctl, "left_hand").z() - l_ref);
  const double e_r = std::abs(SitePos(ctl, "right_hand").z() - r_ref);
  RecordProperty("foot_drift_m", std::to_string(foot_drift));
  std::printf(
      "[closed loop] final errors: waist z %.2e m, CoM x %.2e m, hands z %.2e / %.2e m; "
      "max foot drift %.2e m\n",
      e_w, e_c, e_l, e_r, foot_drift);
  EXPECT_LT(e_w, 1e-3);
  EXPECT_LT(e_c, 1e-3);
  EXPECT_LT(e_l, 1e-3);
  EXPECT_LT(e_r, 1e-3);
  EXPECT_LT(foot_drift, 1e-6);
}

TEST(Controller, StepAllocatesNothingAfterWarmUp) {
  if (!wbmo::test::AllocationCounter::kAvailable)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  ControllerConfig c = S1Config();
  c.com_support = true;
  ClosedLoop loop(c);
  Controller& ctl = loop.ctl;
  const auto wz = ctl.Reference("Waist", "z");
  const double z0 = SitePos(ctl, "waist").z();
  for (int k = 0; k < 5; ++k) {
    ctl.SetReference(wz, z0 - 0.001 * k, -0.2);
    loop.Advance();
  }
  const wbmo::test::AllocationCounter counter;
  for (int k = 5; k < 200; ++k) {
    ctl.SetReference(wz, z0 - 0.001 * k, -0.2);
    const StepResult& r = loop.Advance();
    ASSERT_TRUE(r.ok) << r.reason;
  }
  ctl.HoldCurrent(loop.q);
  EXPECT_EQ(counter.count(), 0);
}

TEST(Controller, ReferenceHandlesAreCheckedOnce) {
  Controller ctl(testing::IcubModel(), S1Config());
  auto err = [&](const std::string& task, const std::string& row) {
    return testing::ErrorOf([&] { ctl.Reference(task, row); });
  };
  EXPECT_THAT(err("Waist", "rz"), HasSubstr("task 'Waist' has no scalar reference 'rz'"));
  EXPECT_THAT(err("CoM", "z"), HasSubstr("(it has: x, y)"));
  EXPECT_THAT(err("Nope", "x"), HasSubstr("unknown task 'Nope'"));
  EXPECT_THAT(err("Head", "neck_pitch"), HasSubstr("no error"));
  const ReferenceHandle h = ctl.Reference("CoM", "y");
  EXPECT_EQ(h.task, ctl.TaskIndex("CoM"));
  EXPECT_EQ(h.row, 1);
}

TEST(Controller, ComSupportKeepsTheComInsideThePolygon) {
  const robot::RobotModel& model = testing::IcubModel();
  // Feet fixed, then the CoM asked 30 cm forward, far beyond the toes (the soles end 8 cm
  // ahead of the sole sites): without the limit the CoM leaves the polygon, with it the CoM
  // stops at the edge minus the margin.
  auto run = [&](bool support) {
    ControllerConfig c = WithStack(S1Config(), "(LeftFoot + RightFoot) / CoM");
    c.com_support = support;
    c.support.margin = 0.02;
    ClosedLoop loop(c);
    Controller& ctl = loop.ctl;
    const auto cx = ctl.Reference("CoM", "x");
    const double x0 = robot::CenterOfMass(model, ctl.data()).x();
    double max_x = -1;
    for (int k = 0; k < 400; ++k) {
      ctl.SetReference(cx, x0 + 0.3 * std::min(1.0, k / 200.0), 0.0);
      const StepResult& r = loop.Advance();
      EXPECT_TRUE(r.ok) << r.reason;
      ctl.ComputeTasks(loop.q);
      max_x = std::max(max_x, robot::CenterOfMass(model, ctl.data()).x());
    }
    return max_x;
  };
  const double edge = 0.08 - 0.02;  // sole sites at x = 0 at home
  const double free_x = run(false), limited_x = run(true);
  EXPECT_GT(free_x, edge + 0.02);
  EXPECT_LT(limited_x, edge + 1e-4);
  EXPECT_GT(limited_x, edge - 2e-3);
}

}  // namespace
}  // namespace wbmo::control
