// A roll-out in MuJoCo with the whole-body controller in the loop (paper Section III-E): a
// generic simulator. What the controller tracks comes from a ReferenceSource, what is
// measured and when the roll-out ends from an Observer; both belong to the task (the
// lift-box task's are in task/lift_box/simulation.h). This file knows no body, box or task
// name.
//
// Time line of one roll-out (RolloutOptions):
//   settle   [-settle_time, 0): home posture, servo targets = home, no controller, not
//            recorded: the robot comes to rest on its soles.
//   task     [0, duration): phase z = t / duration runs 0 -> 1 (the references' business).
//   hold     [duration, duration + hold_time): the references stay at their z = 1 values.
// Every roll-out has the same planned length N = round((duration + hold_time) /
// control_period) control ticks, whatever the references, so a cost can sum the same number
// of ticks.
//
// The settle is the same for every roll-out that resets to the same state (home, the
// observer's props): a Rollout keeps the state its last settle ended in and reuses it when
// the next reset gives the same qpos, qvel, act, warm start, time, ctrl, mocap poses and
// applied forces (bit-identical to settling again; 300 of 5300 physics steps of a lift).
//
// Start: q_c(0) = the measured base pose after settling, joints at the servo targets (home),
// so the servo targets do not jump at t = 0; the measured joints differ from them only by the
// servos' sag under gravity (a few mrad).
//
// Timing: each physics step is mj_step1 + mj_step2 (= mj_step for the Euler integrator), the
// measurement of tick k reading the kinematics and contacts mj_step1 computed for t_k. The
// torque row of tick k is the mean actuator force over its physics steps.
//
// One control tick k (t_k = k control_period):
//   1. observe (Observer::Observe): the measured state at t_k; the observer may end the
//      roll-out (e.g. a fall) or change the controller (e.g. a carried load);
//   2. references (ReferenceSource::Update) into the controller's tasks;
//   3. the controller solves its stack at its own configuration q_c (base included) and
//      returns dq; q_c <- mj_integratePos(q_c, dq, control_period). q_c is NOT re-based on the
//      measured state: the joint part of q_c is the servos' target, and sag under gravity
//      would otherwise accumulate into a sinking robot;
//   4. physics: control_period / physics_dt mj_step's (1 ms), the servo targets moving
//      linearly from the joint part of the old q_c to the new one; Observer::BeforeStep
//      before each (external forces); a MuJoCo warning or a joint speed beyond
//      max_joint_speed aborts the roll-out (kSimUnstable).
// Any abort (observer, QP failure, instability) ends Run() early with log->outcome and a
// reason naming the time and what fired; the log keeps the complete ticks before it.
//
// Why 200 Hz: one controller step (two QP levels, 34 unknowns) costs about as much as a few
// physics steps; at 200 Hz (5 physics steps per tick) a roll-out costs ~1.1x bare stepping
// (bench/rollout_bench.cc), at 100 Hz the tracking lags enough to change verdicts, and 500 Hz
// or 1 kHz would cost 2-4x. The period is the controller config's control_period.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "wbmo/common/types.h"
#include "wbmo/control/controller.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"
#include "wbmo/sim/physics.h"

namespace wbmo::sim {

struct RolloutOptions {
  double control_period = 0.005;  // s, the controller's period, a multiple of the timestep
  double settle_time = 0.3;       // s
  double duration = 4.0;          // s, phase 0 -> 1
  double hold_time = 1.0;         // s
  double max_joint_speed = 50.0;  // rad/s (and m/s for the base): beyond = diverged
};

// What the controller tracks.
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  // Once per roll-out, after settling, before tick 0. `controller` is fresh, every task
  // holding its value at q_c(0); `start` holds the kinematics of q_c(0).
  virtual void Start(const robot::RobotData& start, control::Controller* controller) = 0;
  // Tick k at t = t_k (s from the task start; phase z = min(t / duration, 1)): sets the
  // references of the controller's tasks. `measured` holds the simulated robot at t_k.
  virtual void Update(int k, double t, const robot::RobotData& measured,
                      control::Controller* controller) = 0;
};

