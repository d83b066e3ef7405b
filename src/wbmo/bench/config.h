// Loading a campaign from one config file: the problem (a ProblemSource) and the campaign
// section (CampaignSpec).
//
//   configs/lift_box.yaml   the lift-box task (task::LoadLiftBoxConfig) with its
//                           `optimization:` section -> LiftBoxSource (lift_box_problem.h)
//   a file with `problem:`  an optim test problem as stand-in (test_problem_source.h) with its
//                           `optimization:` section; only these two top-level keys
#pragma once

#include <filesystem>
#include <memory>

#include "wbmo/bench/problem_source.h"

namespace wbmo::bench {

struct LoadedCampaign {
  std::unique_ptr<ProblemSource> source;
  CampaignSpec spec;
};

// Throws wbmo::Error naming the file, line and key for a bad config or a missing
// `optimization` section.
LoadedCampaign LoadCampaign(const std::filesystem::path& config);

// The lift-box source of a task config, the file read once (defined in lift_box_problem.cc).
// With `spec`, the config's campaign section is parsed into it and must be present.
std::unique_ptr<ProblemSource> LoadLiftBoxSource(const std::filesystem::path& config,
                                                 CampaignSpec* spec);

}  // namespace wbmo::bench
