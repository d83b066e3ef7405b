// Holding the home posture in simulation: the check behind `wbmo model stand`.
#pragma once

#include <string>

#include "wbmo/robot/robot_model.h"

namespace wbmo::robot {

struct StandResult {
  double seconds = 0.0;          // simulated time, s
  int steps = 0;                 // mj_step calls (seconds / timestep)
  double base_drift = 0.0;       // max_t |p_W_waist(t) - p_W_waist(0)|, m
  double base_drift_xy = 0.0;    // the same in the floor plane only, m
  double min_base_height = 0.0;  // min_t z of the waist, m
  double max_tilt = 0.0;         // max_t angle between the waist's z axis and world Z, rad
  bool touched_floor = false;    // a body other than the feet touched the floor
  bool standing = false;         // min base height > 0.8 x home, tilt < 0.5 rad, no fall contact,
                                 // no MuJoCo warning, finite state
  std::string reason;            // why not standing ("" when standing)
};

// Longest simulated time of one check, s (1 h).
inline constexpr double kMaxStandSeconds = 3600.0;

// Starts at home (RobotData's reset: soles on the floor, zero velocity), holds the
// servo targets at the home joint angles and runs mj_step for `seconds` in (0,
// kMaxStandSeconds] at the model's timestep. A MuJoCo warning during a step (mjData.warning,
// e.g. "Nan, Inf or huge value in QACC", after which MuJoCo resets the state) or a non-finite
// base position ends the check as not standing, with the warning as the reason. Throws
// wbmo::Error for `seconds` out of range or a timestep that gives no step.
StandResult SimulateStanding(const RobotModel& model, double seconds);
// The same on `physics`, a variant of model.mj() (same bodies and joints; other options,
// masses...), e.g. to check a model edited in memory.
StandResult SimulateStanding(const RobotModel& model, const mjModel& physics, double seconds);

}  // namespace wbmo::robot
