// Shared helpers of the robot tests.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "error_of.h"
#include "wbmo/common/error.h"
#include "wbmo/common/rng.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::robot::testing {

inline std::string IcubDir() { return std::string(WBMO_SOURCE_DIR) + "/models/icub"; }
inline std::string DataDir() { return std::string(WBMO_SOURCE_DIR) + "/tests/data/robot"; }

// The shipped model, loaded once per test binary.
inline const RobotModel& Icub() {
  static const RobotModel model = RobotModel::Load(IcubDir());
  return model;
}

using wbmo::ErrorOf;

// A random configuration: joints uniform in their ranges, base position near home,
// base orientation a uniformly random unit quaternion.
inline Eigen::VectorXd RandomConfiguration(const RobotModel& model, Rng* rng) {
  Eigen::VectorXd q = model.home_qpos();
  for (int i = 0; i < 3; ++i) q[i] += rng->Uniform(-0.5, 0.5);
  Eigen::Vector4d quat(rng->Normal(), rng->Normal(), rng->Normal(), rng->Normal());
  q.segment<4>(3) = quat.normalized();
  for (const Joint& j : model.joints()) q[j.qpos_adr] = rng->Uniform(j.lower, j.upper);
  return q;
}

}  // namespace wbmo::robot::testing
