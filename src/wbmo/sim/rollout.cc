#include "wbmo/sim/rollout.h"

#include <chrono>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::sim {
namespace {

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

// What mj_step reads of mjData besides the derived quantities it recomputes: the settle's
// input (key) and, of it, what settling changes (qpos, qvel, act, qacc_warmstart, time).
void PackInputs(const mjModel* m, const mjData* d, std::vector<mjtNum>* out) {
  out->clear();
  auto add = [out](const mjtNum* x, int n) { out->insert(out->end(), x, x + n); };
  add(d->qpos, m->nq);
  add(d->qvel, m->nv);
  add(d->act, m->na);
  add(d->qacc_warmstart, m->nv);
  add(&d->time, 1);
  add(d->ctrl, m->nu);
  add(d->mocap_pos, 3 * m->nmocap);
  add(d->mocap_quat, 4 * m->nmocap);
  add(d->xfrc_applied, 6 * m->nbody);
  add(d->qfrc_applied, m->nv);
}

void RestoreSettled(const mjModel* m, const std::vector<mjtNum>& in, mjData* d) {
  const mjtNum* x = in.data();
  auto take = [&x](mjtNum* to, int n) {
    mju_copy(to, x, n);
    x += n;
  };
  take(d->qpos, m->nq);
  take(d->qvel, m->nv);
  take(d->act, m->na);
  take(d->qacc_warmstart, m->nv);
  take(&d->time, 1);
}

}  // namespace

// ---- Impl -------------------------------------------------------------------------------------

struct Rollout::Impl {
  explicit Impl(const robot::RobotModel& model)
      : model(model), m(model.mj()), data(model), kin(model) {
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
  }

  // Joint part of a configuration (nq) into joint order.
  void JointsOf(const Vec& q, Vec* out) const {
    const auto& joints = model.joints();
    for (std::size_t i = 0; i < joints.size(); ++i)
      (*out)[static_cast<Eigen::Index>(i)] = q[joints[i].qpos_adr];
  }

  const robot::RobotModel& model;
  const mjModel* m;
  robot::RobotData data;  // the simulated robot
  robot::RobotData kin;   // kinematics of the controller's configuration q_c
  Vec q_c, q_next, dq;
  Vec target_prev, target_next, target, tau, tau_sum, q_joint, home_joints;
  Vec tau_limit, tau_limit_sum;
  int warnings[mjNWARNING] = {};
  const control::ControllerConfig* controller_config = nullptr;
  std::unique_ptr<control::Controller> controller;   // rebuilt for every Run
  std::chrono::steady_clock::time_point wall_start;  // of the current Run
  Stop stop;                                         // the observer's, fresh for every Run
  // Settle cache: the state settling started from (PackInputs) and the one it ended in. The
  // settle is deterministic, so when the next reset gives the same start, its end is reused.
  std::vector<mjtNum> settle_from, settle_to, start;
};

Rollout::Rollout(const robot::RobotModel& model, const control::ControllerConfig& controller,
                 const RolloutOptions& options)
    : options_(options), controller_config_(controller) {
  const double dt = model.timestep();
  const double ratio = options_.control_period / dt;
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-9 * ratio)
    throw Error(
        fmt::format("control period {} s is not a whole multiple of the model's timestep "
                    "{} s",
                    options_.control_period, dt));
  if (!(options_.duration > 0) || options_.hold_time < 0 || options_.settle_time < 0)
    throw Error("roll-out duration must be > 0 and settle and hold times >= 0");
  task_steps_ = static_cast<int>(std::lround(options_.duration / options_.control_period));
  planned_steps_ = static_cast<int>(
      std::lround((options_.duration + options_.hold_time) / options_.control_period));
  if (std::abs(controller.control_period - options_.control_period) > 1e-12)
    throw Error(fmt::format("the controller's period {} s differs from the roll-out's {} s",
                            controller.control_period, options_.control_period));
  impl_ = std::make_unique<Impl>(model);
  impl_->controller_config = &controller_config_;
  impl_->controller = std::make_unique<control::Controller>(model, controller_config_);
}

Rollout::~Rollout() = default;

const robot::RobotModel& Rollout::model() const { return impl_->model; }

control::Controller& Rollout::controller() { return *impl_->controller; }

