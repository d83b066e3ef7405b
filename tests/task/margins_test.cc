// Cost (Eq. 13) and margins (Eqs. 15-17, standing, QP) on synthetic roll-out logs.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/task/lift_box.h"

namespace wbmo::task {
namespace {

using ::testing::HasSubstr;

// A log of n ticks with two joints; hands follow a synthetic lift: down from z = 0.45 to
// z_low at x = x_low around the middle, back up to z_high at the end.
LiftBoxLog SyntheticLog(int n, double x_low, double z_low, double z_high) {
  LiftBoxLog log;
  log.rollout.planned_steps = n;
  log.rollout.task_steps = n;
  log.rollout.control_period = 0.01;
  log.rollout.tau_max = Vec::Constant(2, 10.0);
  log.rollout.joint_names = {"a", "b"};
  log.rollout.Allocate(2);
  log.Allocate(n, 0);
  log.rollout.steps = n;
  for (int k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / (n - 1);  // 0 -> 1
    const double down = std::sin(M_PI * s);             // 0 -> 1 -> 0
    const double z = s < 0.5 ? 0.45 + (z_low - 0.45) * down : z_high + (z_low - z_high) * down;
    const double x = 0.05 + (x_low - 0.05) * down;
    log.p_lhand.row(k) << x, 0.1, z;
    log.p_rhand.row(k) << x, -0.1, z;
    log.com_outside[k] = -0.03 + 0.01 * down;  // closest to the edge at the bottom: -0.02
    log.rollout.tau.row(k) << 1.0, 2.0;
    log.p_waist.row(k) << 0.0, 0.0, 0.45 - 0.1 * down;
    log.overshoot.row(k) << -0.05, -0.05, -0.1, -0.1;
    log.rollout.time[k] = k * log.rollout.control_period;
  }
  return log;
}

// The paper's thresholds (0.15, 0.30, 0.40) with the earlier single standing margin: margins
// [stand, grasp, return, qp].
MarginOptions CombinedOptions() {
  MarginOptions o;
  o.directional = false;
  return o;
}
const MarginOptions kOptions = CombinedOptions();

// The directional form (the default): [front, back, left, right, height, contact, grasp,
// return, qp]. A CoM at (cx, cy) over a polygon spanning x in [-0.05, 0.08], y in [-0.1, 0.1].
void SetSupport(LiftBoxLog* log, int k, double cx, double cy) {
  log->overshoot.row(k) << cx - 0.08, -0.05 - cx, cy - 0.1, -0.1 - cy;
  log->com(k, 0) = cx;
  log->com(k, 1) = cy;
}

TEST(EffortCost, IsEquation13) {
  LiftBoxLog log = SyntheticLog(5, 0.2, 0.2, 0.5);
  const Vec v = (Vec(2) << 5.0, 0.1).finished();
  // Per tick: ((5 * 1 / 10)^2 + (0.1 * 2 / 10)^2) / 2 = (0.25 + 0.0004) / 2.
  EXPECT_NEAR(EffortCost(log.rollout, v, false), 5 * (0.25 + 0.0004) / 2, 1e-15);
}

TEST(EffortCost, PadsACutRollOutWithTorquesAtTheLimits) {
  LiftBoxLog log = SyntheticLog(10, 0.2, 0.2, 0.5);
  const Vec v = (Vec(2) << 5.0, 0.1).finished();
  const double full = EffortCost(log.rollout, v, false);
  log.rollout.steps = 4;
  log.rollout.outcome = sim::Outcome::kFell;
  const double per_tick = (0.25 + 0.0004) / 2;
  const double pad = (25.0 + 0.01) / 2;
  EXPECT_NEAR(EffortCost(log.rollout, v, false), 4 * per_tick + 6 * pad, 1e-12);
  EXPECT_GT(EffortCost(log.rollout, v, false), full);  // a fall never looks cheap
}

TEST(EffortCost, RejectsMismatchedSizes) {
  LiftBoxLog log = SyntheticLog(5, 0.2, 0.2, 0.5);
  EXPECT_THROW(EffortCost(log.rollout, Vec::Ones(3), false), Error);
}

TEST(Margins, ReachableLiftIsFeasibleWithTheExpectedValues) {
  LiftBoxLog log = SyntheticLog(101, 0.25, 0.20, 0.50);
  const auto g = ComputeMargins(log, kOptions);
  EXPECT_NEAR(g[0], -0.02, 1e-12);  // stand: CoM 2 cm inside at worst
  // grasp: best tick (bottom, k = 50): max(0.15 - 0.25, 0.20 - 0.30) = -0.10
  EXPECT_NEAR(g[1], -0.10, 1e-12);
  EXPECT_NEAR(g[2], 0.40 - 0.50, 1e-12);  // return: hands end at 0.50
  EXPECT_EQ(g[3], -1.0);                  // qp: not aborted
  const Evaluation e = Summarize(log, Vec::Ones(2), kOptions, false);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_EQ(e.reason, "");
  EXPECT_DOUBLE_EQ(e.margin("grasp"), g[1]);
  EXPECT_THROW(e.margin("nope"), Error);
}

TEST(Margins, GraspNotReachedIsGradedByTheDistanceStillToGo) {
  // Hands stop 4 cm above the region (z 0.34 > 0.30).
  const auto g = ComputeMargins(SyntheticLog(101, 0.25, 0.34, 0.50), kOptions);
  EXPECT_NEAR(g[1], 0.04, 1e-12);
  // Not far enough forward: x 0.12 < 0.15 at best.
  const auto g2 = ComputeMargins(SyntheticLog(101, 0.12, 0.20, 0.50), kOptions);
  EXPECT_NEAR(g2[1], 0.03, 1e-12);
  const Evaluation e = Summarize(SyntheticLog(101, 0.12, 0.20, 0.5), Vec::Ones(2), kOptions, false);
  EXPECT_FALSE(e.feasible);
  EXPECT_THAT(e.reason, HasSubstr("grasp"));
  EXPECT_THAT(e.reason, HasSubstr("+0.0300"));
}

TEST(Margins, ReturnIsMeasuredAfterTheGrasp) {
  // Hands end at 0.36 < 0.40 after the grasp: return margin +0.04 although they started
  // at 0.45 (before the grasp, which does not count).
  LiftBoxLog log = SyntheticLog(101, 0.25, 0.20, 0.36);
  const auto g = ComputeMargins(log, kOptions);
  EXPECT_NEAR(g[2], 0.04, 1e-12);
  // The lower hand counts: left up to 0.50, right only to 0.38.
  log = SyntheticLog(101, 0.25, 0.20, 0.50);
  for (int k = 51; k < log.rollout.steps; ++k) log.p_rhand(k, 2) = std::min(log.p_rhand(k, 2), 0.38);
  EXPECT_NEAR(ComputeMargins(log, kOptions)[2], 0.02, 1e-12);
}

TEST(Margins, ReturnWithoutGraspStartsAtTheBestGraspTick) {
  // No grasp (hands 4 cm too high): return still graded, from the lowest point onwards.
  const auto g = ComputeMargins(SyntheticLog(101, 0.25, 0.34, 0.36), kOptions);
  EXPECT_GT(g[1], 0.0);
  EXPECT_NEAR(g[2], 0.04, 1e-12);
}

TEST(Margins, FallIsInfeasibleAndEarlierFallsAreWorse) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  log.rollout.outcome = sim::Outcome::kFell;
  log.rollout.reason = "fell at t = 0.60 s: waist height 0.20 m < 0.25 m";
  log.rollout.steps = 60;
  const auto late = ComputeMargins(log, kOptions);
  log.rollout.steps = 30;
  const auto early = ComputeMargins(log, kOptions);
  EXPECT_GT(late[0], 0.0);  // even though the CoM stayed inside the polygon
  EXPECT_NEAR(late[0], 0.1 * 0.4, 1e-12);
  EXPECT_GT(early[0], late[0]);
  EXPECT_EQ(late[3], -1.0);  // a fall is not a QP failure
  const Evaluation e = Summarize(log, Vec::Ones(2), kOptions, false);
  EXPECT_FALSE(e.feasible);
  EXPECT_THAT(e.reason, HasSubstr("fell at t = 0.60 s"));
  EXPECT_EQ(e.outcome, sim::Outcome::kFell);
}

TEST(Margins, CoMOutsideThePolygonIsPositive) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  log.com_outside[40] = 0.012;
  EXPECT_NEAR(ComputeMargins(log, kOptions)[0], 0.012, 1e-12);
  log.com_outside[41] = std::numeric_limits<double>::infinity();  // no support at all
  EXPECT_NEAR(ComputeMargins(log, kOptions)[0], 1.0, 1e-12);
}