// Why an observer ends a roll-out.
struct Stop {
  Outcome outcome = Outcome::kFell;
  std::string reason;  // with the time and the numbers that fired
};

// What is measured, and when the roll-out is over.
class Observer {
 public:
  virtual ~Observer() = default;
  // After the reset to home, before settling: e.g. props back in place, no external force.
  virtual void Reset(mjData* d) = 0;
  // Tick k at t_k, `measured` holding the state mj_step1 computed (positions, contacts).
  // Records what it measures; may change the controller's tasks (a carried load) and the
  // simulation's external forces. Returns false with *stop filled to end the roll-out.
  virtual bool Observe(int k, double t, robot::RobotData* measured,
                       control::Controller* controller, Stop* stop) = 0;
  // Before each physics step (current kinematics): external forces, props.
  virtual void BeforeStep(mjData* d) = 0;
};

// Work memory of one roll-out thread: its own mjData, controller, kinematics scratch and log.
// Construct once per thread and call Run() for each roll-out. Each Run() builds a fresh
// control::Controller (a few small allocations; no QP warm start crosses roll-outs, so a
// result never depends on what ran before); the loop itself allocates nothing and the log is
// reused. Not thread-safe; one Rollout per thread. The RobotModel is shared read-only and
// must outlive this object.
class Rollout {
 public:
  // `controller`: the stack, tasks and gains (control::); its control_period must equal
  // options.control_period. Throws wbmo::Error for a control period that is not a multiple
  // of the model's timestep, non-positive durations, ...
  Rollout(const robot::RobotModel& model, const control::ControllerConfig& controller,
          const RolloutOptions& options);
  ~Rollout();
  Rollout(const Rollout&) = delete;
  Rollout& operator=(const Rollout&) = delete;

  // One roll-out (header comment). Fills *log (reused across calls). Deterministic: the same
  // inputs give a bit-identical log. Never throws for a failing roll-out: the observer's
  // stops, QP failures and simulation instabilities end it early with log->outcome and
  // log->reason.
  void Run(ReferenceSource* references, Observer* observer, RolloutLog* log);

  const robot::RobotModel& model() const;
  const control::ControllerConfig& controller_config() const { return controller_config_; }
  // The controller of the last Run (tasks and handles; rebuilt by each Run).
  control::Controller& controller();
  const RolloutOptions& options() const { return options_; }
  int planned_steps() const { return planned_steps_; }
  int substeps() const { return substeps_; }  // physics steps per control tick
  // Counts every physics step the following Runs take (settling included; a reused settle
  // takes none) into *profile (reset by each Run, MuJoCo's timers taken at its end);
  // nullptr = none (the default).
  void set_profile(PhysicsProfile* profile) { profile_ = profile; }

 private:
  struct Impl;
  // The steps of Run (header comment). Those returning bool return false when the roll-out
  // ended there (log finished).
  void StartLog(RolloutLog* log) const;
  bool ResetAndSettle(Observer* observer, RolloutLog* log);
  void StartController(ReferenceSource* references);
  bool RunTick(int k, ReferenceSource* references, Observer* observer, RolloutLog* log);
  void RecordTick(int k, double t, int status, RolloutLog* log);
  bool StepPhysics(int k, double t, Observer* observer, RolloutLog* log);
  bool DetectInstability(std::string* why) const;
  void Finish(Outcome outcome, std::string reason, int steps, RolloutLog* log) const;

  std::unique_ptr<Impl> impl_;
  RolloutOptions options_;
  control::ControllerConfig controller_config_;
  int planned_steps_ = 0;
  int task_steps_ = 0;
  int substeps_ = 0;
  PhysicsProfile* profile_ = nullptr;
};

}  // namespace wbmo::sim
