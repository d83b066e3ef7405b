// The paper's experiment (configs/lift_box.yaml) with one synthetic initial set whose hands
// reach the box region from a moderate squat (waist down 15 cm, hands to X = 0.24, Z = 0.16)
// and come back up: a known reachable lift for the task's tests.
#pragma once

#include <filesystem>
#include <memory>

#include "wbmo/task/lift_box.h"

namespace wbmo::task::fixtures {

inline const std::filesystem::path kConfig =
    std::filesystem::path(WBMO_SOURCE_DIR) / "configs/lift_box.yaml";

// The synthetic set's mean weights: waist_z, com_x, rhand_x, rhand_z (5 each).
inline Vec ReachableWeights() {
  Vec w(20);
  w << 0.617, 0.56, 0.46, 0.56, 0.617,         // waist_z
      -0.028, -0.028, -0.028, -0.028, -0.028,  // com_x
      0.10, 0.18, 0.24, 0.18, 0.10,            // rhand_x
      0.49, 0.32, 0.16, 0.34, 0.50;            // rhand_z
  return w;
}

// `payload`: false detects the grasp but applies no weight.
inline std::shared_ptr<const LiftBoxTask> SyntheticTask(bool payload = true) {
  LiftBoxConfig config = LoadLiftBoxConfig(kConfig);
  config.scene.payload_enabled = payload;
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::Load(config.robot));
  promp::ProMP p(promp::Basis(5), config.trajectories, ReachableWeights(),
                 1e-4 * Mat::Identity(20, 20), Vec::Constant(4, 1e-6), config.rollout.duration);
  std::vector<InitialSet> sets;
  sets.push_back({"synthetic", {}, {}, p});
  return std::make_shared<const LiftBoxTask>(std::move(config), std::move(model), std::move(sets));
}

// One shared instance (with the payload).
inline const std::shared_ptr<const LiftBoxTask>& Synthetic() {
  static const auto task = SyntheticTask();
  return task;
}

}  // namespace wbmo::task::fixtures
