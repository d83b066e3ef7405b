// The generic roll-out: the controller in the loop, references and observer as plug-ins.
// Standing still, an observer's stop, external forces before each physics step, determinism,
// setup errors. (The lift-box references and checks: tests/task/simulation_test.cc.)
#include "wbmo/sim/rollout.h"

#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/common/yaml.h"
#include "wbmo/robot/robot_data.h"

namespace wbmo::sim {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kSource(WBMO_SOURCE_DIR);

const robot::RobotModel& Model() {
  static const robot::RobotModel model = robot::RobotModel::Load(kSource / "models/icub");
  return model;
}

// The shipped experiment's controller (configs/controller_s1.yaml: stack S1, Eq. 4).
control::ControllerConfig Controller() {
  return control::LoadControllerConfigFile(kSource / "configs/controller_s1.yaml");
}

RolloutOptions Options(const control::ControllerConfig& c, double duration) {
  RolloutOptions o;
  o.control_period = c.control_period;
  o.duration = duration;
  o.hold_time = 0.0;
  return o;
}

// Every task holds its value at q_c(0); counts the calls (updates: of the last roll-out).
class HoldStill final : public ReferenceSource {
 public:
  void Start(const robot::RobotData&, control::Controller*) override {
    ++starts;
    updates = 0;
  }
  void Update(int k, double, const robot::RobotData&, control::Controller*) override {
    EXPECT_EQ(k, updates);
    ++updates;
  }
  int starts = 0, updates = 0;
};

// Watches the base height; stops at tick `stop_at` (-1: never); pushes the pelvis forward
// with `push` N before every physics step.
class Watch final : public Observer {
 public:
  void Reset(mjData*) override {
    ++resets;
    min_height = 1e9;
  }
  bool Observe(int k, double t, robot::RobotData* measured, control::Controller*,
               Stop* stop) override {
    min_height = std::min(min_height, measured->mj()->qpos[2]);
    if (k != stop_at) return true;
    stop->outcome = Outcome::kFell;
    stop->reason = "told to stop at t = " + std::to_string(t);
    return false;
  }
  void BeforeStep(mjData* d) override {
    ++steps;
    const int base = Model().mj()->jnt_bodyid[0];  // the free joint's body
    d->xfrc_applied[6 * base + 0] = push;
  }
  int stop_at = -1;
  double push = 0.0;
  int resets = 0, steps = 0;
  double min_height = 1e9;
};

TEST(Rollout, StandsTenSecondsWithTheControllerInTheLoop) {
  const auto c = Controller();
  Rollout rollout(Model(), c, Options(c, 10.0));
  HoldStill refs;
  Watch watch;
  RolloutLog log;
  rollout.Run(&refs, &watch, &log);
  ASSERT_EQ(log.outcome, Outcome::kCompleted) << log.reason;
  ASSERT_EQ(log.steps, 2000);
  EXPECT_EQ(refs.starts, 1);
  EXPECT_EQ(refs.updates, 2000);
  EXPECT_EQ(watch.resets, 1);
  EXPECT_EQ(watch.steps, 2000 * rollout.substeps());
  double drift = 0.0;
  for (int k = 0; k < log.steps; ++k)
    drift = std::max(drift, (log.qpos.row(k).head<3>() - log.qpos.row(0).head<3>()).norm());
  EXPECT_LT(drift, 0.01);
  EXPECT_EQ(log.qp_status.head(log.steps).maxCoeff(), 0);
  // The servo targets (joint part of q_c) stay where they started: q_c is not re-based.
  EXPECT_LT((log.q_target.row(log.steps - 1) - log.q_target.row(0)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Rollout, AProfileCountsEveryPhysicsStepAndTheStageTimers) {
  const auto c = Controller();
  Rollout rollout(Model(), c, Options(c, 0.5));
  HoldStill refs;
  Watch watch;
  RolloutLog log;
  PhysicsProfile profile;
  rollout.set_profile(&profile);
  {
    const ScopedStageTimers timers;
    rollout.Run(&refs, &watch, &log);
  }
  ASSERT_EQ(log.outcome, Outcome::kCompleted) << log.reason;
  const long settle = std::lround(rollout.options().settle_time / Model().timestep());
  EXPECT_EQ(profile.steps, settle + log.steps * rollout.substeps());
  // Standing on both soles: a contact per foot at least; a pyramidal condim-3 contact has 4
  // constraint rows.
  EXPECT_GE(profile.ncon_max, 2);
  EXPECT_GE(profile.nefc_max, 4 * profile.ncon_max);
  EXPECT_GT(profile.iter_sum, 0);
  EXPECT_GT(profile.timers[mjTIMER_POSITION].number, 0);
  EXPECT_GT(profile.timers[mjTIMER_CONSTRAINT].duration, 0.0);
  // Reset by the next Run (which reuses the settle: rollout.h); without timers MuJoCo counts
  // the calls but measures no time.
  rollout.Run(&refs, &watch, &log);
  EXPECT_EQ(profile.steps, log.steps * rollout.substeps());
  EXPECT_EQ(profile.timers[mjTIMER_POSITION].duration, 0.0);
}

TEST(Rollout, AnObserversStopEndsTheRollOutWithItsReason) {
  const auto c = Controller();
  Rollout rollout(Model(), c, Options(c, 2.0));
  HoldStill refs;
  Watch watch;
  watch.stop_at = 37;
  RolloutLog log;
  rollout.Run(&refs, &watch, &log);
  EXPECT_EQ(log.outcome, Outcome::kFell);
  EXPECT_EQ(log.steps, 37);  // the ticks before the stop are complete
  EXPECT_THAT(log.reason, HasSubstr("told to stop at t = 0.185"));
  EXPECT_EQ(refs.updates, 37);  // no references for the stopped tick
  EXPECT_DOUBLE_EQ(log.sim_seconds, 37 * c.control_period);
}

TEST(Rollout, TheObserversForcesActOnTheRobot) {
  const auto c = Controller();
  Rollout rollout(Model(), c, Options(c, 1.0));
  HoldStill refs;
  Watch calm, pushed;
  pushed.push = 40.0;  // N forward on the pelvis (the controller holds the robot: mm)
  RolloutLog a, b;
  rollout.Run(&refs, &calm, &a);
  rollout.Run(&refs, &pushed, &b);
  ASSERT_GT(a.steps, 10);
  ASSERT_GT(b.steps, 10);
  const int k = std::min(a.steps, b.steps) - 1;
  EXPECT_GT(b.qpos(k, 0) - a.qpos(k, 0), 1e-3);  // the base went forward (6.5 mm)
}

TEST(Rollout, IsBitIdenticalWhenRepeated) {
  const auto c = Controller();
  Rollout a(Model(), c, Options(c, 1.0));
  Rollout b(Model(), c, Options(c, 1.0));
  HoldStill refs;
  Watch calm, pushed;
  pushed.push = 5.0;
  RolloutLog first, second, fresh;
  a.Run(&refs, &calm, &first);
  a.Run(&refs, &pushed, &second);  // something else in between
  a.Run(&refs, &calm, &second);
  b.Run(&refs, &calm, &fresh);
  ASSERT_EQ(first.steps, second.steps);
  EXPECT_TRUE((first.tau.array() == second.tau.array()).all());
  EXPECT_TRUE((first.qpos.array() == second.qpos.array()).all());
  EXPECT_TRUE((first.tau.array() == fresh.tau.array()).all());
}

// Pushes the pelvis from the reset on, so the settle starts from another state.
class LeanWhileSettling final : public Observer {
 public:
  void Reset(mjData* d) override { d->xfrc_applied[6 * Model().mj()->jnt_bodyid[0]] = 20.0; }
  bool Observe(int, double, robot::RobotData*, control::Controller*, Stop*) override {
    return true;
  }
  void BeforeStep(mjData*) override {}
};

TEST(Rollout, ASettleIsReusedOnlyFromTheSameStartAndBitIdentical) {
  const auto c = Controller();
  Rollout a(Model(), c, Options(c, 0.5));
  HoldStill refs;
  Watch calm;
  LeanWhileSettling lean;
  RolloutLog first, again, leaned, fresh_leaned;
  PhysicsProfile profile;
  a.set_profile(&profile);
  a.Run(&refs, &calm, &first);
  const long settle = std::lround(a.options().settle_time / Model().timestep());
  EXPECT_EQ(profile.steps, settle + first.steps * a.substeps());
  a.Run(&refs, &lean, &leaned);  // another start: settles again
  EXPECT_EQ(profile.steps, settle + leaned.steps * a.substeps());
  Rollout b(Model(), c, Options(c, 0.5));
  b.Run(&refs, &lean, &fresh_leaned);
  EXPECT_TRUE((leaned.qpos.array() == fresh_leaned.qpos.array()).all());
  EXPECT_FALSE((leaned.qpos.array() == first.qpos.array()).all());
  a.Run(&refs, &calm, &again);
  a.Run(&refs, &calm, &again);  // the same start twice: the second reuses the settle
  EXPECT_EQ(profile.steps, again.steps * a.substeps());
  ASSERT_EQ(first.steps, again.steps);
  EXPECT_TRUE((first.qpos.array() == again.qpos.array()).all());
  EXPECT_TRUE((first.qvel.array() == again.qvel.array()).all());
  EXPECT_TRUE((first.tau.array() == again.tau.array()).all());
}

TEST(Rollout, BadSetupsAreErrors) {
  const auto c = Controller();
  RolloutOptions o = Options(c, 1.0);
  o.control_period = 0.0025;
  EXPECT_THROW(Rollout(Model(), c, o), Error);  // differs from the controller's
  control::ControllerConfig c2 = c;
  c2.control_period = 0.0025;
  EXPECT_THROW(Rollout(Model(), c2, o), Error);  // not a multiple of 1 ms
  RolloutOptions bad = Options(c, 0.0);
  EXPECT_THROW(Rollout(Model(), c, bad), Error);  // no task phase
  bad = Options(c, 1.0);
  bad.hold_time = -1.0;
  EXPECT_THROW(Rollout(Model(), c, bad), Error);
}

}  // namespace
}  // namespace wbmo::sim
