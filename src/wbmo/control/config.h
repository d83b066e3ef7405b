// The controller's configuration: task definitions, the stack (Eq. 4), the limits (Eqs. 2-3
// and the optional CoM support) and the QP settings, read from YAML. Building tasks and limits
// from it on a robot is control/factory.h's; control/controller.h runs them.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"
#include "wbmo/control/limits/com_support.h"
#include "wbmo/control/limits/joint_limits.h"
#include "wbmo/control/stack.h"

namespace wbmo::control {

enum class TaskType { kFrame, kCom, kJoints };

// One task definition of the config.
struct TaskConfig {
  std::string name;
  TaskType type = TaskType::kFrame;
  std::string frame;                // kFrame: a role of robot::FrameRoles()
  std::array<bool, 6> axes{};       // kFrame: x y z rx ry rz; kCom: x y z (first three)
  std::vector<std::string> joints;  // kJoints: joint names, or empty with `group`
  std::string group;                // kJoints: a joint group of robot.yaml, or "all"
  double gain = 10.0;               // 1/s
  double weight = 1.0;              // > 0, multiplies the weight written in the stack
  double max_error = 0.0;           // >= 0, error saturation (m or rad, Task::max_error), 0 off
  ErrorContext where;               // the task's config entry (for errors against the model)
  ErrorContext joints_where;        // its joints / group key
};

struct ControllerConfig {
  std::vector<TaskConfig> tasks;
  std::string stack_expression;  // e.g. the paper's S1 (Eq. 4)
  Stack stack;                   // parsed, indices into `tasks`
  JointLimitOptions joint_limits;
  bool com_support = false;
  ComSupportOptions support;
  double control_period = 0.005;                // s
  std::vector<double> regularization = {1e-8};  // eps per level, or one value for all
  int qp_max_iterations = 0;                    // 0 = the QP solver's default
  ErrorContext where;                           // the config section
};

// The controller section of a config (configs/controller_s1.yaml, or the `controller:` entry
// of configs/lift_box.yaml):
//   control_period: 0.005          # s, > 0
//   regularization: 1.0e-8         # >= 0; or a list, one per stack level
//   tasks:                         # name -> definition; names are used in `stack`
//     LeftFoot: {type: frame, frame: left_foot, axes: [x, y, z, rx, ry, rz], gain: 10}
//     Head:     {type: joints, group: neck}          # or joints: [neck_pitch, ...]; group: all
//     CoM:      {type: com, axes: [x, y], weight: 1}
//   stack: "(LeftFoot + Head) / (CoM)"
//   limits:                        # optional, defaults shown
//     joint_position: {enabled: true, margin: 0.0}      # rad
//     joint_velocity: {enabled: true, scale: 1.0}
//     com_support: {enabled: false, margin: 0.01, sole_length: 0.16, sole_width: 0.07}
//   qp: {max_iterations: 0}        # optional
// axes: any of x, y, z, rx, ry, rz (com: x, y, z), or the shorthands position, orientation,
// all. max_error >= 0 (m or rad; default 0 = no saturation, see control/task.h). gain >= 0
// (default 10) with gain * control_period <= 1 (checked when the Controller is
// built: the error then shrinks by (1 - gain T) per step; gain = 1/T is deadbeat), weight > 0
// (default 1). Unknown keys, task types, frame roles,
// task names in the stack, defined-but-unused tasks, non-positive weights and an empty stack
// are errors naming the file, line and key. Joint and group names are checked against the
// robot when the Controller is built.
ControllerConfig LoadControllerConfig(const YamlMap& section);
// A file whose top level is the section above.
ControllerConfig LoadControllerConfigFile(const std::filesystem::path& file);

}  // namespace wbmo::control
