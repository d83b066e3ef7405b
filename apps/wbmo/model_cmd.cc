// `wbmo model info|stand <robot>`: what the robot description resolves to, and
// whether the robot can hold its home posture in simulation.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/robot/standing.h"

namespace wbmo::app {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct ModelOptions {
  std::string robot;
  bool json = false;
  double seconds = 10.0;
};

nlohmann::json InfoJson(const robot::RobotModel& model) {
  nlohmann::json j;
  j["name"] = model.name();
  j["model_file"] = model.model_file().string();
  j["mass"] = model.Mass();
  j["height"] = model.height();
  j["com_height"] = model.com_height();
  j["nq"] = model.nq();
  j["nv"] = model.nv();
  j["timestep"] = model.timestep();
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& jt : model.joints()) {
    joints.push_back({{"name", jt.name},
                      {"range", {jt.lower, jt.upper}},
                      {"velocity_limit", jt.velocity_limit},
                      {"torque_limit", jt.torque_limit},
                      {"kp", jt.kp},
                      {"kv", jt.kv},
                      {"groups", jt.groups}});
  }
  j["joints"] = joints;
  j["frames"] = model.frames();
  robot::RobotData data(model);
  nlohmann::json home = nlohmann::json::object();
  for (const auto& [role, site] : model.frames()) {
    const Vec3 p = robot::FramePose(model, data, model.FrameId(role)).translation();
    home[role] = {p.x(), p.y(), p.z()};
  }
  const Vec3 com = model.home_com();
  home["com"] = {com.x(), com.y(), com.z()};
  j["home_positions"] = home;
  nlohmann::json chains = nlohmann::json::object();
  for (const auto& [name, points] : model.chains())
    chains[name] = {{"points", points}, {"length", model.ChainLength(name)}};
  j["chains"] = chains;
  return j;
}

void PrintInfo(const robot::RobotModel& model) {
  std::cout << fmt::format("robot {} ({})\n", model.name(), model.model_file().string());
  std::cout << fmt::format("  mass {:.3f} kg, standing height {:.3f} m, CoM height {:.3f} m\n",
                           model.Mass(), model.height(), model.com_height());
  std::cout << fmt::format("  nq {}, nv {}, {} actuated joints, timestep {} s\n", model.nq(),
                           model.nv(), model.joints().size(), model.timestep());
  std::cout << fmt::format("  {:<18} {:>16} {:>10} {:>10}  {}\n", "joint", "range (deg)",
                           "vel rad/s", "torque Nm", "groups");
  for (const auto& jt : model.joints()) {
    std::string groups;
    for (const auto& g : jt.groups) groups += (groups.empty() ? "" : ",") + g;
    std::cout << fmt::format("  {:<18} {:>7.1f} {:>8.1f} {:>10.2f} {:>10.2f}  {}\n", jt.name,
                             jt.lower * kRadToDeg, jt.upper * kRadToDeg, jt.velocity_limit,
                             jt.torque_limit, groups);
  }
  std::cout << "  frames (position in world at home, m):\n";
  robot::RobotData data(model);
  for (const auto& [role, site] : model.frames()) {
    const Vec3 p = robot::FramePose(model, data, model.FrameId(role)).translation();
    std::cout << fmt::format("    {:<11} -> {:<12} ({:+.4f}, {:+.4f}, {:+.4f})\n", role, site,
                             p.x(), p.y(), p.z());
  }
  const Vec3 com = model.home_com();
  std::cout << fmt::format("    {:<11}    {:<12} ({:+.4f}, {:+.4f}, {:+.4f})\n", "CoM", "", com.x(),
                           com.y(), com.z());
  std::cout << "  chains:\n";
  for (const auto& [name, points] : model.chains()) {
    std::string list;
    for (const auto& p : points) list += (list.empty() ? "" : " -> ") + p;
    std::cout << fmt::format("    {:<6} {:.4f} m: {}\n", name, model.ChainLength(name), list);
  }
}

void RunInfo(const ModelOptions& o) {
  const auto model = robot::RobotModel::Load(o.robot);
  if (o.json) {
    PrintJson(InfoJson(model));
  } else {
    PrintInfo(model);
  }
}

void RunStand(const ModelOptions& o) {
  const auto model = robot::RobotModel::Load(o.robot);
  const robot::StandResult r = robot::SimulateStanding(model, o.seconds);
  if (o.json) {
    PrintJson({{"seconds", r.seconds},
               {"steps", r.steps},
               {"timestep", model.timestep()},
               {"base_drift", r.base_drift},
               {"base_drift_xy", r.base_drift_xy},
               {"min_base_height", r.min_base_height},
               {"home_base_height", model.home_qpos()[2]},
               {"max_tilt", r.max_tilt},
               {"touched_floor", r.touched_floor},
               {"standing", r.standing},
               {"reason", r.reason}});
  } else {
    std::cout << fmt::format(
        "stand {} for {:.3f} s ({} steps of {} s): base drift {:.2f} mm (floor plane {:.2f} mm), "
        "min base height {:.4f} m (home {:.4f} m), max tilt {:.2f} deg: {}\n",
        model.name(), r.seconds, r.steps, model.timestep(), 1e3 * r.base_drift,
        1e3 * r.base_drift_xy, r.min_base_height, model.home_qpos()[2], r.max_tilt * kRadToDeg,
        r.standing ? std::string("standing") : "FELL (" + r.reason + ")");
  }
}

void AddModelCommand(CLI::App& root) {
  auto* model = root.add_subcommand("model", "Inspect a robot (folder or robot.yaml)");
  model->require_subcommand(1);
  auto opts = std::make_shared<ModelOptions>();

  auto* info = model->add_subcommand(
      "info", "Mass, height, CoM height, joints with limits and groups, named frames");
  info->add_option("robot", opts->robot, "robot folder or its robot.yaml")->required();
  info->add_flag("--json", opts->json, "print one JSON object");
  info->callback([opts] { RunInfo(*opts); });

  auto* stand = model->add_subcommand(
      "stand", "Simulate holding the home posture; report base drift and whether it stood");
  stand->add_option("robot", opts->robot, "robot folder or its robot.yaml")->required();
  stand->add_option("--seconds", opts->seconds, "simulated time, s (at most 3600)")
      ->check(CLI::Range(1e-3, robot::kMaxStandSeconds))
      ->capture_default_str();
  stand->add_flag("--json", opts->json, "print one JSON object");
  stand->callback([opts] { RunStand(*opts); });
}

}  // namespace

WBMO_REGISTER_COMMAND(model, AddModelCommand);

}  // namespace wbmo::app
