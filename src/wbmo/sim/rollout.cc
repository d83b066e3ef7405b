#include "wbmo/sim/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/control/tasks/com_task.h"

namespace wbmo::sim {
namespace {

constexpr const char* kAxisNames = "xyz";

// Quintic blend b(s) = 10 s^3 - 15 s^4 + 6 s^5 on [0, 1] and its derivative db/ds.
void Blend(double s, double* b, double* db) {
  if (s >= 1.0) {
    *b = 1.0;
    *db = 0.0;
    return;
  }
  if (s <= 0.0) {
    *b = 0.0;
    *db = 0.0;
    return;
  }
  const double s2 = s * s;
  *b = s2 * s * (10.0 - 15.0 * s + 6.0 * s2);
  *db = 30.0 * s2 * (1.0 - 2.0 * s + s2);
}

// Names of MuJoCo's warnings (mjtWarning order).
const char* WarningName(int w) {
  switch (w) {
    case mjWARN_INERTIA:
      return "inertia";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    case mjWARN_VGEOMFULL:
      return "visual geom buffer full";
    case mjWARN_BADQPOS:
      return "bad qpos";
    case mjWARN_BADQVEL:
      return "bad qvel";
    case mjWARN_BADQACC:
      return "bad qacc";
    case mjWARN_BADCTRL:
      return "bad ctrl";
    default:
      return "unknown";
  }
}

}  // namespace

std::string Channel::Name() const {
  return fmt::format("{}.{}", task, kAxisNames[std::clamp(axis, 0, 2)]);
}

// ---- Impl -------------------------------------------------------------------------------------

struct Rollout::Impl {
  Impl(const robot::RobotModel& model, const RolloutOptions& o)
      : model(model),
        m(model.mj()),
        data(model),
        kin(model),
        payload(model, o.payload_mass),
        support(model) {
    const auto nj = static_cast<Eigen::Index>(model.joints().size());
    q_c.resize(model.nq());
    q_next.resize(model.nq());
    dq.resize(model.nv());
    target_prev.resize(nj);
    target_next.resize(nj);
    target.resize(nj);
    tau.resize(nj);
    tau_sum.resize(nj);
    tau_limit.resize(nj);
    tau_limit_sum.resize(nj);
    q_joint.resize(nj);
    home_joints.resize(nj);
    for (Eigen::Index i = 0; i < nj; ++i)
      home_joints[i] = model.home_qpos()[model.joints()[static_cast<std::size_t>(i)].qpos_adr];
    frame_waist = model.FrameId("waist");
    frame_lhand = model.FrameId("left_hand");
    frame_rhand = model.FrameId("right_hand");
  }

  // Joint part of a configuration (nq) into joint order.
  void JointsOf(const Vec& q, Vec* out) const {
    const auto& joints = model.joints();
    for (std::size_t i = 0; i < joints.size(); ++i)
      (*out)[static_cast<Eigen::Index>(i)] = q[joints[i].qpos_adr];
  }

  // The task's CoM: the robot's, plus the box once attached (RolloutOptions::payload_in_com).
  Vec3 TaskCom(const robot::RobotData& d) const {
    if (load_mass <= 0.0) return robot::CenterOfMass(model, d);
    const double* x = d.mj()->site_xpos;
    const Vec3 mid = 0.5 * (Vec3(x + 3 * frame_lhand) + Vec3(x + 3 * frame_rhand));
    return robot::CenterOfMassWithLoad(model, d, load_mass, mid);
  }

  // Value of a channel's task axis from the kinematics in `d` (site poses and CoM current):
  // channel_site[c] >= 0 is the frame of a frame task, -1 the CoM.
  double ChannelValue(Eigen::Index c, const Channel& ch, const robot::RobotData& d) const {
    const int site = channel_site[static_cast<std::size_t>(c)];
    if (site < 0) return TaskCom(d)[ch.axis];
    return d.mj()->site_xpos[3 * site + ch.axis];
  }

