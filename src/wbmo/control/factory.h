// Tasks and limits built from the config on a robot: where a config entry meets the concrete
// types (control/tasks/, control/limits/). A new kind of task or limit is a class, a key in
// control/config.h and a case here; the Controller only holds the lists.
#pragma once

#include <memory>
#include <vector>

#include "wbmo/control/config.h"
#include "wbmo/control/limits/limit.h"
#include "wbmo/control/task.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control {

// The task of `config` on `model`: frame roles, joints and joint groups resolved (group
// "all": every actuated joint), gain and max_error set. The config weight is the stack's
// (ControllerConfig), not the task's. Throws wbmo::Error naming the config key (config.where,
// config.joints_where) for an unknown frame, joint or group or a joint task without joints.
std::unique_ptr<Task> MakeTask(const robot::RobotModel& model, const TaskConfig& config);

// The limits of `config` on `model`, in the order the controller applies them: the joint
// limits (bounds, Eqs. 2-3; when position or velocity limits are on), then the CoM support
// (rows; when com_support is on).
std::vector<std::unique_ptr<Limit>> MakeLimits(const robot::RobotModel& model,
                                               const ControllerConfig& config);

}  // namespace wbmo::control
