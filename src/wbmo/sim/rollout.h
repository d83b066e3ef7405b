// The lift-box roll-out in MuJoCo with the controller in the loop (paper Sections III-E, IV-A).
//
// Time line of one roll-out (all options in RolloutOptions, from configs/lift_box.yaml):
//   settle   [-settle_time, 0): home posture, servo targets = home, no controller, not
//            recorded: the robot comes to rest on its soles.
//   task     [0, duration): phase z = t / duration runs 0 -> 1 through the ProMP references.
//   hold     [duration, duration + hold_time): references stay at their z = 1 values.
// Every roll-out has the same planned length N = round((duration + hold_time) /
// control_period) control ticks, whatever the weights, so the cost sums the same number of
// ticks (task/lift_box.h).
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
//   1. measure (mjData): hand, waist and CoM positions, foot contacts, support polygon (the
//      soles of the feet in contact, or off the floor for at most fall.max_foot_air_time);
//      fall check; grasp check (Eqs. 15-16, sim/payload.h), attaching the box the first time;
//   2. references r(t_k), dr/dt(t_k) of every channel (below) into the controller's tasks;
//   3. the controller solves its stack at its own configuration q_c (base included) and
//      returns dq; q_c <- mj_integratePos(q_c, dq, control_period). q_c is NOT re-based on the
//      measured state: the joint part of q_c is the servos' target, and sag under gravity
//      would otherwise accumulate into a sinking robot;
//   4. physics: control_period / physics_dt mj_step's (1 ms), the servo targets moving
//      linearly from the joint part of the old q_c to the new one; the payload wrenches are
//      refreshed before each step; a MuJoCo warning or a joint speed beyond max_joint_speed
//      aborts the roll-out (kSimUnstable).
// Any abort (fall, QP failure, instability) ends Run() early with log->outcome and a reason
// naming the time and what fired; the log keeps the complete ticks before it.
//
// Why 200 Hz: one controller step (two QP levels, 34 unknowns) costs about as much as a few
// physics steps; at 200 Hz (5 physics steps per tick) a roll-out costs ~1.1x bare stepping
// (bench/rollout_bench.cc), at 100 Hz the tracking lags enough to change verdicts, and 500 Hz
// or 1 kHz would cost 2-4x. The period is the controller config's control_period.
//
// References. A channel is one task axis driven by one trajectory of the set's ProMP
// ("Waist.z" <- waist_z, "LeftHand.x" <- hand_x, ...). With y(z) the ProMP value for the
// given weights and y_0 the channel's value at q_c(0) (the measured value up to the sag), the
// reference is
//   r(t) = y(z(t)) + (1 - b(t / blend_time)) (y_0 - y(0)),  b(s) = 10s^3 - 15s^4 + 6s^5,
// so it starts where the robot is and blends into the ProMP (b = 1 after blend_time) with
// continuous velocity; dr/dt = y'(z) / duration - b'(t / blend_time) / blend_time (y_0 -
// y(0)). Every other task axis is held at its value at q_c(0) (the controller's reference
// at its reset).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/control/controller.h"
#include "wbmo/promp/promp.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"
#include "wbmo/sim/payload.h"
#include "wbmo/sim/support.h"

namespace wbmo::sim {

// When the robot is no longer standing (any criterion ends the roll-out as kFell). A fall is
// what falling is physically: the base sinking to the floor, a body other than the soles on
// the floor, a foot in the air, or the CoM far outside the support polygon. The waist tilt is
// a posture, not a fall; it is an optional posture limit (off unless max_waist_tilt > 0).
struct FallCriteria {
  double min_waist_height = 0.25;   // m, waist frame Z
  double max_com_outside = 0.05;    // m, CoM projection outside the support polygon
  double max_foot_air_time = 0.10;  // s, a foot without floor contact (double support task)
  bool no_other_contact = true;     // a body other than the feet touching the floor = fall
  double max_waist_tilt = 0.0;      // rad, posture limit on the angle between the waist Z
                                    // axis and world Z; 0 = no limit
};

struct RolloutOptions {
  double control_period = 0.005;  // s, the controller's period, a multiple of the timestep
  double settle_time = 0.3;       // s
  double duration = 4.0;          // s, phase 0 -> 1
  double blend_time = 0.5;        // s
  double hold_time = 1.0;         // s
  double payload_mass = 1.0;      // kg
  GraspRegion grasp;              // Eqs. 15-16
  FallCriteria fall;
  double max_joint_speed = 50.0;  // rad/s (and m/s for the base): beyond = diverged
  bool payload_enabled = true;    // false: grasp is detected but no weight is applied (tests)
  // The box in the balance: once attached, the box (a point mass at the hands' midpoint, where
  // its weight acts) is part of the CoM that the controller's CoM tasks track, the CoM
  // channels measure and the support checks judge (RolloutLog::com). false: the robot's CoM.
  bool payload_in_com = true;
};

// One task axis driven by one ProMP trajectory. The task is any controller task of type
// frame or com controlling that axis; what the channel measures follows from the task's
// config (its frame's position, or the task's CoM), not from its name.
struct Channel {
  std::string task;          // controller task name, e.g. Waist, CoM, LeftHand
  int axis = 0;              // 0 = X, 1 = Y, 2 = Z (world)
  int trajectory = 0;        // index into the ProMP's trajectories
  std::string Name() const;  // "Waist.z"
};

// Work memory of one roll-out thread: its own mjData, controller, kinematics scratch and log.
// Construct once per thread and call Run() for each weight vector. Each Run() builds a fresh
// control::Controller (a few small allocations; no QP warm start crosses roll-outs, so a
// result never depends on what ran before); the loop itself allocates nothing and the log is
// reused. Not thread-safe; one Rollout per thread. The RobotModel is shared read-only and
// must outlive this object.
class Rollout {
 public:
  // `controller`: the stack, tasks and gains (control::); its control_period must equal
  // options.control_period. `channels`: which ProMP trajectory drives which task axis (empty:
  // every task holds its start value, e.g. to test standing). Throws wbmo::Error for a
  // channel on a task or axis the controller lacks, a control period that is not a multiple
  // of the model's timestep, ...
  Rollout(const robot::RobotModel& model, const control::ControllerConfig& controller,
          const RolloutOptions& options, std::vector<Channel> channels);
  ~Rollout();
  Rollout(const Rollout&) = delete;
  Rollout& operator=(const Rollout&) = delete;

  // One roll-out (header comment) with the references of `promp` at weights w (K =
  // promp.num_weights(); nullptr with no channels). Fills *log (reused across calls).
  // Deterministic: the same inputs give a bit-identical log. Never throws for a failing
  // roll-out: falls, QP failures and simulation instabilities end it early with log->outcome
  // and log->reason.
  void Run(const promp::ProMP* promp, const Eigen::Ref<const Vec>& w, RolloutLog* log);

  const RolloutOptions& options() const { return options_; }
  const std::vector<Channel>& channels() const { return channels_; }
  int planned_steps() const { return planned_steps_; }
  int substeps() const { return substeps_; }  // physics steps per control tick

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RolloutOptions options_;
  std::vector<Channel> channels_;
  control::ControllerConfig controller_config_;
  int planned_steps_ = 0;
  int task_steps_ = 0;
  int substeps_ = 0;
};

}  // namespace wbmo::sim
