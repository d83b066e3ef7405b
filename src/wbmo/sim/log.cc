#include "wbmo/sim/log.h"

#include <cmath>

#include <fmt/format.h>

namespace wbmo::sim {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kFell:
      return "fell";
    case Outcome::kQpFailed:
      return "qp_failed";
    case Outcome::kSimUnstable:
      return "sim_unstable";
  }
  return "unknown";
}

void RolloutLog::Allocate(int n_joints, int n_channels) {
  const int n = planned_steps;
  time.setZero(n);
  qpos.setZero(n, nq);
  qvel.setZero(n, nv);
  q_joint.setZero(n, n_joints);
  q_target.setZero(n, n_joints);
  tau.setZero(n, n_joints);
  tau_limit.setZero(n, n_joints);
  reference.setZero(n, n_channels);
  achieved.setZero(n, n_channels);
  p_lhand.setZero(n, 3);
  p_rhand.setZero(n, 3);
  p_waist.setZero(n, 3);
  com.setZero(n, 3);
  p_box.setZero(n, 3);
  com_outside.setZero(n);
  overshoot.setZero(n, 4);
  air_time.setZero(n);
  waist_tilt.setZero(n);
  contact.setZero(n);
  payload.setZero(n);
  qp_status.setZero(n);
  steps = 0;
  outcome = Outcome::kCompleted;
  fall_cause = FallCause::kNone;
  reason.clear();
  grasp_step = -1;
  sim_seconds = 0.0;
  wall_seconds = 0.0;
}

int RolloutLog::ChannelIndex(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Table LogTable(const RolloutLog& log) {
  Table t;
  std::vector<std::pair<std::string, Vec>> cols;
  const int n = log.steps;
  auto add = [&](const std::string& name, const auto& column) {
    cols.emplace_back(name, Vec(column.head(n)));
  };
  add("t", log.time);
  for (std::size_t c = 0; c < log.channels.size(); ++c) {
    const auto i = static_cast<Eigen::Index>(c);
    add("ref:" + log.channels[c], log.reference.col(i));
    add(log.channels[c], log.achieved.col(i));
  }
  const char* axes[3] = {"x", "y", "z"};
  const std::pair<const char*, const MatRM*> points[] = {{"lhand", &log.p_lhand},
                                                         {"rhand", &log.p_rhand},
                                                         {"waist", &log.p_waist},
                                                         {"com", &log.com},
                                                         {"box", &log.p_box}};
  for (const auto& [name, m] : points) {
    for (int a = 0; a < 3; ++a) add(fmt::format("{}_{}", name, axes[a]), m->col(a));
  }
  add("com_outside", log.com_outside);
  const char* sides[4] = {"front", "back", "left", "right"};
  for (int i = 0; i < 4; ++i) add(fmt::format("overshoot_{}", sides[i]), log.overshoot.col(i));
  add("air_time", log.air_time);
  add("waist_tilt", log.waist_tilt);
  add("contact", log.contact.cast<double>());
  add("payload", log.payload.cast<double>());
  add("qp_status", log.qp_status.cast<double>());
  for (std::size_t j = 0; j < log.joint_names.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    add("q:" + log.joint_names[j], log.q_joint.col(i));
    add("q_target:" + log.joint_names[j], log.q_target.col(i));
    add("tau:" + log.joint_names[j], log.tau.col(i));
    add("tau_limit:" + log.joint_names[j], log.tau_limit.col(i));
  }
  for (int i = 0; i < std::min(7, log.nq); ++i) add(fmt::format("base_{}", i), log.qpos.col(i));

  t.data.resize(n, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    t.columns.push_back(cols[c].first);
    t.data.col(static_cast<Eigen::Index>(c)) = cols[c].second;
  }
  // Non-finite values (an infinite support distance) cannot go into a CSV cell.
  t.data =
      t.data.unaryExpr([](double v) { return std::isfinite(v) ? v : (v > 0 ? 1e300 : -1e300); });
  t.SetMeta("outcome", OutcomeName(log.outcome));
  t.SetMeta("reason", log.reason);
  t.SetMeta("grasp_step", std::to_string(log.grasp_step));
  t.SetMeta("control_period", fmt::format("{}", log.control_period));
  t.SetMeta("steps", std::to_string(log.steps));
  t.SetMeta("planned_steps", std::to_string(log.planned_steps));
  return t;
}

}  // namespace wbmo::sim
