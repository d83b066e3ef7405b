// The initial sets of the benchmark (paper Table I), built from the demonstration manifest.
//
//   single demonstration (id r1, s3, ...): the ridge fit of that one demonstration (a ProMP
//     fitted to one demo: its mean weights are the demo's ridge weights, Section III-C);
//   combined set (config `sets.combined`, e.g. r_all: [straight]): the ProMP of every
//     demonstration whose manifest group is listed.
// Order (Table I): for each combined set in config order, the single demonstrations of its
// groups not listed yet (manifest order), then the combined set: r1 r2 ... r_all s1 ... s5
// s_all all.
#pragma once

#include <string>
#include <vector>

#include "wbmo/promp/promp.h"
#include "wbmo/retarget/demonstration.h"
#include "wbmo/retarget/manifest.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/task/lift_box/config.h"

namespace wbmo::task {

struct InitialSet {
  std::string name;                 // r1, r_all, ...
  std::vector<std::string> demos;   // ids of the demonstrations it is fitted to
  std::vector<std::string> groups;  // manifest groups (combined sets), empty for a single demo
  promp::ProMP promp;               // over config.trajectories, duration = config duration
};

// Retargets every demonstration of the manifest (config.manifest, loaded) to the robot with
// the config's retargeting options. Throws wbmo::Error naming the manifest entry on failure.
std::vector<retarget::Demonstration> LoadDemonstrations(const LiftBoxConfig& config,
                                                        const retarget::Manifest& manifest,
                                                        const robot::RobotModel& model);

// Table I from retargeted demonstrations (each with id and group). Throws wbmo::Error when
// a combined set's group has no demonstration or a trajectory column is missing.
std::vector<InitialSet> BuildInitialSets(const LiftBoxConfig& config,
                                         const std::vector<retarget::Demonstration>& demos);

}  // namespace wbmo::task
