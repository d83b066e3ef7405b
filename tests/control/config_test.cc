#include "wbmo/control/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/control_test_util.h"
#include "wbmo/control/controller.h"

namespace wbmo::control {
namespace {

using testing::ErrorOf;
using ::testing::HasSubstr;

std::string LoadError(const std::string& yaml) {
  return ErrorOf([&] { LoadControllerConfig(YamlMap::LoadString(yaml, "ctl.yaml")); });
}

const char* kMinimal =
    "tasks:\n"
    "  LeftFoot: {type: frame, frame: left_foot, axes: [all]}\n"
    "  Head: {type: joints, group: neck}\n"
    "  CoM: {type: com, axes: [x, y], weight: 2, gain: 5}\n"
    "stack: \"(LeftFoot + Head) / CoM\"\n";

TEST(ControllerConfig, LoadsTheShippedS1File) {
  const ControllerConfig& c = testing::S1Config();  // LoadControllerConfigFile of the file
  ASSERT_EQ(c.tasks.size(), 7u);
  EXPECT_EQ(c.stack.num_levels(), 2);
  EXPECT_EQ(c.stack.levels[0].terms.size(), 4u);
  EXPECT_EQ(c.stack.levels[1].terms.size(), 3u);
  EXPECT_DOUBLE_EQ(c.control_period, 0.005);
  EXPECT_TRUE(c.joint_limits.position);
  EXPECT_FALSE(c.com_support);
}

TEST(ControllerConfig, ParsesTasksAxesAndDefaults) {
  const ControllerConfig c = LoadControllerConfig(YamlMap::LoadString(kMinimal, "ctl.yaml"));
  ASSERT_EQ(c.tasks.size(), 3u);
  EXPECT_EQ(c.tasks[0].type, TaskType::kFrame);
  for (bool a : c.tasks[0].axes) EXPECT_TRUE(a);
  EXPECT_EQ(c.tasks[1].group, "neck");
  EXPECT_EQ(c.tasks[2].type, TaskType::kCom);
  EXPECT_TRUE(c.tasks[2].axes[0] && c.tasks[2].axes[1] && !c.tasks[2].axes[2]);
  EXPECT_DOUBLE_EQ(c.tasks[2].weight, 2.0);
  EXPECT_DOUBLE_EQ(c.tasks[2].gain, 5.0);
  EXPECT_DOUBLE_EQ(c.tasks[0].gain, 10.0);
  EXPECT_EQ(c.regularization, std::vector<double>{1e-8});
  EXPECT_DOUBLE_EQ(c.tasks[0].max_error, 0.0);
  const ControllerConfig per_level = LoadControllerConfig(
      YamlMap::LoadString(std::string(kMinimal) + "regularization: [1.0e-8, 1.0e-3]\n", "c.yaml"));
  EXPECT_EQ(per_level.regularization, (std::vector<double>{1e-8, 1e-3}));
}

TEST(ControllerConfig, BadConfigsGiveClearErrors) {
  const std::string tasks =
      "tasks:\n"
      "  A: {type: frame, frame: left_foot, axes: [x]}\n"
      "  B: {type: com, axes: [x]}\n";
  EXPECT_THAT(LoadError(tasks + "stack: \"A / C\"\n"),
              HasSubstr("ctl.yaml:4: stack: stack \"A / C\": position 5: unknown task 'C'"));
  EXPECT_THAT(LoadError(tasks + "stack: \"\"\n"),
              HasSubstr("stack: stack \"\": position 1: empty"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A / -1*B\"\n"), HasSubstr("negative weights"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A\"\n"),
              HasSubstr("tasks.B: task 'B' is defined but not used in the stack"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: frame, frame: left_fot, axes: [x]}\nstack: A\n"),
              HasSubstr("ctl.yaml:2: tasks.A.frame: unknown frame role 'left_fot' (expected one of "
                        "left_foot"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x], weight: -1}\nstack: A\n"),
              HasSubstr("tasks.A.weight: expected a weight > 0, got -1"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x], weight: 0}\nstack: A\n"),
              HasSubstr("tasks.A.weight: expected a weight > 0"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: blob}\nstack: A\n"),
              HasSubstr("tasks.A.type: unknown task type 'blob'"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x, rx]}\nstack: A\n"),
              HasSubstr("tasks.A.axes: unknown axis 'rx'"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x, x]}\nstack: A\n"),
              HasSubstr("axis 'x' listed twice"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: []}\nstack: A\n"),
              HasSubstr("expected at least one axis"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x], typo: 1}\nstack: A\n"),
              HasSubstr("tasks.A.typo: unknown key"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: joints}\nstack: A\n"),
              HasSubstr("tasks.A: a joints task needs exactly one of joints, group"));
  EXPECT_THAT(LoadError("tasks: {}\nstack: A\n"), HasSubstr("tasks: expected at least one task"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A/B\"\ncontrol_period: 0\n"),
              HasSubstr("control_period: expected a period > 0 s"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A/B\"\nlimits: {joint_velocity: {scale: -1}}\n"),
              HasSubstr("limits.joint_velocity.scale: expected a scale > 0"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A/B\"\nlimts: {}\n"), HasSubstr("limts: unknown key"));
  EXPECT_THAT(LoadError(tasks), HasSubstr("stack: required key is missing"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A/B\"\nregularization: [1, 2, 3]\n"),
              HasSubstr("regularization: 3 values for a stack of 2 levels"));
  EXPECT_THAT(LoadError(tasks + "stack: \"A/B\"\nregularization: -1\n"),
              HasSubstr("regularization: expected values >= 0"));
  EXPECT_THAT(LoadError("tasks:\n  A: {type: com, axes: [x], max_error: -1}\nstack: A\n"),
              HasSubstr("tasks.A.max_error: expected a value >= 0"));
}

TEST(ControllerConfig, UnknownJointsAndGroupsAreReportedWhenBinding) {
  const robot::RobotModel& model = testing::IcubModel();
  auto bind = [&](const std::string& yaml) {
    return ErrorOf([&] {
      Controller ctl(model, LoadControllerConfig(YamlMap::LoadString(yaml, "ctl.yaml")));
    });
  };
  EXPECT_THAT(bind("tasks:\n  H: {type: joints, joints: [neck_pitch, nek_roll]}\nstack: H\n"),
              HasSubstr("ctl.yaml:2: tasks.H.joints: joint 'nek_roll'"));
  EXPECT_THAT(bind("tasks:\n  H: {type: joints, group: necks}\nstack: H\n"),
              HasSubstr("ctl.yaml:2: tasks.H.group: joint group 'necks'"));
  EXPECT_THAT(bind("tasks:\n  H: {type: joints, group: all}\nstack: H\n"), HasSubstr("no error"));
  EXPECT_THAT(bind("tasks:\n  H: {type: joints, group: all, gain: 300}\nstack: H\n"),
              HasSubstr("ctl.yaml:2: tasks.H: gain 300 1/s times the control period 0.005 s"));
}

}  // namespace
}  // namespace wbmo::control
