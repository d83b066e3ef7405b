#include "wbmo/task/lift_box/payload.h"

#include <algorithm>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::task {

double GraspViolation(const GraspRegion& region, const Vec3& p_W_lhand, const Vec3& p_W_rhand) {
  const double left = std::max(region.x_min - p_W_lhand.x(), p_W_lhand.z() - region.z_max);
  const double right = std::max(region.x_min - p_W_rhand.x(), p_W_rhand.z() - region.z_max);
  return std::max(left, right);
}

void SetPointForce(const mjModel* m, mjData* d, int body, const Vec3& f_W, const Vec3& p_W) {
  (void)m;
  const Eigen::Map<const Vec3> xipos(d->xipos + 3 * body);
  const Vec3 torque = (p_W - xipos).cross(f_W);
  double* w = d->xfrc_applied + 6 * body;
  for (int i = 0; i < 3; ++i) {
    w[i] = f_W[i];
    w[3 + i] = torque[i];
  }
}

Payload::Payload(const robot::RobotModel& model, double mass, const std::string& box_body)
    : m_(model.mj()),
      mass_(mass),
      hand_site_{model.FrameId("left_hand"), model.FrameId("right_hand")} {
  for (int s = 0; s < 2; ++s) hand_body_[s] = m_->site_bodyid[hand_site_[s]];
  if (box_body.empty()) return;
  box_body_ = mj_name2id(m_, mjOBJ_BODY, box_body.c_str());
  if (box_body_ < 0)
    throw Error(fmt::format("the payload body '{}' is not in {}", box_body,
                            model.model_file().filename().string()));
  box_mocap_ = m_->body_mocapid[box_body_];
  if (box_mocap_ < 0)
    throw Error(fmt::format("the payload body '{}' of {} must be a mocap body (mocap=\"true\") so "
                            "that it moves without degrees of freedom",
                            box_body, model.model_file().filename().string()));
}

void Payload::Reset(mjData* d) {
  attached_ = false;
  box_offset_.setZero();
  for (int body : hand_body_) {
    for (int i = 0; i < 6; ++i) d->xfrc_applied[6 * body + i] = 0.0;
  }
  if (box_mocap_ >= 0) {
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * box_mocap_ + i] = m_->body_pos[3 * box_body_ + i];
    for (int i = 0; i < 4; ++i)
      d->mocap_quat[4 * box_mocap_ + i] = m_->body_quat[4 * box_body_ + i];
  }
}

Vec3 Payload::HandsMidpoint(const mjData* d) const {
  const Eigen::Map<const Vec3> l(d->site_xpos + 3 * hand_site_[0]);
  const Eigen::Map<const Vec3> r(d->site_xpos + 3 * hand_site_[1]);
  return 0.5 * (l + r);
}

void Payload::Attach(mjData* d) {
  attached_ = true;
  if (box_mocap_ >= 0) {
    const Eigen::Map<const Vec3> box(d->mocap_pos + 3 * box_mocap_);
    box_offset_ = box - HandsMidpoint(d);
  }
}

void Payload::Apply(mjData* d) {
  if (!attached_) return;
  // Half the box's weight on each hand: 0.5 m g, g = the model's gravity vector.
  const Vec3 f_W = 0.5 * mass_ * Eigen::Map<const Vec3>(m_->opt.gravity);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Map<const Vec3> p(d->site_xpos + 3 * hand_site_[s]);
    SetPointForce(m_, d, hand_body_[s], f_W, p);
  }
  if (box_mocap_ >= 0) {
    // The box slides from where it was at the grasp into the hands (offset time constant
    // ~0.1 s of physics steps at 1 ms), then its centre stays between the palms.
    box_offset_ *= 0.99;
    const Vec3 box = HandsMidpoint(d) + box_offset_;
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * box_mocap_ + i] = box[i];
  }
}

}  // namespace wbmo::task
