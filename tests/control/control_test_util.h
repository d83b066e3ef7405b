// Shared helpers of the control tests: the iCub model, the shipped S1 config, seeded random
// configurations, a controller in a kinematic closed loop.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "robot/test_robot.h"
#include "wbmo/common/rng.h"
#include "wbmo/control/controller.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control::testing {

using robot::testing::ErrorOf;

// models/icub, loaded once per test binary.
inline const robot::RobotModel& IcubModel() { return robot::testing::Icub(); }

// configs/controller_s1.yaml (the paper's stack S1 on the iCub), loaded once.
inline const ControllerConfig& S1Config() {
  static const ControllerConfig config =
      LoadControllerConfigFile(std::string(WBMO_SOURCE_DIR) + "/configs/controller_s1.yaml");
  return config;
}

// `c` with another stack expression and one regularization per level: the config's, the last
// one repeated.
inline ControllerConfig WithStack(ControllerConfig c, const std::string& expr) {
  std::vector<std::string> names;
  for (const auto& t : c.tasks) names.push_back(t.name);
  c.stack_expression = expr;
  c.stack = ParseStack(expr, names);
  std::vector<double> eps(static_cast<std::size_t>(c.stack.num_levels()), c.regularization.back());
  for (std::size_t k = 0; k < eps.size() && k < c.regularization.size(); ++k)
    eps[k] = c.regularization[k];
  c.regularization = eps;
  return c;
}

// Home with every joint moved uniformly within `fraction` of its range around home (clamped),
// and the base rotated by a random small rotation and shifted.
inline Vec RandomConfiguration(const robot::RobotModel& model, Rng& rng, double fraction) {
  Vec q = model.home_qpos();
  for (const robot::Joint& j : model.joints()) {
    const double range = j.upper - j.lower;
    double v = q[j.qpos_adr] + fraction * range * rng.Uniform(-0.5, 0.5);
    q[j.qpos_adr] = std::clamp(v, j.lower, j.upper);
  }
  Vec dq = Vec::Zero(model.nv());
  for (int i = 0; i < 6; ++i) dq[i] = rng.Uniform(-0.2, 0.2);
  mj_integratePos(model.mj(), q.data(), dq.data(), 1.0);
  return q;
}

// Position in World of a frame role at the controller's last kinematics (m).
inline Vec3 SitePos(const Controller& ctl, const std::string& role) {
  return robot::FramePose(ctl.model(), ctl.data(), ctl.model().FrameId(role)).translation();
}

// A controller on the iCub model driving the configuration q kinematically (q <- q + T dq),
// from home with every reference held there.
struct ClosedLoop {
  explicit ClosedLoop(const ControllerConfig& config)
      : ctl(IcubModel(), config), q(IcubModel().home_qpos()) {
    ctl.HoldCurrent(q);
  }
  // One control step at q, then q integrated over one control period with its dq.
  const StepResult& Advance() {
    const StepResult& r = ctl.Step(q);
    mj_integratePos(ctl.model().mj(), q.data(), r.dq.data(), ctl.control_period());
    return r;
  }

  Controller ctl;
  Vec q;
};

}  // namespace wbmo::control::testing
