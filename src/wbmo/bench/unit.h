// One unit of a campaign: one (set, algorithm, seed) run, its stable id, the list of units
// of a spec, and the run itself with its record (results.json entry, report.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/bench/problem_source.h"
#include "wbmo/bench/spec.h"
#include "wbmo/optim/optimizer.h"

namespace wbmo::bench {

struct Unit {
  int index = 0;  // position in MakeUnits' list (the same on every rank)
  std::string set;
  int set_index = 0;
  std::string algorithm;
  int algorithm_index = 0;
  std::uint64_t seed = 1;
  int budget = 0;

  // "r_all/ccmaes/seed-3": stable, also the relative path of the unit file (+ ".json").
  std::string Id() const;
};

// Every unit of the campaign, filtered by sets and algorithms (empty filter = all). Order:
// set, algorithm, seed (the table's order). Unknown names in a filter throw wbmo::Error.
std::vector<Unit> MakeUnits(const CampaignSpec& spec, const std::vector<std::string>& sets,
                            const std::vector<std::string>& only_sets = {},
                            const std::vector<std::string>& only_algorithms = {});

// Runs one unit on `problem` and returns its record (results.json entry, report.h) with the
// full history under "history". `on_evaluation` (may be empty) is called after every
// evaluation.
nlohmann::json RunUnit(const Unit& unit, const CampaignSpec& spec, const ProblemSource& source,
                       optim::Problem& problem, const std::string& config_hash,
                       const nlohmann::json& versions,
                       const std::function<void()>& on_evaluation = {});

}  // namespace wbmo::bench