  const robot::RobotModel& model;
  const mjModel* m;
  robot::RobotData data;  // the simulated robot
  robot::RobotData kin;   // kinematics of the controller's configuration q_c
  Payload payload;
  SupportMonitor support;
  Vec q_c, q_next, dq;
  Vec target_prev, target_next, target, tau, tau_sum, q_joint, home_joints;
  int frame_waist = -1, frame_lhand = -1, frame_rhand = -1;
  std::vector<int> channel_site;  // per channel: frame site, or -1 for a CoM task
  std::vector<int> com_tasks;     // controller task indices of the CoM tasks
  double load_mass = 0.0;         // box mass counted in the task's CoM now
  Vec tau_limit, tau_limit_sum;
  // Per channel: value at q_c(0) and ProMP y(0); per trajectory: y, dy/dz.
  Vec y0, y_start, y, dy;
  int warnings[mjNWARNING] = {};

  // The controller (rebuilt for every Run) and the reference handle of each channel.
  const control::ControllerConfig* controller_config = nullptr;
  std::unique_ptr<control::Controller> controller;
  std::vector<control::ReferenceHandle> handles;
};

Rollout::Rollout(const robot::RobotModel& model, const control::ControllerConfig& controller,
                 const RolloutOptions& options, std::vector<Channel> channels)
    : options_(options), channels_(std::move(channels)), controller_config_(controller) {
  const double dt = model.timestep();
  const double ratio = options_.control_period / dt;
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-9 * ratio)
    throw Error(
        fmt::format("control period {} s is not a whole multiple of the model's timestep "
                    "{} s",
                    options_.control_period, dt));
  if (!(options_.duration > 0) || options_.hold_time < 0 || options_.settle_time < 0 ||
      options_.blend_time < 0)
    throw Error("roll-out duration must be > 0 and settle, blend and hold times >= 0");
  task_steps_ = static_cast<int>(std::lround(options_.duration / options_.control_period));
  planned_steps_ = static_cast<int>(
      std::lround((options_.duration + options_.hold_time) / options_.control_period));
  for (const Channel& ch : channels_) {
    if (ch.axis < 0 || ch.axis > 2) throw Error(fmt::format("channel {}: bad axis", ch.Name()));
    const auto it = std::find_if(controller.tasks.begin(), controller.tasks.end(),
                                 [&](const control::TaskConfig& t) { return t.name == ch.task; });
    if (it == controller.tasks.end() ||
        (it->type != control::TaskType::kFrame && it->type != control::TaskType::kCom))
      throw Error(fmt::format("channel {}: task {} has no Cartesian position reference", ch.Name(),
                              ch.task));
  }
  if (std::abs(controller.control_period - options_.control_period) > 1e-12)
    throw Error(fmt::format("the controller's period {} s differs from the roll-out's {} s",
                            controller.control_period, options_.control_period));
  impl_ = std::make_unique<Impl>(model, options_);
  impl_->controller_config = &controller_config_;
  // Resolve the channels once (errors name the task and axis the controller lacks).
  impl_->controller = std::make_unique<control::Controller>(model, controller_config_);
  for (const Channel& ch : channels_) {
    const std::string row(1, kAxisNames[ch.axis]);
    impl_->handles.push_back(impl_->controller->Reference(ch.task, row));
    const control::TaskConfig& t =
        *std::find_if(controller.tasks.begin(), controller.tasks.end(),
                      [&](const control::TaskConfig& c) { return c.name == ch.task; });
    impl_->channel_site.push_back(t.type == control::TaskType::kCom ? -1 : model.FrameId(t.frame));
  }
  for (int i = 0; i < impl_->controller->num_tasks(); ++i) {
    if (dynamic_cast<const control::ComTask*>(&impl_->controller->task(i)))
      impl_->com_tasks.push_back(i);
  }
  const auto nc = static_cast<Eigen::Index>(channels_.size());
  impl_->y0.resize(nc);
  impl_->y_start.resize(nc);
}

Rollout::~Rollout() = default;

