// The campaign's spec: which algorithms, with which budgets, seeds and options, and which
// sets the figures show. Parsed from the campaign section of a config.
//
// The campaign section of a config (`optimization:` in configs/lift_box.yaml):
//   optimization:
//     feasibility_tolerance: 0          # optional, g_j <= tol is feasible (default 0)
//     convergence_set: r2               # optional, the set of Fig. 5 (default: first set)
//     trajectory_set: all               # optional, the set of Figs. 8-9 and the video
//     algorithms:
//       - {name: ags, label: AGS, budget: 2000}
//       - {name: cobyla, label: COBYLA, budget: 500}
//       - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 30, initial_step: 0.1}
// Per algorithm: name (optim::MakeOptimizer), label (table header, default the name), budget
// K in [1, kMaxBudget], runs in [1, kMaxRuns] (seeds first_seed .. first_seed + runs - 1;
// first_seed in [0, kMaxFirstSeed], default 1),
// initial_step (CMA-ES sigma_0 / NLopt initial step, relative to the bound range), xtol_rel,
// ftol_rel (NLopt stopping tolerances), sigma_tolerance (CMA-ES), early_stop (default true:
// the CMA-ES's infeasible offspring end once their verdict is certain; optim::Options).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"

namespace wbmo::bench {

// Upper bounds of the counts a campaign section may ask for (an error naming the key beyond
// them): the paper's largest budget is 2000 and its largest run count 30.
inline constexpr int kMaxBudget = 1000000;     // evaluations per run
inline constexpr int kMaxRuns = 10000;         // seeds per algorithm
inline constexpr int kMaxFirstSeed = 1 << 30;  // first seed
inline constexpr int kMaxJobs = 1024;          // worker threads per process (--jobs)

struct AlgorithmSpec {
  std::string name;   // optim::MakeOptimizer name
  std::string label;  // table and figure header
  int budget = 500;   // K, evaluations per run (x0 included)
  int runs = 1;       // seeds first_seed .. first_seed + runs - 1
  std::uint64_t first_seed = 1;
  std::optional<double> initial_step;
  std::optional<double> xtol_rel;
  std::optional<double> ftol_rel;
  std::optional<double> sigma_tolerance;
  bool early_stop = true;  // optim::Options::early_stop

  std::vector<std::uint64_t> Seeds() const;
};

struct CampaignSpec {
  std::vector<AlgorithmSpec> algorithms;
  double feasibility_tolerance = 0.0;
  std::string convergence_set;  // empty: the first set
  std::string trajectory_set;   // empty: "all" when present, else the first set
  ErrorContext convergence_where, trajectory_where;  // their config entries (errors)

  // The result-affecting part (algorithms with every option, feasibility tolerance) as JSON,
  // keys sorted: what the config hash covers besides the problem's fingerprint.
  nlohmann::json ResultDefiningJson() const;
  const AlgorithmSpec& Algorithm(const std::string& name) const;  // throws for an unknown one
};

// Parses the campaign section (header comment). Unknown keys, unknown algorithm names, budgets
// and runs outside their bounds and duplicate algorithms throw wbmo::Error naming the file,
// line and key.
CampaignSpec ParseCampaignSpec(const YamlMap& section);

// The set of Fig. 5 (spec.convergence_set, default the first set) and of Figs. 8-9 and the
// video (spec.trajectory_set, default "all" when there is one, else the first set); throws
// wbmo::Error for a configured set that does not exist.
std::string ConvergenceSet(const CampaignSpec& spec, const std::vector<std::string>& sets);
std::string TrajectorySet(const CampaignSpec& spec, const std::vector<std::string>& sets);

}  // namespace wbmo::bench