void Rollout::Run(ReferenceSource* references, Observer* observer, RolloutLog* log) {
  impl_->wall_start = std::chrono::steady_clock::now();
  impl_->stop = Stop();
  if (profile_) profile_->Reset();
  // Log header and storage.
  StartLog(log);
  // Reset to home and settle; an instability while settling ends the roll-out.
  if (!ResetAndSettle(observer, log)) return;
  // A fresh controller at q_c(0), then the references' start.
  StartController(references);
  // The control ticks (rollout.h: 1. to 4.); an abort ends the roll-out.
  for (int k = 0; k < planned_steps_; ++k)
    if (!RunTick(k, references, observer, log)) return;
  Finish(Outcome::kCompleted, "", planned_steps_, log);
}

// Log header and storage (reused: no allocation when the shape repeats).
void Rollout::StartLog(RolloutLog* log) const {
  const robot::RobotModel& model = impl_->model;
  const auto& joints = model.joints();
  const auto nj = static_cast<Eigen::Index>(joints.size());
  log->control_period = options_.control_period;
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
  log->Allocate(static_cast<int>(nj));
}

// Reset: home posture, servo targets at home, no external force, the observer's props; then
// settle at home (servo targets = home joint angles). False (log finished) if unstable.
bool Rollout::ResetAndSettle(Observer* observer, RolloutLog* log) {
  Impl& I = *impl_;
  const mjModel* m = I.m;
  mjData* d = I.data.mj();
  robot::ResetToHome(I.model, &I.data);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  observer->Reset(d);
  mj_forward(m, d);
  for (int i = 0; i < mjNWARNING; ++i) I.warnings[i] = d->warning[i].number;

  // The same start as the last settle that succeeded: its end state (bit-identical to
  // settling again; the tick's mj_step1 recomputes everything derived).
  PackInputs(m, d, &I.start);
  if (!I.settle_to.empty() && I.start == I.settle_from) {
    RestoreSettled(m, I.settle_to, d);
    return true;
  }

  // Settle.
  const int settle_steps = static_cast<int>(std::lround(options_.settle_time / I.model.timestep()));
  std::string why;
  for (int i = 0; i < settle_steps; ++i) {
    mj_step(m, d);
    if (profile_) profile_->Count(m, d);
    if (DetectInstability(&why)) {
      I.settle_to.clear();
      Finish(Outcome::kSimUnstable, "during settling: " + why, 0, log);
      return false;
    }
  }
  I.settle_from.swap(I.start);
  PackInputs(m, d, &I.settle_to);
  return true;
}

// The controller's configuration: measured base pose, joints at the servo targets. A fresh
// controller: every task holds its value at q_c(0); then the references start.
void Rollout::StartController(ReferenceSource* references) {
  Impl& I = *impl_;
  const robot::RobotModel& model = I.model;
  const auto& joints = model.joints();
  const auto nj = static_cast<Eigen::Index>(joints.size());
  I.q_c = Eigen::Map<const Vec>(I.data.mj()->qpos, model.nq());
  for (Eigen::Index i = 0; i < nj; ++i)
    I.q_c[joints[static_cast<std::size_t>(i)].qpos_adr] = I.home_joints[i];
  robot::ForwardKinematics(model, &I.kin, I.q_c);
  I.controller = std::make_unique<control::Controller>(model, *I.controller_config);
  I.controller->HoldCurrent(I.q_c);
  references->Start(I.kin, I.controller.get());
}

// Control tick k (rollout.h: 1. to 4.). False (log finished) if the roll-out ends here.
bool Rollout::RunTick(int k, ReferenceSource* references, Observer* observer, RolloutLog* log) {
  Impl& I = *impl_;
  const double t = k * options_.control_period;
  // 1. Observe the state at t_k (positions, contacts).
  mj_step1(I.m, I.data.mj());
  if (!observer->Observe(k, t, &I.data, I.controller.get(), &I.stop)) {
    Finish(I.stop.outcome, std::move(I.stop.reason), k, log);
    return false;
  }

  // 2. References at t_k.
  references->Update(k, t, I.data, I.controller.get());

  // 3. The controller at its own configuration q_c.
  const control::StepResult& step = I.controller->Step(I.q_c);
  int status = 0;
  for (std::size_t l = 0; l < step.levels.size(); ++l) {
    if (step.levels[l].status != qp::QpStatus::kOptimal) status |= 1 << l;
  }
  if (!step.ok) {
    Finish(
        Outcome::kQpFailed,
        fmt::format("QP failed at t = {:.3f} s: level {}: {}", t, step.failed_level, step.reason),
        k, log);
    return false;
  }
  I.dq = step.dq;
  RecordTick(k, t, status, log);

  // 4. Physics over the control period.
  return StepPhysics(k, t, observer, log);
}