void Rollout::Run(const promp::ProMP* promp, const Eigen::Ref<const Vec>& w, RolloutLog* log) {
  const auto wall_start = std::chrono::steady_clock::now();
  Impl& I = *impl_;
  const robot::RobotModel& model = I.model;
  const mjModel* m = I.m;
  mjData* d = I.data.mj();
  const auto& joints = model.joints();
  const auto nj = static_cast<Eigen::Index>(joints.size());
  const auto nc = static_cast<Eigen::Index>(channels_.size());
  const RolloutOptions& o = options_;
  const double Tc = o.control_period;

  if (!channels_.empty()) {
    if (!promp) throw Error("Rollout::Run: channels need a ProMP");
    if (w.size() != promp->num_weights())
      throw Error(fmt::format("Rollout::Run: {} weights for a ProMP of {}", w.size(),
                              promp->num_weights()));
    for (const Channel& ch : channels_) {
      if (ch.trajectory < 0 || ch.trajectory >= promp->num_trajectories())
        throw Error(
            fmt::format("channel {}: trajectory {} not in the ProMP", ch.Name(), ch.trajectory));
    }
    if (I.y.size() != promp->num_trajectories()) {
      I.y.resize(promp->num_trajectories());
      I.dy.resize(promp->num_trajectories());
    }
  }

  // Log header and storage (reused: no allocation when the shape repeats).
  log->control_period = Tc;
  log->physics_dt = model.timestep();
  log->planned_steps = planned_steps_;
  log->task_steps = task_steps_;
  log->nq = model.nq();
  log->nv = model.nv();
  if (log->joint_names.size() != joints.size()) {
    log->joint_names.clear();
    for (const auto& j : joints) log->joint_names.push_back(j.name);
    log->tau_max.resize(nj);
    for (Eigen::Index i = 0; i < nj; ++i)
      log->tau_max[i] = joints[static_cast<std::size_t>(i)].torque_limit;
  }
  if (log->channels.size() != channels_.size()) {
    log->channels.clear();
    for (const Channel& ch : channels_) log->channels.push_back(ch.Name());
  }
  log->Allocate(static_cast<int>(nj), static_cast<int>(nc));

  // Reset: home posture, servo targets at home, box on the floor, no external force.
  robot::ResetToHome(model, &I.data);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  I.payload.Reset(d);
  I.load_mass = 0.0;
  mj_forward(m, d);
  for (int i = 0; i < mjNWARNING; ++i) I.warnings[i] = d->warning[i].number;

  auto finish = [&](Outcome outcome, std::string reason, int steps) {
    log->outcome = outcome;
    log->reason = std::move(reason);
    log->steps = steps;
    log->sim_seconds = steps * Tc;
    log->wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  // A new MuJoCo warning (MuJoCo may also have reset the state) or a runaway velocity.
  auto unstable = [&](std::string* why) {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number != I.warnings[i]) {
        *why =
            fmt::format("MuJoCo warning: {} (at index {})", WarningName(i), d->warning[i].lastinfo);
        return true;
      }
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!std::isfinite(d->qvel[i]) || std::abs(d->qvel[i]) > o.max_joint_speed) {
        *why = fmt::format("velocity {} of dof {} beyond {} (diverged)", d->qvel[i], i,
                           o.max_joint_speed);
        return true;
      }
    }
    return false;
  };

  // Settle at home (servo targets = home joint angles).
  const int settle_steps = static_cast<int>(std::lround(o.settle_time / model.timestep()));
  std::string why;
  for (int i = 0; i < settle_steps; ++i) {
    mj_step(m, d);
    if (unstable(&why)) return finish(Outcome::kSimUnstable, "during settling: " + why, 0);
  }

  // The controller's configuration: measured base pose, joints at the servo targets.
  I.q_c = Eigen::Map<const Vec>(d->qpos, model.nq());
  for (Eigen::Index i = 0; i < nj; ++i)
    I.q_c[joints[static_cast<std::size_t>(i)].qpos_adr] = I.home_joints[i];
  robot::ForwardKinematics(model, &I.kin, I.q_c);
  for (Eigen::Index c = 0; c < nc; ++c)
    I.y0[c] = I.ChannelValue(c, channels_[static_cast<std::size_t>(c)], I.kin);
  if (nc > 0) {
    promp->Evaluate(0.0, w, I.y, I.dy);
    for (Eigen::Index c = 0; c < nc; ++c)
      I.y_start[c] = I.y[channels_[static_cast<std::size_t>(c)].trajectory];
  }
  // A fresh controller: every task holds its value at q_c(0).
  I.controller = std::make_unique<control::Controller>(model, *I.controller_config);
  I.controller->HoldCurrent(I.q_c);

  double last_contact[2] = {0.0, 0.0};
  const double inv_n = 1.0 / substeps_;
  for (int k = 0; k < planned_steps_; ++k) {
    const double t = k * Tc;
    // 1. Measure the state at t_k (positions, contacts).
    mj_step1(m, d);
    const Vec3 p_l(d->site_xpos + 3 * I.frame_lhand);
    const Vec3 p_r(d->site_xpos + 3 * I.frame_rhand);
    const Vec3 p_w(d->site_xpos + 3 * I.frame_waist);
    const Vec3 com = I.TaskCom(I.data);
    // A foot off the floor for less than the fall criterion's air time still counts as
    // support, so a momentary lift does not make the polygon jump.
    std::uint8_t recent = 0;
    for (int f = 0; f < 2; ++f) {
      if (t - last_contact[f] <= o.fall.max_foot_air_time)
        recent |= f == 0 ? kLeftFootContact : kRightFootContact;
    }
    const SupportState sup = I.support.Measure(d, com, recent);
    for (int f = 0; f < 2; ++f) {
      if (sup.feet & (f == 0 ? kLeftFootContact : kRightFootContact)) last_contact[f] = t;
    }
    const double air = std::max(t - last_contact[0], t - last_contact[1]);
    // Fall criteria (RolloutOptions::fall), then the optional posture limit.
    const double tilt = std::acos(std::clamp(d->site_xmat[9 * I.frame_waist + 8], -1.0, 1.0));
    std::string fall;
    FallCause cause = FallCause::kNone;
    if (p_w.z() < o.fall.min_waist_height) {
      cause = FallCause::kHeight;
      fall = fmt::format("waist height {:.3f} m < {:.3f} m", p_w.z(), o.fall.min_waist_height);
    } else if (sup.com_outside > o.fall.max_com_outside) {
      cause = std::isinf(sup.com_outside) ? FallCause::kContact : FallCause::kSupport;
      fall = std::isinf(sup.com_outside)
                 ? std::string("no foot touches the floor")
                 : fmt::format("CoM {:.3f} m outside the support polygon (> {:.3f} m)",
                               sup.com_outside, o.fall.max_com_outside);
    } else if (o.fall.no_other_contact && sup.other_body >= 0) {
      cause = FallCause::kContact;
      fall = fmt::format("body {} touches the floor", mj_id2name(m, mjOBJ_BODY, sup.other_body));
    } else if (air > o.fall.max_foot_air_time) {
      cause = FallCause::kContact;
      const int f = t - last_contact[0] >= t - last_contact[1] ? 0 : 1;
      fall = fmt::format("{} foot off the floor for {:.3f} s (> {:.3f} s)",
                         f == 0 ? "left" : "right", air, o.fall.max_foot_air_time);
    } else if (o.fall.max_waist_tilt > 0.0 && tilt > o.fall.max_waist_tilt) {
      cause = FallCause::kPosture;
      fall = fmt::format("waist tilt {:.1f} deg > {:.1f} deg (posture limit)", tilt * 180 / M_PI,
                         o.fall.max_waist_tilt * 180 / M_PI);
    }
    if (!fall.empty()) {
      log->fall_cause = cause;
      return finish(Outcome::kFell, fmt::format("fell at t = {:.3f} s: {}", t, fall), k);
    }

    // Grasp (Eqs. 15-16): attach the box the first time both hands are in the region; from
    // then on the box is part of the task's CoM (payload_in_com).
    if (log->grasp_step < 0 && GraspViolation(o.grasp, p_l, p_r) < 0.0) {
      log->grasp_step = k;
      if (o.payload_enabled) {
        I.payload.Attach(d);
        if (o.payload_in_com) {
          I.load_mass = o.payload_mass;
          for (int i : I.com_tasks) {
            static_cast<control::ComTask&>(I.controller->task(i))
                .SetCarriedLoad(o.payload_mass, I.frame_lhand, I.frame_rhand);
          }
        }
      }
    }

    // 2. References of the channels at t_k.
    if (nc > 0) {
      const double z = std::clamp(t / o.duration, 0.0, 1.0);
      promp->Evaluate(z, w, I.y, I.dy);
      double b = 1.0, db = 0.0;
      if (o.blend_time > 0) Blend(t / o.blend_time, &b, &db);
      const double dz_dt = t < o.duration ? 1.0 / o.duration : 0.0;
      for (Eigen::Index c = 0; c < nc; ++c) {
        const Channel& ch = channels_[static_cast<std::size_t>(c)];
        const double offset = I.y0[c] - I.y_start[c];
        const double r = I.y[ch.trajectory] + (1.0 - b) * offset;
        const double dr =
            I.dy[ch.trajectory] * dz_dt - (o.blend_time > 0 ? db / o.blend_time : 0.0) * offset;
        I.controller->SetReference(I.handles[static_cast<std::size_t>(c)], r, dr);
        log->reference(k, c) = r;
        log->achieved(k, c) = I.ChannelValue(c, ch, I.data);
      }
    }

    // 3. The controller at its own configuration q_c.
    const control::StepResult& step = I.controller->Step(I.q_c);
    int status = 0;
    for (std::size_t l = 0; l < step.levels.size(); ++l) {
      if (step.levels[l].status != qp::QpStatus::kOptimal) status |= 1 << l;
    }
    if (!step.ok)
      return finish(
          Outcome::kQpFailed,
          fmt::format("QP failed at t = {:.3f} s: level {}: {}", t, step.failed_level, step.reason),
          k);
    I.dq = step.dq;

    // Record tick k (measured state at t_k; the torque row follows below).
    log->time[k] = t;
    log->qpos.row(k) = Eigen::Map<const Vec>(d->qpos, m->nq).transpose();
    log->qvel.row(k) = Eigen::Map<const Vec>(d->qvel, m->nv).transpose();
    I.JointsOf(I.q_c, &I.target_prev);
    log->q_target.row(k) = I.target_prev.transpose();
    robot::JointPositions(model, I.data, I.q_joint);
    log->q_joint.row(k) = I.q_joint.transpose();
    log->p_lhand.row(k) = p_l.transpose();
    log->p_rhand.row(k) = p_r.transpose();
    log->p_waist.row(k) = p_w.transpose();
    log->com.row(k) = I.TaskCom(I.data).transpose();
    if (model.payload_mocap() >= 0)
      log->p_box.row(k) = Vec3(d->mocap_pos + 3 * model.payload_mocap()).transpose();
    log->com_outside[k] = sup.com_outside;
    for (int i = 0; i < 4; ++i) log->overshoot(k, i) = sup.overshoot[static_cast<std::size_t>(i)];
    log->air_time[k] = air;
    log->waist_tilt[k] = tilt;
    log->contact[k] = sup.feet;
    log->payload[k] = I.payload.attached() ? 1 : 0;
    log->qp_status[k] = status;

    // 4. Physics over the control period: servo targets move linearly to the new q_c.
    I.q_next = I.q_c;
    mj_integratePos(m, I.q_next.data(), I.dq.data(), Tc);
    I.JointsOf(I.q_next, &I.target_next);
    I.tau_sum.setZero();
    I.tau_limit_sum.setZero();
    for (int j = 0; j < substeps_; ++j) {
      if (j > 0) mj_step1(m, d);
      I.target = I.target_prev + ((j + 1) * inv_n) * (I.target_next - I.target_prev);
      robot::SetServoTargets(model, &I.data, I.target);
      I.payload.Apply(d);
      mj_step2(m, d);
      if (unstable(&why))
        return finish(
            Outcome::kSimUnstable,
            fmt::format("simulation unstable at t = {:.3f} s: {}", t + j * model.timestep(), why),
            k);
      robot::JointTorques(model, I.data, I.tau);
      I.tau_sum += I.tau;
      robot::JointLimitTorques(model, I.data, I.tau_limit);
      I.tau_limit_sum += I.tau_limit;
    }
    log->tau.row(k) = (I.tau_sum * inv_n).transpose();
    log->tau_limit.row(k) = (I.tau_limit_sum * inv_n).transpose();
    I.q_c = I.q_next;
    log->steps = k + 1;
  }
  finish(Outcome::kCompleted, "", planned_steps_);
}

}  // namespace wbmo::sim
