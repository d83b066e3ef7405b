#include "wbmo/control/config.h"

#include <algorithm>

#include <fmt/format.h>

#include "wbmo/robot/robot_model.h"

namespace wbmo::control {
namespace {

std::string JoinRoles() {
  std::string out;
  for (const auto& r : robot::FrameRoles()) out += (out.empty() ? "" : ", ") + r;
  return out;
}

// axes list -> flags; `frame`: the six axes of a frame, else the three of the CoM.
std::array<bool, 6> ParseAxes(const YamlMap& y, bool frame) {
  std::array<bool, 6> axes{};
  const std::vector<std::string> list = y.GetList<std::string>("axes");
  if (list.empty()) y.Fail("axes", "expected at least one axis");
  static const char* kNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (const std::string& a : list) {
    bool found = false;
    if (a == "position" || a == "all" || (a == "orientation" && frame)) {
      const int lo = a == "orientation" ? 3 : 0;
      const int hi = a == "position" || !frame ? 3 : 6;
      for (int i = lo; i < hi; ++i) {
        if (axes[i]) y.Fail("axes", fmt::format("axis '{}' listed twice", kNames[i]));
        axes[i] = true;
      }
      continue;
    }
    for (int i = 0; i < (frame ? 6 : 3); ++i) {
      if (a == kNames[i]) {
        if (axes[i]) y.Fail("axes", fmt::format("axis '{}' listed twice", a));
        axes[i] = true;
        found = true;
      }
    }
    if (!found)
      y.Fail("axes", frame ? fmt::format("unknown axis '{}' (expected x, y, z, rx, ry, rz, "
                                         "position, orientation or all)",
                                         a)
                           : fmt::format("unknown axis '{}' (expected x, y, z or all)", a));
  }
  return axes;
}

// The regularization key: one value or one per level (their count is checked with the stack).
void LoadRegularization(const YamlMap& y, ControllerConfig* c) {
  if (!y.Has("regularization")) return;
  if (y.Node("regularization").IsSequence()) {
    c->regularization = y.GetList<double>("regularization");
    if (c->regularization.empty()) y.Fail("regularization", "expected at least one value");
  } else {
    c->regularization = {y.Get<double>("regularization")};
  }
  for (double e : c->regularization)
    if (e < 0.0) y.Fail("regularization", fmt::format("expected values >= 0, got {}", e));
}

// The type-specific keys of task entry `t`.
void LoadTaskType(const YamlMap& t, TaskConfig* tc) {
  const std::string type = t.Get<std::string>("type");
  if (type == "frame") {
    tc->type = TaskType::kFrame;
    tc->frame = t.Get<std::string>("frame");
    const auto& roles = robot::FrameRoles();
    if (std::find(roles.begin(), roles.end(), tc->frame) == roles.end())
      t.Fail("frame",
             fmt::format("unknown frame role '{}' (expected one of {})", tc->frame, JoinRoles()));
    tc->axes = ParseAxes(t, true);
  } else if (type == "com") {
    tc->type = TaskType::kCom;
    tc->axes = ParseAxes(t, false);
  } else if (type == "joints") {
    tc->type = TaskType::kJoints;
    const bool has_joints = t.Has("joints"), has_group = t.Has("group");
    if (has_joints == has_group) t.Fail("", "a joints task needs exactly one of joints, group");
    if (has_joints) {
      tc->joints = t.GetList<std::string>("joints");
      if (tc->joints.empty()) t.Fail("joints", "expected at least one joint");
      tc->joints_where = t.Where("joints");
    } else {
      tc->group = t.Get<std::string>("group");
      tc->joints_where = t.Where("group");
    }
  } else {
    t.Fail("type", fmt::format("unknown task type '{}' (expected frame, com or joints)", type));
  }
}

// Task entry `name` of the tasks map.
TaskConfig LoadTask(const YamlMap& tasks, const std::string& name) {
  const YamlMap t = tasks.Map(name);
  TaskConfig tc;
  tc.name = name;
  tc.where = t.Where();
  LoadTaskType(t, &tc);
  tc.gain = t.Get<double>("gain", tc.gain);
  if (tc.gain < 0.0) t.Fail("gain", "expected a gain >= 0 (1/s)");
  tc.max_error = t.Get<double>("max_error", tc.max_error);
  if (tc.max_error < 0.0) t.Fail("max_error", "expected a value >= 0 (0 = no saturation)");
  tc.weight = t.Get<double>("weight", tc.weight);
  if (!(tc.weight > 0.0)) t.Fail("weight", fmt::format("expected a weight > 0, got {}", tc.weight));
  t.Finish();
  return tc;
}

// The stack over the task `names`; every task must be used, and the regularization must give
// one value or one per level.
void LoadStack(const YamlMap& y, const YamlMap& tasks, const std::vector<std::string>& names,
               ControllerConfig* c) {
  c->stack_expression = y.Get<std::string>("stack");
  try {
    c->stack = ParseStack(c->stack_expression, names);
  } catch (const Error& e) {
    y.Fail("stack", e.what());
  }
  if (c->regularization.size() != 1 &&
      static_cast<int>(c->regularization.size()) != c->stack.num_levels())
    y.Fail("regularization", fmt::format("{} values for a stack of {} levels (give one value or "
                                         "one per level)",
                                         c->regularization.size(), c->stack.num_levels()));
  std::vector<bool> used(names.size(), false);
  for (const auto& level : c->stack.levels)
    for (const auto& term : level.terms) used[static_cast<std::size_t>(term.task)] = true;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!used[i])
      tasks.Fail(names[i], fmt::format("task '{}' is defined but not used in the stack", names[i]));
}

// The limits map.
void LoadLimits(const YamlMap& l, ControllerConfig* c) {
  if (l.Has("joint_position")) {
    const YamlMap p = l.Map("joint_position");
    c->joint_limits.position = p.Get<bool>("enabled", true);
    c->joint_limits.position_margin = p.Get<double>("margin", 0.0);
    if (c->joint_limits.position_margin < 0.0) p.Fail("margin", "expected a margin >= 0 rad");
    p.Finish();
  }
  if (l.Has("joint_velocity")) {
    const YamlMap v = l.Map("joint_velocity");
    c->joint_limits.velocity = v.Get<bool>("enabled", true);
    c->joint_limits.velocity_scale = v.Get<double>("scale", 1.0);
    if (!(c->joint_limits.velocity_scale > 0.0)) v.Fail("scale", "expected a scale > 0");
    v.Finish();
  }
  if (l.Has("com_support")) {
    const YamlMap s = l.Map("com_support");
    c->com_support = s.Get<bool>("enabled", false);
    c->support.margin = s.Get<double>("margin", c->support.margin);
    c->support.sole_length = s.Get<double>("sole_length", c->support.sole_length);
    c->support.sole_width = s.Get<double>("sole_width", c->support.sole_width);
    if (!(c->support.sole_length > 0.0)) s.Fail("sole_length", "expected a length > 0 m");
    if (!(c->support.sole_width > 0.0)) s.Fail("sole_width", "expected a width > 0 m");
    s.Finish();
  }
  l.Finish();
}

}  // namespace

ControllerConfig LoadControllerConfig(const YamlMap& y) {
  ControllerConfig c;
  c.where = y.Where();
  c.control_period = y.Get<double>("control_period", c.control_period);
  if (!(c.control_period > 0.0)) y.Fail("control_period", "expected a period > 0 s");
  LoadRegularization(y, &c);

  const YamlMap tasks = y.Map("tasks");
  const std::vector<std::string> names = tasks.Keys();
  if (names.empty()) y.Fail("tasks", "expected at least one task");
  for (const std::string& name : names) c.tasks.push_back(LoadTask(tasks, name));
  tasks.Finish();
  LoadStack(y, tasks, names, &c);

  if (y.Has("limits")) LoadLimits(y.Map("limits"), &c);
  if (y.Has("qp")) {
    const YamlMap q = y.Map("qp");
    c.qp_max_iterations = q.Get<int>("max_iterations", 0);
    if (c.qp_max_iterations < 0) q.Fail("max_iterations", "expected a count >= 0");
    q.Finish();
  }
  y.Finish();
  return c;
}

ControllerConfig LoadControllerConfigFile(const std::filesystem::path& file) {
  return LoadControllerConfig(YamlMap::LoadFile(file));
}

}  // namespace wbmo::control