// Record tick k (measured state at t_k; the torque row follows in StepPhysics).
void Rollout::RecordTick(int k, double t, int status, RolloutLog* log) {
  Impl& I = *impl_;
  const mjModel* m = I.m;
  const mjData* d = I.data.mj();
  log->time[k] = t;
  log->qpos.row(k) = Eigen::Map<const Vec>(d->qpos, m->nq).transpose();
  log->qvel.row(k) = Eigen::Map<const Vec>(d->qvel, m->nv).transpose();
  I.JointsOf(I.q_c, &I.target_prev);
  log->q_target.row(k) = I.target_prev.transpose();
  robot::JointPositions(I.model, I.data, I.q_joint);
  log->q_joint.row(k) = I.q_joint.transpose();
  log->qp_status[k] = status;
}

// Physics over the control period of tick k: servo targets move linearly to the new q_c; the
// torque rows are the means over the substeps. False (log finished) if unstable.
bool Rollout::StepPhysics(int k, double t, Observer* observer, RolloutLog* log) {
  Impl& I = *impl_;
  const robot::RobotModel& model = I.model;
  const mjModel* m = I.m;
  mjData* d = I.data.mj();
  const double inv_n = 1.0 / substeps_;
  I.q_next = I.q_c;
  mj_integratePos(m, I.q_next.data(), I.dq.data(), options_.control_period);
  I.JointsOf(I.q_next, &I.target_next);
  I.tau_sum.setZero();
  I.tau_limit_sum.setZero();
  std::string why;
  for (int j = 0; j < substeps_; ++j) {
    if (j > 0) mj_step1(m, d);
    I.target = I.target_prev + ((j + 1) * inv_n) * (I.target_next - I.target_prev);
    robot::SetServoTargets(model, &I.data, I.target);
    observer->BeforeStep(d);
    mj_step2(m, d);
    if (profile_) profile_->Count(m, d);
    if (DetectInstability(&why)) {
      Finish(Outcome::kSimUnstable,
             fmt::format("simulation unstable at t = {:.3f} s: {}", t + j * model.timestep(), why),
             k, log);
      return false;
    }
    robot::JointTorques(model, I.data, I.tau);
    I.tau_sum += I.tau;
    robot::JointLimitTorques(model, I.data, I.tau_limit);
    I.tau_limit_sum += I.tau_limit;
  }
  log->tau.row(k) = (I.tau_sum * inv_n).transpose();
  log->tau_limit.row(k) = (I.tau_limit_sum * inv_n).transpose();
  I.q_c = I.q_next;
  log->steps = k + 1;
  return true;
}

// A new MuJoCo warning (MuJoCo may also have reset the state) or a runaway velocity; *why
// says which.
bool Rollout::DetectInstability(std::string* why) const {
  const Impl& I = *impl_;
  const mjModel* m = I.m;
  const mjData* d = I.data.mj();
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number != I.warnings[i]) {
      *why =
          fmt::format("MuJoCo warning: {} (at index {})", WarningName(i), d->warning[i].lastinfo);
      return true;
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i]) || std::abs(d->qvel[i]) > options_.max_joint_speed) {
      *why = fmt::format("velocity {} of dof {} beyond {} (diverged)", d->qvel[i], i,
                         options_.max_joint_speed);
      return true;
    }
  }
  return false;
}

// Ends the roll-out: outcome, reason, the complete ticks and the times.
void Rollout::Finish(Outcome outcome, std::string reason, int steps, RolloutLog* log) const {
  log->outcome = outcome;
  log->reason = std::move(reason);
  log->steps = steps;
  log->sim_seconds = steps * options_.control_period;
  log->wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->wall_start).count();
  if (profile_) profile_->TakeTimers(impl_->data.mj());
}

}  // namespace wbmo::sim
