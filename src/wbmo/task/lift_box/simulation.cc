#include "wbmo/task/lift_box/simulation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/control/tasks/com_task.h"
#include "wbmo/retarget/body_points.h"
#include "wbmo/task/lift_box/margins.h"

namespace wbmo::task {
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

int FrameOf(const robot::RobotModel& model, const char* point) {
  return model.FrameId(retarget::FindBodyPoint(point).robot_frame);
}

}  // namespace

std::string Channel::Name() const {
  return fmt::format("{}.{}", task, kAxisNames[std::clamp(axis, 0, 2)]);
}

// ---- BodyPointMeter ---------------------------------------------------------------------------

BodyPointMeter::BodyPointMeter(const robot::RobotModel& model)
    : model_(model),
      waist_(FrameOf(model, "waist")),
      lhand_(FrameOf(model, "lhand")),
      rhand_(FrameOf(model, "rhand")) {}

Vec3 BodyPointMeter::Com(const robot::RobotData& d) const {
  if (load_mass_ <= 0.0) return robot::CenterOfMass(model_, d);
  const double* x = d.mj()->site_xpos;
  const Vec3 mid = 0.5 * (Vec3(x + 3 * lhand_) + Vec3(x + 3 * rhand_));
  return robot::CenterOfMassWithLoad(model_, d, load_mass_, mid);
}

// ---- LiftBoxReferences ------------------------------------------------------------------------

LiftBoxReferences::LiftBoxReferences(const robot::RobotModel& model,
                                     const control::ControllerConfig& config,
                                     control::Controller& controller,
                                     std::vector<Channel> channels, double duration,
                                     double blend_time, const BodyPointMeter* meter)
    : channels_(std::move(channels)), duration_(duration), blend_time_(blend_time), meter_(meter) {
  if (!(duration_ > 0) || blend_time_ < 0)
    throw Error("roll-out duration must be > 0 and the blend time >= 0");
  for (const Channel& ch : channels_) {
    if (ch.axis < 0 || ch.axis > 2) throw Error(fmt::format("channel {}: bad axis", ch.Name()));
    const auto it = std::find_if(config.tasks.begin(), config.tasks.end(),
                                 [&](const control::TaskConfig& t) { return t.name == ch.task; });
    if (it == config.tasks.end() ||
        (it->type != control::TaskType::kFrame && it->type != control::TaskType::kCom))
      throw Error(fmt::format("channel {}: task {} has no Cartesian position reference", ch.Name(),
                              ch.task));
    handles_.push_back(controller.Reference(ch.task, std::string(1, kAxisNames[ch.axis])));
    channel_site_.push_back(it->type == control::TaskType::kCom ? -1 : model.FrameId(it->frame));
  }
  const auto nc = static_cast<Eigen::Index>(channels_.size());
  y0_.resize(nc);
  y_start_.resize(nc);
}

void LiftBoxReferences::Prepare(const promp::ProMP* promp, const Eigen::Ref<const Vec>& w,
                                LiftBoxLog* log) {
  if (!channels_.empty()) {
    if (!promp) throw Error("LiftBoxReferences: channels need a ProMP");
    if (w.size() != promp->num_weights())
      throw Error(fmt::format("LiftBoxReferences: {} weights for a ProMP of {}", w.size(),
                              promp->num_weights()));
    for (const Channel& ch : channels_) {
      if (ch.trajectory < 0 || ch.trajectory >= promp->num_trajectories())
        throw Error(
            fmt::format("channel {}: trajectory {} not in the ProMP", ch.Name(), ch.trajectory));
    }
    if (y_.size() != promp->num_trajectories()) {
      y_.resize(promp->num_trajectories());
      dy_.resize(promp->num_trajectories());
    }
  }
  promp_ = promp;
  w_ = w;
  log_ = log;
  if (log->channels.size() != channels_.size()) {
    log->channels.clear();
    for (const Channel& ch : channels_) log->channels.push_back(ch.Name());
  }
}