TEST(Margins, QpFailureMarginIsTheLostFraction) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  log.rollout.outcome = sim::Outcome::kQpFailed;
  log.rollout.reason = "QP failed at t = 0.25 s";
  log.rollout.steps = 25;
  const auto g = ComputeMargins(log, kOptions);
  EXPECT_NEAR(g[3], 0.75, 1e-12);
  const Evaluation e = Summarize(log, Vec::Ones(2), kOptions, false);
  EXPECT_FALSE(e.feasible);
  EXPECT_THAT(e.reason, HasSubstr("QP failed"));
}

TEST(Margins, EmptyLogIsInfeasibleEverywhereButFinite) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  log.rollout.steps = 0;
  log.rollout.outcome = sim::Outcome::kFell;
  const auto g = ComputeMargins(log, kOptions);
  EXPECT_TRUE(g.allFinite());
  EXPECT_GT(g[0], 0.0);
  EXPECT_GT(g[1], 0.0);
  EXPECT_GT(g[2], 0.0);
}

TEST(Margins, NamesAreStable) {
  EXPECT_EQ(MarginNames(kOptions), (std::vector<std::string>{"stand", "grasp", "return", "qp"}));
  MarginOptions o;
  EXPECT_EQ(MarginNames(o), (std::vector<std::string>{"front", "back", "left", "right", "height",
                                                      "contact", "grasp", "return", "qp"}));
  o.max_waist_tilt = 0.5;  // the optional posture limit adds its own margin
  EXPECT_EQ(MarginNames(o)[6], "posture");
  EXPECT_EQ(MarginNames(o).size(), 10u);
}

