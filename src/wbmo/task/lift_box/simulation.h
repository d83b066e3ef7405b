// The lift-box task inside a roll-out (paper Section IV-A): what the controller tracks (the
// ProMP references of the trajectory channels) and what the task watches at every control
// tick (standing, the grasp, the box). sim::Rollout runs them; it knows nothing of boxes.
//
// References. A channel is one task axis driven by one trajectory of the set's ProMP
// ("Waist.z" <- waist_z, "LeftHand.x" <- rhand_x, ...). With y(z) the ProMP value for the
// given weights and y_0 the channel's value at q_c(0) (the measured value up to the sag), the
// reference is
//   r(t) = y(z(t)) + (1 - b(t / blend_time)) (y_0 - y(0)),  b(s) = 10s^3 - 15s^4 + 6s^5,
// so it starts where the robot is and blends into the ProMP (b = 1 after blend_time) with
// continuous velocity; dr/dt = y'(z) / duration - b'(t / blend_time) / blend_time (y_0 -
// y(0)). Every other task axis is held at its value at q_c(0) (the controller's reference
// at its reset). What a channel measures follows from its controller task (its frame's
// position, or the task's CoM), not from its name.
//
// Observation at tick k (the measured state of the simulated robot):
//   hand, waist and CoM positions, foot contacts, the support polygon (the soles of the feet
//   in contact, or off the floor for at most fall.max_foot_air_time); the fall check
//   (FallCriteria: ends the roll-out as sim::Outcome::kFell); the grasp check (Eqs. 15-16,
//   payload.h), attaching the box the first time both hands are in the region. From then
//   on the box's weight acts on the hands before every physics step and, with
//   payload_in_com, the box is part of the CoM the controller's CoM tasks track, the CoM
//   channels measure and the support checks judge.
//
// Verdict only (Prepare with MarginOptions): for an evaluation that needs f only when the
// roll-out is feasible (the (1+1)-CMA-ES), the observer also ends the roll-out one tick after
// a recorded tick made a standing margin > 0 (StandingViolatedAt, margins.h), as
// sim::Outcome::kStopped: the verdict "infeasible" is then certain. Feasible roll-outs are
// never stopped, so their F and margins are those of the whole roll-out.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/control/controller.h"
#include "wbmo/promp/promp.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/render.h"
#include "wbmo/sim/rollout.h"
#include "wbmo/sim/support.h"
#include "wbmo/task/lift_box/log.h"
#include "wbmo/task/lift_box/payload.h"

namespace wbmo::task {

struct MarginOptions;  // margins.h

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

// The task's side of a roll-out (configs/lift_box.yaml `rollout`, `thresholds`, `payload`).
struct SceneOptions {
  double blend_time = 0.5;       // s
  double payload_mass = 1.0;     // kg
  std::string payload_body;      // MJCF mocap body drawn as the box ("" = none)
  bool payload_enabled = true;   // false: grasp is detected but no weight is applied (tests)
  bool payload_in_com = true;    // header comment
  GraspRegion grasp;             // Eqs. 15-16
  FallCriteria fall;
};

// One task axis driven by one ProMP trajectory; the task is any controller task of type
// frame or com controlling that axis.
struct Channel {
  std::string task;          // controller task name, e.g. Waist, CoM, LeftHand
  int axis = 0;              // 0 = X, 1 = Y, 2 = Z (world)
  int trajectory = 0;        // index into the ProMP's trajectories
  std::string Name() const;  // "Waist.z"
};

// The task's measurement of its body points on a robot state: hand, waist and CoM positions,
// the CoM including the carried box once it counts (SceneOptions::payload_in_com).
class BodyPointMeter {
 public:
  explicit BodyPointMeter(const robot::RobotModel& model);
  void set_load(double mass) { load_mass_ = mass; }
  double load() const { return load_mass_; }
  // The task's CoM in `d` (site poses current).
  Vec3 Com(const robot::RobotData& d) const;
  Vec3 LeftHand(const robot::RobotData& d) const { return Site(d, lhand_); }
  Vec3 RightHand(const robot::RobotData& d) const { return Site(d, rhand_); }
  Vec3 Waist(const robot::RobotData& d) const { return Site(d, waist_); }
  int lhand_site() const { return lhand_; }
  int rhand_site() const { return rhand_; }
  int waist_site() const { return waist_; }

