#include "wbmo/task/lift_box/cost.h"

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::task {

Vec JointWeights(const LiftBoxConfig& config, const robot::RobotModel& model) {
  const auto& joints = model.joints();
  Vec v = Vec::Constant(static_cast<Eigen::Index>(joints.size()), config.default_weight);
  std::vector<std::string> set_by(joints.size());
  for (const auto& [group, weight] : config.group_weights) {
    std::vector<int> members;
    try {
      members = model.GroupJoints(group);
    } catch (const Error& e) {
      Fail(config.Where("cost.weights"), "{}: {}", group, e.what());
    }
    for (int i : members) {
      const auto ui = static_cast<std::size_t>(i);
      if (!set_by[ui].empty() && v[i] != weight)
        Fail(config.Where("cost.weights"),
             "joint {} is in groups {} (v = {}) and {} (v = {}): its weight is ambiguous",
             joints[ui].name, set_by[ui], v[i], group, weight);
      v[i] = weight;
      set_by[ui] = group;
    }
  }
  return v;
}

double EffortCost(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                  bool count_limit_torques) {
  const Eigen::Index nj = log.tau_max.size();
  if (v.size() != nj || log.tau.cols() != nj || log.steps > log.tau.rows() || nj == 0 ||
      (count_limit_torques && (log.tau_limit.cols() != nj || log.tau_limit.rows() < log.steps)))
    throw Error(fmt::format("EffortCost: sizes disagree (v {}, tau_max {}, tau {} x {})", v.size(),
                            nj, log.tau.rows(), log.tau.cols()));
  const Eigen::ArrayXd scale = v.array() / log.tau_max.array();
  double f = 0.0;
  for (int k = 0; k < log.steps; ++k) {
    Eigen::ArrayXd tau = log.tau.row(k).transpose().array();
    if (count_limit_torques) tau += log.tau_limit.row(k).transpose().array();
    f += (tau * scale).square().sum() / static_cast<double>(nj);
  }
  const int missing = std::max(0, log.planned_steps - log.steps);
  f += missing * v.squaredNorm() / static_cast<double>(nj);
  return f;
}

}  // namespace wbmo::task
