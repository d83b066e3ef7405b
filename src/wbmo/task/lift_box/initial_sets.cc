#include "wbmo/task/lift_box/initial_sets.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "wbmo/promp/promp_io.h"
#include "wbmo/retarget/body_points.h"
#include "wbmo/retarget/manifest.h"
#include "wbmo/robot/robot_data.h"

namespace wbmo::task {
namespace {

promp::Demonstration ToPrompDemo(const retarget::Demonstration& demo,
                                 const std::vector<std::string>& names) {
  Table table = retarget::ToTable(demo);
  if (table.source.empty()) table.source = "demonstration " + demo.id;
  promp::Demonstration d = promp::ToDemonstration(table, names);
  d.id = demo.id;
  d.duration = demo.duration;
  return d;
}

promp::ProMP FitSet(const LiftBoxConfig& config, const std::vector<promp::Demonstration>& demos) {
  promp::ProMP p = promp::ProMP::Fit(config.trajectories, demos, config.promp);
  p.set_duration(config.rollout.duration);
  return p;
}

}  // namespace

retarget::RobotTargets RobotTargetsOf(const robot::RobotModel& model) {
  retarget::RobotTargets t;
  t.name = model.name();
  for (const auto& [chain, points] : model.chains())
    t.chain_length[chain] = model.ChainLength(chain);
  robot::RobotData data(model);
  robot::ForwardKinematics(model, &data, model.home_qpos());
  for (const retarget::BodyPoint& p : retarget::BodyPoints()) {
    if (!p.retargeted) continue;
    t.home_position[p.name] =
        p.robot_frame ? robot::FramePose(model, data, model.FrameId(p.robot_frame)).translation()
                      : robot::CenterOfMass(model, data);
  }
  return t;
}

std::vector<retarget::Demonstration> LoadDemonstrations(const LiftBoxConfig& config,
                                                        const robot::RobotModel& model) {
  const retarget::Manifest manifest = retarget::LoadManifest(config.manifest);
  const retarget::RobotTargets targets = RobotTargetsOf(model);
  std::vector<retarget::Demonstration> demos;
  for (const auto& entry : manifest.entries)
    demos.push_back(retarget::MakeDemonstration(entry, targets, config.retargeting));
  return demos;
}

std::vector<InitialSet> BuildInitialSets(const LiftBoxConfig& config,
                                         const std::vector<retarget::Demonstration>& demos) {
  std::vector<promp::Demonstration> converted;
  for (const auto& d : demos) converted.push_back(ToPrompDemo(d, config.trajectories));

  std::vector<InitialSet> sets;
  std::set<std::string> listed;
  for (const auto& [name, groups] : config.combined_sets) {
    std::vector<promp::Demonstration> members;
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < demos.size(); ++i) {
      if (std::find(groups.begin(), groups.end(), demos[i].group) == groups.end()) continue;
      members.push_back(converted[i]);
      ids.push_back(demos[i].id);
      if (!config.single_demo_sets || !listed.insert(demos[i].id).second) continue;
      for (const auto& other : config.combined_sets) {
        if (other.first == demos[i].id)
          Fail(config.Where("sets.combined"),
               "set name '{}' is both a combined set and a demonstration id", demos[i].id);
      }
      sets.push_back({demos[i].id, {demos[i].id}, {}, FitSet(config, {converted[i]})});
    }
    if (members.empty())
      Fail(config.Where("sets.combined"), "set '{}': no demonstration of group(s) {}", name,
           fmt::join(groups, ", "));
    sets.push_back({name, ids, groups, FitSet(config, members)});
  }
  return sets;
}

}  // namespace wbmo::task