double LiftBoxReferences::ChannelValue(std::size_t c, const robot::RobotData& d) const {
  const int site = channel_site_[c];
  if (site < 0) return meter_->Com(d)[channels_[c].axis];
  return d.mj()->site_xpos[3 * site + channels_[c].axis];
}

void LiftBoxReferences::Start(const robot::RobotData& start, control::Controller* controller) {
  (void)controller;
  const auto nc = static_cast<Eigen::Index>(channels_.size());
  for (Eigen::Index c = 0; c < nc; ++c) y0_[c] = ChannelValue(static_cast<std::size_t>(c), start);
  if (nc == 0) return;
  promp_->Evaluate(0.0, w_, y_, dy_);
  for (Eigen::Index c = 0; c < nc; ++c)
    y_start_[c] = y_[channels_[static_cast<std::size_t>(c)].trajectory];
}

void LiftBoxReferences::Update(int k, double t, const robot::RobotData& measured,
                               control::Controller* controller) {
  const auto nc = static_cast<Eigen::Index>(channels_.size());
  if (nc == 0) return;
  const double z = std::clamp(t / duration_, 0.0, 1.0);
  promp_->Evaluate(z, w_, y_, dy_);
  double b = 1.0, db = 0.0;
  if (blend_time_ > 0) Blend(t / blend_time_, &b, &db);
  const double dz_dt = t < duration_ ? 1.0 / duration_ : 0.0;
  for (Eigen::Index c = 0; c < nc; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const Channel& ch = channels_[uc];
    const double offset = y0_[c] - y_start_[c];
    const double r = y_[ch.trajectory] + (1.0 - b) * offset;
    const double dr =
        dy_[ch.trajectory] * dz_dt - (blend_time_ > 0 ? db / blend_time_ : 0.0) * offset;
    controller->SetReference(handles_[uc], r, dr);
    log_->reference(k, c) = r;
    log_->achieved(k, c) = ChannelValue(uc, measured);
  }
}

// ---- LiftBoxObserver --------------------------------------------------------------------------

LiftBoxObserver::LiftBoxObserver(const robot::RobotModel& model,
                                 const control::Controller& controller,
                                 const SceneOptions& options, BodyPointMeter* meter)
    : m_(model.mj()),
      options_(options),
      meter_(meter),
      payload_(model, options.payload_mass, options.payload_body),
      support_(model) {
  for (int i = 0; i < controller.num_tasks(); ++i) {
    if (dynamic_cast<const control::ComTask*>(&controller.task(i))) com_tasks_.push_back(i);
  }
}

void LiftBoxObserver::Reset(mjData* d) {
  payload_.Reset(d);
  meter_->set_load(0.0);
  last_contact_[0] = last_contact_[1] = 0.0;
  violated_at_ = -1.0;
}