TEST(EffortCost, CountsTheJointLimitConstraintTorques) {
  // A joint resting on its stop: the actuator gives 0 and the limit carries 4 N m. The
  // paper's effort is what the joint carries, so with the limit counted it is not free.
  LiftBoxLog log = SyntheticLog(5, 0.2, 0.2, 0.5);
  for (int k = 0; k < 5; ++k) {
    log.rollout.tau.row(k) << 0.0, 2.0;
    log.rollout.tau_limit.row(k) << 4.0, 0.0;
  }
  const Vec v = Vec::Ones(2);
  EXPECT_NEAR(EffortCost(log.rollout, v, false), 5 * (0.0 + 0.04) / 2, 1e-15);
  EXPECT_NEAR(EffortCost(log.rollout, v, true), 5 * (0.16 + 0.04) / 2, 1e-15);
}

TEST(DirectionalMargins, CoMForwardViolatesTheFrontAndClearsTheBack) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  const MarginOptions o;
  for (int k = 0; k < log.rollout.steps; ++k) SetSupport(&log, k, 0.0, 0.0);
  SetSupport(&log, 40, 0.11, 0.0);  // 3 cm ahead of the front edge
  Vec g = ComputeMargins(log, o);
  ASSERT_EQ(g.size(), 9);
  EXPECT_NEAR(g[0], 0.03, 1e-12);   // front
  EXPECT_NEAR(g[1], -0.05, 1e-12);  // back: the CoM was never closer than 5 cm to it
  EXPECT_NEAR(g[2], -0.1, 1e-12);
  EXPECT_NEAR(g[3], -0.1, 1e-12);
  // And backwards: only the back margin is violated.
  for (int k = 0; k < log.rollout.steps; ++k) SetSupport(&log, k, 0.0, 0.0);
  SetSupport(&log, 40, -0.07, 0.0);
  g = ComputeMargins(log, o);
  EXPECT_NEAR(g[0], -0.08, 1e-12);
  EXPECT_NEAR(g[1], 0.02, 1e-12);
  const Evaluation e = Summarize(log, Vec::Ones(2), o, false);
  EXPECT_FALSE(e.feasible);
  EXPECT_THAT(e.reason, HasSubstr("back of the support polygon"));
  EXPECT_DOUBLE_EQ(e.margin("back"), 0.02);
  // Sideways.
  for (int k = 0; k < log.rollout.steps; ++k) SetSupport(&log, k, 0.0, 0.0);
  SetSupport(&log, 10, 0.0, 0.13);
  g = ComputeMargins(log, o);
  EXPECT_NEAR(g[2], 0.03, 1e-12);
  EXPECT_NEAR(g[3], -0.1, 1e-12);
}

TEST(DirectionalMargins, HeightAndContactAreGraded) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  const MarginOptions o;  // min waist height 0.25 m, foot air time 0.1 s
  Vec g = ComputeMargins(log, o);
  EXPECT_NEAR(g[4], 0.25 - 0.35, 1e-4);  // the waist dips to 0.35 m (sampled)
  EXPECT_NEAR(g[5], -0.1, 1e-12);        // feet never left the floor
  log.air_time[50] = 0.04;
  EXPECT_NEAR(ComputeMargins(log, o)[5], -0.06, 1e-12);
  EXPECT_TRUE(Summarize(log, Vec::Ones(2), o, false).feasible);
}

