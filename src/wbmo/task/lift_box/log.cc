#include "wbmo/task/lift_box/log.h"

#include <cmath>

#include <fmt/format.h>

namespace wbmo::task {

void LiftBoxLog::Allocate(int planned_steps, int n_channels) {
  const int n = planned_steps;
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
  fall_cause = FallCause::kNone;
  grasp_step = -1;
}

int LiftBoxLog::ChannelIndex(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Table LogTable(const LiftBoxLog& log) {
  const sim::RolloutLog& r = log.rollout;
  Table t;
  std::vector<std::pair<std::string, Vec>> cols;
  const int n = r.steps;
  auto add = [&](const std::string& name, const auto& column) {
    cols.emplace_back(name, Vec(column.head(n)));
  };
  add("t", r.time);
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
  add("qp_status", r.qp_status.cast<double>());
  for (std::size_t j = 0; j < r.joint_names.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    add("q:" + r.joint_names[j], r.q_joint.col(i));
    add("q_target:" + r.joint_names[j], r.q_target.col(i));
    add("tau:" + r.joint_names[j], r.tau.col(i));
    add("tau_limit:" + r.joint_names[j], r.tau_limit.col(i));
  }
  for (int i = 0; i < std::min(7, r.nq); ++i) add(fmt::format("base_{}", i), r.qpos.col(i));

  t.data.resize(n, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    t.columns.push_back(cols[c].first);
    t.data.col(static_cast<Eigen::Index>(c)) = cols[c].second;
  }
  // Non-finite values (an infinite support distance) cannot go into a CSV cell.
  t.data =
      t.data.unaryExpr([](double v) { return std::isfinite(v) ? v : (v > 0 ? 1e300 : -1e300); });
  t.SetMeta("outcome", sim::OutcomeName(r.outcome));
  t.SetMeta("reason", r.reason);
  t.SetMeta("grasp_step", std::to_string(log.grasp_step));
  t.SetMeta("control_period", fmt::format("{}", r.control_period));
  t.SetMeta("steps", std::to_string(r.steps));
  t.SetMeta("planned_steps", std::to_string(r.planned_steps));
  return t;
}

}  // namespace wbmo::task