bool LiftBoxObserver::Observe(int k, double t, robot::RobotData* measured,
                              control::Controller* controller, sim::Stop* stop) {
  if (violated_at_ >= 0.0) {
    stop->outcome = sim::Outcome::kStopped;
    stop->reason = fmt::format(
        "stopped at t = {:.3f} s: infeasible for good (a standing margin > 0 at t = {:.3f} s)", t,
        violated_at_);
    return false;
  }
  const mjData* d = measured->mj();
  const SceneOptions& o = options_;
  const Vec3 p_l = meter_->LeftHand(*measured);
  const Vec3 p_r = meter_->RightHand(*measured);
  const Vec3 p_w = meter_->Waist(*measured);
  const Vec3 com = meter_->Com(*measured);
  // A foot off the floor for less than the fall criterion's air time still counts as
  // support, so a momentary lift does not make the polygon jump.
  std::uint8_t recent = 0;
  for (int f = 0; f < 2; ++f) {
    if (t - last_contact_[f] <= o.fall.max_foot_air_time)
      recent |= f == 0 ? sim::kLeftFootContact : sim::kRightFootContact;
  }
  const sim::SupportState sup = support_.Measure(d, com, recent);
  for (int f = 0; f < 2; ++f) {
    if (sup.feet & (f == 0 ? sim::kLeftFootContact : sim::kRightFootContact)) last_contact_[f] = t;
  }
  const double air = std::max(t - last_contact_[0], t - last_contact_[1]);
  // Fall criteria (FallCriteria), then the optional posture limit.
  const double tilt =
      std::acos(std::clamp(d->site_xmat[9 * meter_->waist_site() + 8], -1.0, 1.0));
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
    fall = fmt::format("body {} touches the floor", mj_id2name(m_, mjOBJ_BODY, sup.other_body));
  } else if (air > o.fall.max_foot_air_time) {
    cause = FallCause::kContact;
    const int f = t - last_contact_[0] >= t - last_contact_[1] ? 0 : 1;
    fall = fmt::format("{} foot off the floor for {:.3f} s (> {:.3f} s)",
                       f == 0 ? "left" : "right", air, o.fall.max_foot_air_time);
  } else if (o.fall.max_waist_tilt > 0.0 && tilt > o.fall.max_waist_tilt) {
    cause = FallCause::kPosture;
    fall = fmt::format("waist tilt {:.1f} deg > {:.1f} deg (posture limit)", tilt * 180 / M_PI,
                       o.fall.max_waist_tilt * 180 / M_PI);
  }
  if (!fall.empty()) {
    log_->fall_cause = cause;
    stop->outcome = sim::Outcome::kFell;
    stop->reason = fmt::format("fell at t = {:.3f} s: {}", t, fall);
    return false;
  }

  // Grasp (Eqs. 15-16): attach the box the first time both hands are in the region; from
  // then on the box is part of the task's CoM (payload_in_com).
  if (log_->grasp_step < 0 && GraspViolation(o.grasp, p_l, p_r) < 0.0) {
    log_->grasp_step = k;
    if (o.payload_enabled) {
      payload_.Attach(measured->mj());
      if (o.payload_in_com) {
        meter_->set_load(o.payload_mass);
        for (int i : com_tasks_) {
          static_cast<control::ComTask&>(controller->task(i))
              .SetCarriedLoad(o.payload_mass, meter_->lhand_site(), meter_->rhand_site());
        }
      }
    }
  }

  // Record tick k (the rows count once the roll-out has completed the tick).
  log_->p_lhand.row(k) = p_l.transpose();
  log_->p_rhand.row(k) = p_r.transpose();
  log_->p_waist.row(k) = p_w.transpose();
  log_->com.row(k) = meter_->Com(*measured).transpose();
  if (payload_.box_mocap() >= 0)
    log_->p_box.row(k) = Vec3(d->mocap_pos + 3 * payload_.box_mocap()).transpose();
  log_->com_outside[k] = sup.com_outside;
  for (int i = 0; i < 4; ++i) log_->overshoot(k, i) = sup.overshoot[static_cast<std::size_t>(i)];
  log_->air_time[k] = air;
  log_->waist_tilt[k] = tilt;
  log_->contact[k] = sup.feet;
  log_->payload[k] = payload_.attached() ? 1 : 0;
  if (verdict_only_ && StandingViolatedAt(*log_, k, *verdict_only_)) violated_at_ = t;
  return true;
}

sim::VideoScene VideoSceneOf(const LiftBoxLog& log, const robot::RobotModel& model,
                             const SceneOptions& options) {
  sim::VideoScene scene;
  scene.prop_mocap = Payload(model, options.payload_mass, options.payload_body).box_mocap();
  scene.prop_path = &log.p_box;
  scene.caption = [&log](int k) { return log.payload[k] ? std::string("box grasped") : std::string(); };
  return scene;
}

}  // namespace wbmo::task