TEST(DirectionalMargins, AFallIsChargedToTheMarginOfItsCause) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  const MarginOptions o;
  for (int k = 0; k < log.rollout.steps; ++k) SetSupport(&log, k, 0.0, 0.0);
  log.rollout.outcome = sim::Outcome::kFell;
  log.rollout.steps = 60;
  log.fall_cause = FallCause::kSupport;
  SetSupport(&log, 59, -0.11, 0.0);  // 6 cm behind: a fall backwards
  Vec g = ComputeMargins(log, o);
  EXPECT_NEAR(g[1], 0.06 + 0.1 * 0.4, 1e-12);  // back: overshoot + penalty for 40 % lost
  EXPECT_LT(g[0], 0.0);                        // front untouched
  log.fall_cause = FallCause::kContact;
  SetSupport(&log, 59, 0.0, 0.0);
  g = ComputeMargins(log, o);
  EXPECT_NEAR(g[5], 0.1 * 0.4, 1e-12);
  EXPECT_LT(g[1], 0.0);
  log.fall_cause = FallCause::kHeight;
  g = ComputeMargins(log, o);
  EXPECT_NEAR(g[4], 0.1 * 0.4, 1e-12);  // max(0.25 - 0.35, 0) + penalty
}

TEST(DirectionalMargins, PostureMarginOnlyWithThePostureLimit) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  MarginOptions o;
  o.max_waist_tilt = 0.5;
  log.waist_tilt[30] = 0.6;
  const Vec g = ComputeMargins(log, o);
  ASSERT_EQ(g.size(), 10);
  EXPECT_NEAR(g[6], 0.1, 1e-12);
  EXPECT_EQ(ComputeMargins(log, MarginOptions{}).size(), 9);
}

TEST(StandingViolatedAt, FiresAtTheTickAStandingMarginTurnsPositive) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  const MarginOptions o;  // directional
  for (int k = 0; k < log.rollout.steps; ++k) {
    SetSupport(&log, k, 0.0, 0.0);
    EXPECT_FALSE(StandingViolatedAt(log, k, o)) << k;
  }
  SetSupport(&log, 40, 0.081, 0.0);  // 1 mm beyond the front edge
  EXPECT_TRUE(StandingViolatedAt(log, 40, o));
  EXPECT_FALSE(StandingViolatedAt(log, 39, o));
  SetSupport(&log, 40, 0.08, 0.0);  // on the edge: a margin of 0 is satisfied
  EXPECT_FALSE(StandingViolatedAt(log, 40, o));
  SetSupport(&log, 41, 0.0, -0.1001);  // right
  EXPECT_TRUE(StandingViolatedAt(log, 41, o));
  log.air_time[42] = o.max_foot_air_time + 1e-3;
  EXPECT_TRUE(StandingViolatedAt(log, 42, o));
  log.p_waist(43, 2) = o.min_waist_height - 1e-3;
  EXPECT_TRUE(StandingViolatedAt(log, 43, o));
  log.waist_tilt[44] = 0.5;
  EXPECT_FALSE(StandingViolatedAt(log, 44, o));  // no posture limit
  MarginOptions posture = o;
  posture.max_waist_tilt = 0.4;
  EXPECT_TRUE(StandingViolatedAt(log, 44, posture));
  // The combined form: the CoM's signed distance to the polygon.
  EXPECT_FALSE(StandingViolatedAt(log, 40, kOptions));  // com_outside -0.02 there
  log.com_outside[40] = 1e-4;
  EXPECT_TRUE(StandingViolatedAt(log, 40, kOptions));
}

TEST(Margins, AStoppedRollOutKeepsItsViolationWithoutAFallPenalty) {
  LiftBoxLog log = SyntheticLog(100, 0.25, 0.20, 0.5);
  const MarginOptions o;
  for (int k = 0; k < log.rollout.steps; ++k) SetSupport(&log, k, 0.0, 0.0);
  SetSupport(&log, 15, 0.09, 0.0);  // 1 cm ahead of the front edge at tick 15
  const Vec whole = ComputeMargins(log, o);
  log.rollout.steps = 16;  // stopped one tick later (tick 16 not recorded)
  log.rollout.outcome = sim::Outcome::kStopped;
  const Vec g = ComputeMargins(log, o);
  EXPECT_DOUBLE_EQ(g[0], 0.01);  // front: the same violation as in the whole roll-out
  EXPECT_DOUBLE_EQ(whole[0], 0.01);
  EXPECT_GT(g[6], 0.0);           // grasp not yet reached at tick 15
  EXPECT_LT(whole[6], 0.0);       // (reached later in the whole roll-out)
  EXPECT_DOUBLE_EQ(g[8], -1.0);   // not a QP failure
  const Evaluation e = Summarize(log, Vec::Ones(2), o, false);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.outcome, sim::Outcome::kStopped);
}

}  // namespace
}  // namespace wbmo::task
