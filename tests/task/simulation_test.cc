// The lift-box task inside a roll-out (task/lift_box/simulation.h): references that start at
// the measured value and blend into the ProMP, the grasp and the box, the payload's wrench,
// absurd references, bad channels.
#include "wbmo/task/lift_box/simulation.h"

#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "task/synthetic_task.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::task {
namespace {

using fixtures::Synthetic;
using ::testing::HasSubstr;

TEST(LiftBoxReferences, StartAtTheMeasuredValueAndBlendIntoTheProMP) {
  const auto& t = *Synthetic();
  LiftBoxWorker worker(Synthetic());
  worker.Evaluate("synthetic", t.StartPoint("synthetic"));
  const LiftBoxLog& log = worker.log();
  ASSERT_GT(log.rollout.steps, 200);
  ASSERT_EQ(log.channels, (std::vector<std::string>{"Waist.z", "CoM.x", "LeftHand.x",
                                                    "RightHand.x", "LeftHand.z", "RightHand.z"}));
  // t = 0: reference = value at q_c(0), within the servo sag of the measured value.
  for (int ch = 0; ch < static_cast<int>(log.channels.size()); ++ch)
    EXPECT_NEAR(log.reference(0, ch), log.achieved(0, ch), 5e-3) << log.channels[ch];
  // After the blend the reference is the ProMP.
  const double Tc = log.rollout.control_period, T = t.config().rollout.duration;
  const int k = static_cast<int>(std::lround(1.0 / Tc));
  const promp::ProMP& p = t.Set("synthetic").promp;
  Vec y(4), dy(4);
  p.Evaluate(1.0 / T, p.weights(), y, dy);
  EXPECT_NEAR(log.reference(k, 0), y[0], 1e-12);
  EXPECT_NEAR(log.reference(k, 2), y[2], 1e-12);
  // Both hands follow the same X and Z (Eqs. 11-12).
  EXPECT_EQ(log.reference(k, 2), log.reference(k, 3));
  EXPECT_EQ(log.reference(k, 4), log.reference(k, 5));
}

TEST(LiftBoxObserver, AttachesThePayloadAtTheGraspAndMovesTheBox) {
  const auto& t = *Synthetic();
  LiftBoxWorker worker(Synthetic());
  worker.Evaluate("synthetic", t.StartPoint("synthetic"));
  const LiftBoxLog& log = worker.log();
  ASSERT_EQ(log.rollout.outcome, sim::Outcome::kCompleted) << log.rollout.reason;
  ASSERT_GT(log.grasp_step, 0);
  const int g = log.grasp_step;
  EXPECT_EQ(log.payload[g - 1], 0);
  EXPECT_EQ(log.payload[g], 1);
  // The grasp tick is the first at which both hands are in the region (Eqs. 15-16).
  for (int k = 0; k <= g; ++k) {
    const double v = GraspViolation(t.config().scene.grasp, log.p_lhand.row(k).transpose(),
                                    log.p_rhand.row(k).transpose());
    EXPECT_EQ(v < 0.0, k == g) << k;
  }
  // The box stays on the floor until then and rises with the hands afterwards.
  EXPECT_EQ(log.p_box.row(0), log.p_box.row(g));
  EXPECT_GT(log.p_box(log.rollout.steps - 1, 2), log.p_box(g, 2) + 0.1);
  // Standing all along: both feet on the floor, the CoM inside the polygon.
  EXPECT_EQ(log.contact[log.rollout.steps - 1], sim::kLeftFootContact | sim::kRightFootContact);
  EXPECT_LT(log.com_outside.head(log.rollout.steps).maxCoeff(), 0.0);
}

TEST(Payload, WrenchIsHalfTheWeightAtTheHandWithItsMoment) {
  const robot::RobotModel& model = Synthetic()->model();
  robot::RobotData data(model);
  mjData* d = data.mj();
  Payload payload(model, 1.0, "box");
  payload.Reset(d);
  payload.Attach(d);
  payload.Apply(d);
  const int site = model.FrameId("left_hand");
  const int body = model.mj()->site_bodyid[site];
  const Vec3 p(d->site_xpos + 3 * site);
  const Vec3 com(d->xipos + 3 * body);
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> w(d->xfrc_applied + 6 * body);
  const Vec3 f(0, 0, -0.5 * 9.81);
  EXPECT_NEAR((w.head<3>() - f).norm(), 0.0, 1e-12);
  EXPECT_NEAR((w.tail<3>() - (p - com).cross(f)).norm(), 0.0, 1e-12);
  EXPECT_GT(w.tail<3>().norm(), 0.0);  // the palm is not at the hand body's CoM
  payload.Reset(d);
  using Wrench = Eigen::Matrix<double, 6, 1>;
  EXPECT_EQ(Eigen::Map<const Wrench>(d->xfrc_applied + 6 * body).norm(), 0.0);
}

TEST(Payload, TheBoxMustBeAMocapBodyOfTheModel) {
  const robot::RobotModel& model = Synthetic()->model();
  EXPECT_GE(Payload(model, 1.0, "box").box_mocap(), 0);
  EXPECT_EQ(Payload(model, 1.0, "").box_mocap(), -1);  // no box drawn
  try {
    Payload(model, 1.0, "chest");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'chest'"));
    EXPECT_THAT(e.what(), HasSubstr("must be a mocap body"));
  }
  EXPECT_THROW(Payload(model, 1.0, "crate"), Error);
}

TEST(GraspViolation, IsTheWorseHandAndAxis) {
  const GraspRegion g;  // x > 0.15, z < 0.30
  EXPECT_NEAR(GraspViolation(g, Vec3(0.20, 0.1, 0.25), Vec3(0.20, -0.1, 0.25)), -0.05, 1e-12);
  // Right hand too high by 0.10.
  EXPECT_NEAR(GraspViolation(g, Vec3(0.20, 0.1, 0.25), Vec3(0.20, -0.1, 0.40)), 0.10, 1e-12);
  // Left hand 0.05 short in X.
  EXPECT_NEAR(GraspViolation(g, Vec3(0.10, 0.1, 0.25), Vec3(0.20, -0.1, 0.2)), 0.05, 1e-12);
}

TEST(LiftBoxWorker, AbsurdReferencesEndEarlyWithAReasonInsteadOfThrowing) {
  const auto& t = *Synthetic();
  LiftBoxWorker worker(Synthetic());
  Vec x = t.StartPoint("synthetic");
  x.head(5).setConstant(-5.0);  // waist 5 m under the floor
  Evaluation e;
  EXPECT_NO_THROW(e = worker.Evaluate("synthetic", x));
  EXPECT_NE(e.outcome, sim::Outcome::kCompleted);
  EXPECT_LT(e.steps, e.planned_steps);
  EXPECT_FALSE(e.reason.empty());
  EXPECT_FALSE(e.feasible);
}

TEST(LiftBoxReferences, BadChannelsAreErrors) {
  const auto& t = *Synthetic();
  const LiftBoxConfig& c = t.config();
  sim::Rollout rollout(t.model(), c.controller, c.rollout);
  BodyPointMeter meter(t.model());
  auto make = [&](std::vector<Channel> channels) {
    return LiftBoxReferences(t.model(), c.controller, rollout.controller(), std::move(channels),
                             c.rollout.duration, c.scene.blend_time, &meter);
  };
  EXPECT_THROW(make({{"Head", 0, 0}}), Error);   // no Cartesian reference
  EXPECT_THROW(make({{"Waist", 0, 0}}), Error);  // Waist X is free
  EXPECT_THROW(make({{"Nope", 2, 0}}), Error);
  LiftBoxReferences ok = make({{"Waist", 2, 0}});
  LiftBoxLog log;
  EXPECT_THROW(ok.Prepare(nullptr, Vec(), &log), Error);  // channels need a ProMP
  const promp::ProMP& p = t.Set("synthetic").promp;
  EXPECT_THROW(ok.Prepare(&p, Vec::Zero(3), &log), Error);
  EXPECT_THROW(make({{"Waist", 2, 9}}).Prepare(&p, p.weights(), &log), Error);
}

// Early stop (simulation.h, "Verdict only"): a feasible roll-out is the same bit for bit; an
// infeasible one whose CoM leaves the support ends as kStopped, sooner, with the same verdict
// and the violated support margin still > 0.
TEST(LiftBoxWorker, EarlyStopEndsOnlyInfeasibleRollOutsAndKeepsTheirVerdict) {
  const auto& t = *Synthetic();
  LiftBoxWorker worker(Synthetic());
  const Vec x0 = t.StartPoint("synthetic");
  const Evaluation a = worker.Evaluate("synthetic", x0);
  const Evaluation b = worker.Evaluate("synthetic", x0, EarlyStop::kWhenInfeasible);
  ASSERT_TRUE(a.feasible) << a.reason;
  EXPECT_EQ(b.cost, a.cost);
  EXPECT_EQ(b.margins, a.margins);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.outcome, sim::Outcome::kCompleted);
  // Lean the CoM forward step by step until the early-stopped roll-out is stopped.
  bool stopped = false;
  for (double lean = 0.02; lean <= 0.3 && !stopped; lean += 0.02) {
    Vec x = x0;
    x.tail(5).array() += lean;
    const Evaluation whole = worker.Evaluate("synthetic", x);
    const Evaluation cut = worker.Evaluate("synthetic", x, EarlyStop::kWhenInfeasible);
    EXPECT_EQ(cut.feasible, whole.feasible) << lean;
    if (cut.outcome != sim::Outcome::kStopped) continue;
    stopped = true;
    EXPECT_FALSE(whole.feasible);
    EXPECT_LT(cut.steps, whole.steps);
    EXPECT_THAT(cut.reason, HasSubstr("stopped at t = "));
    EXPECT_GT(std::max({cut.margin("front"), cut.margin("back"), cut.margin("left"),
                        cut.margin("right")}),
              0.0);
    EXPECT_LT(cut.sim_seconds, whole.sim_seconds);
  }
  EXPECT_TRUE(stopped) << "no lean made the early-stopped roll-out stop";
}

}  // namespace
}  // namespace wbmo::task
