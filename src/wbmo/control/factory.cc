#include "wbmo/control/factory.h"

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/control/limits/com_support.h"
#include "wbmo/control/limits/joint_limits.h"
#include "wbmo/control/tasks/com_task.h"
#include "wbmo/control/tasks/frame_task.h"
#include "wbmo/control/tasks/joint_task.h"

namespace wbmo::control {
namespace {

std::unique_ptr<Task> MakeFrameTask(const robot::RobotModel& model, const TaskConfig& tc) {
  int frame = -1;
  try {
    frame = model.FrameId(tc.frame);
  } catch (const Error& e) {
    throw Error(tc.where, fmt::format("frame '{}': {}", tc.frame, e.what()));
  }
  return std::make_unique<FrameTask>(tc.name, model, frame, tc.axes, tc.gain);
}

// The joints of a joint task: its group ("all": every joint) or its joint names.
std::vector<int> TaskJoints(const robot::RobotModel& model, const TaskConfig& tc) {
  std::vector<int> joints;
  if (!tc.group.empty()) {
    if (tc.group == "all") {
      for (std::size_t i = 0; i < model.joints().size(); ++i) joints.push_back(static_cast<int>(i));
    } else {
      try {
        joints = model.GroupJoints(tc.group);
      } catch (const Error& e) {
        throw Error(tc.joints_where, fmt::format("joint group '{}': {}", tc.group, e.what()));
      }
    }
  } else {
    for (const std::string& jn : tc.joints) {
      try {
        joints.push_back(model.JointIndex(jn));
      } catch (const Error& e) {
        throw Error(tc.joints_where, fmt::format("joint '{}': {}", jn, e.what()));
      }
    }
  }
  if (joints.empty()) throw Error(tc.joints_where, "the joint task selects no joint");
  return joints;
}

}  // namespace

std::unique_ptr<Task> MakeTask(const robot::RobotModel& model, const TaskConfig& config) {
  std::unique_ptr<Task> task;
  switch (config.type) {
    case TaskType::kFrame:
      task = MakeFrameTask(model, config);
      break;
    case TaskType::kCom:
      task = std::make_unique<ComTask>(
          config.name, model, std::array<bool, 3>{config.axes[0], config.axes[1], config.axes[2]},
          config.gain);
      break;
    case TaskType::kJoints:
      task =
          std::make_unique<JointTask>(config.name, model, TaskJoints(model, config), config.gain);
      break;
  }
  if (!task) throw Error(config.where, "unknown task type");
  task->set_max_error(config.max_error);
  return task;
}

std::vector<std::unique_ptr<Limit>> MakeLimits(const robot::RobotModel& model,
                                               const ControllerConfig& config) {
  std::vector<std::unique_ptr<Limit>> limits;
  if (config.joint_limits.position || config.joint_limits.velocity)
    limits.push_back(std::make_unique<JointLimits>(model, config.joint_limits));
  if (config.com_support)
    limits.push_back(std::make_unique<ComSupportLimit>(model, config.support));
  return limits;
}

}  // namespace wbmo::control
