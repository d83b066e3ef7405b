// What a campaign optimizes (bench::RunCampaign): a source of one optim::Problem per initial
// set, with its start point, fingerprint and figures.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/bench/spec.h"
#include "wbmo/common/types.h"
#include "wbmo/optim/optimizer.h"

namespace wbmo::bench {

// What a campaign optimizes: one Problem per initial set (the set fixes the start point and,
// for the lift box, the trajectories that are not optimized). A worker thread calls
// MakeProblem(set) the first time it runs a unit of that set and keeps the instance (its own
// work memory) for the later units of that set; MakeProblem must be safe to call from several
// threads at once.
class ProblemSource {
 public:
  virtual ~ProblemSource() = default;
  virtual std::string name() const = 0;
  // Initial sets in table order.
  virtual std::vector<std::string> SetNames() const = 0;
  // x0 of a set (throws wbmo::Error for an unknown set).
  virtual Vec StartPoint(const std::string& set) const = 0;
  virtual std::unique_ptr<optim::Problem> MakeProblem(const std::string& set) const = 0;
  // Everything besides the campaign spec that determines the results (config content, model
  // and data files); hashed into the config hash.
  virtual std::string Fingerprint() const = 0;
  // Versions of the libraries behind the problem, e.g. {"mujoco": "2.2.2"}.
  virtual nlohmann::json Versions() const { return nlohmann::json::object(); }
  // After the report: data for the problem-specific figures (Figs. 8-9) and videos, from the
  // finished unit records (results.json "units"). Default: nothing.
  // `videos`: also render the roll-out videos (slow).
  virtual void WriteArtifacts(const nlohmann::json& units, const CampaignSpec& spec,
                              const std::filesystem::path& out, bool videos) const;
};

}  // namespace wbmo::bench