 private:
  static Vec3 Site(const robot::RobotData& d, int site) {
    return Vec3(d.mj()->site_xpos + 3 * site);
  }
  const robot::RobotModel& model_;
  int waist_ = -1, lhand_ = -1, rhand_ = -1;
  double load_mass_ = 0.0;  // box mass counted in the task's CoM now
};

// The ProMP references of the channels (header comment), recording reference and measured
// value of each channel into the log.
class LiftBoxReferences final : public sim::ReferenceSource {
 public:
  // Resolves each channel against `controller` (the roll-out's; the handles stay valid for
  // every controller of the same config). Throws wbmo::Error for a channel on a task or axis
  // the controller lacks.
  LiftBoxReferences(const robot::RobotModel& model, const control::ControllerConfig& config,
                    control::Controller& controller, std::vector<Channel> channels,
                    double duration, double blend_time, const BodyPointMeter* meter);

  // The next roll-out tracks `promp` at weights w (K = promp.num_weights(); nullptr with no
  // channels) and records into *log. Throws wbmo::Error for sizes that do not match.
  void Prepare(const promp::ProMP* promp, const Eigen::Ref<const Vec>& w, LiftBoxLog* log);
  void Start(const robot::RobotData& start, control::Controller* controller) override;
  void Update(int k, double t, const robot::RobotData& measured,
              control::Controller* controller) override;
  const std::vector<Channel>& channels() const { return channels_; }

 private:
  double ChannelValue(std::size_t c, const robot::RobotData& d) const;

  std::vector<Channel> channels_;
  std::vector<control::ReferenceHandle> handles_;
  std::vector<int> channel_site_;  // per channel: frame site, or -1 for a CoM task
  double duration_, blend_time_;
  const BodyPointMeter* meter_;
  const promp::ProMP* promp_ = nullptr;
  Vec w_;
  LiftBoxLog* log_ = nullptr;
  Vec y0_, y_start_, y_, dy_;  // per channel: value at q_c(0), ProMP y(0); per trajectory
};

// Standing, grasp and payload at every tick (header comment), into the log.
class LiftBoxObserver final : public sim::Observer {
 public:
  LiftBoxObserver(const robot::RobotModel& model, const control::Controller& controller,
                  const SceneOptions& options, BodyPointMeter* meter);
  // The next roll-out records into *log; with `verdict_only` (the task's margin options) it
  // also stops once infeasible for good (header comment).
  void Prepare(LiftBoxLog* log, const MarginOptions* verdict_only = nullptr) {
    log_ = log;
    verdict_only_ = verdict_only;
  }
  void Reset(mjData* d) override;
  bool Observe(int k, double t, robot::RobotData* measured, control::Controller* controller,
               sim::Stop* stop) override;
  void BeforeStep(mjData* d) override { payload_.Apply(d); }

 private:
  const mjModel* m_;
  SceneOptions options_;
  BodyPointMeter* meter_;
  Payload payload_;
  sim::SupportMonitor support_;
  std::vector<int> com_tasks_;  // controller task indices of the CoM tasks
  double last_contact_[2] = {0.0, 0.0};
  LiftBoxLog* log_ = nullptr;
  const MarginOptions* verdict_only_ = nullptr;
  double violated_at_ = -1.0;  // verdict only: t of the first recorded tick with a standing
                               // margin > 0 (s), -1 before
};

// The box along its recorded path and the grasp in the caption, for the video of a roll-out
// (sim::WriteRolloutVideo). `log` must outlive the scene.
sim::VideoScene VideoSceneOf(const LiftBoxLog& log, const robot::RobotModel& model,
                             const SceneOptions& options);

}  // namespace wbmo::task
