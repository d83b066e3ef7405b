#include "wbmo/task/lift_box/initial_sets.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "wbmo/retarget/manifest.h"

namespace wbmo::task {
namespace {

// The ProMP stage's view of a retargeted demonstration: the phase and the named trajectories
// (columns such as waist_z, rhand_x), the duration.
promp::Demonstration ToPrompDemo(const retarget::Demonstration& demo,
                                 const std::vector<std::string>& names) {
  promp::Demonstration d;
  d.id = demo.id;
  d.phase = demo.phase;
  d.values.resize(demo.samples(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i)
    d.values.col(static_cast<Eigen::Index>(i)) = demo.Column(names[i]);
  d.duration = demo.duration;
  return d;
}

promp::ProMP FitSet(const LiftBoxConfig& config, const std::vector<promp::Demonstration>& demos) {
  promp::ProMP p = promp::ProMP::Fit(config.trajectories, demos, config.promp);
  p.set_duration(config.rollout.duration);
  return p;
}

}  // namespace

std::vector<retarget::Demonstration> LoadDemonstrations(const LiftBoxConfig& config,
                                                        const retarget::Manifest& manifest,
                                                        const robot::RobotModel& model) {
  const retarget::RobotTargets targets = retarget::RobotTargetsOf(model);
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
