// Running an optimizer by name on any Problem and writing its outputs: the seam shared by
// `wbmo optimize` (known problems now, the lift-box roll-out later) and bench/.
//
//   RunSpec spec{.algorithm = "cobyla", .x0 = x0, .set = "r_all"};
//   spec.options.budget = 500; spec.options.seed = 1;
//   RunRecord run = RunOptimizer(problem, spec);
//   WriteRunFiles("out/", problem, spec, run);   // out/result.json, out/history.csv
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/optim/optimizer.h"

namespace wbmo::optim {

// "ccmaes", "bo", "cobyla", "ags", "isres", "orig_direct", "orig_direct_l".
std::vector<std::string> AlgorithmNames();

// "ccmaes" or "bo" (ours) or an NLopt algorithm (NloptOptimizer names, NLopt names accepted).
// Throws wbmo::Error listing the accepted names otherwise.
std::unique_ptr<Optimizer> MakeOptimizer(const std::string& name);

struct RunSpec {
  std::string algorithm;
  Options options;
  Vec x0;
  std::string set;  // label of the start point (an initial set such as "r_all"), may be empty
};

struct RunRecord {
  Result result;
  History history;
};

// Runs spec.algorithm on `problem` from spec.x0 (throws wbmo::Error only for an unknown
// algorithm name; everything else is in the Result).
RunRecord RunOptimizer(Problem& problem, const RunSpec& spec);

// Eq. 18, I = 1 - F*/F_initial, when it is defined: feasible start and feasible F* with
// F_initial != 0.
std::optional<double> ImprovementOf(const Result& r);

// The one JSON form of a run (a campaign unit's record, `wbmo optimize`'s result.json):
// problem, set, algorithm, seed, budget, F_initial (null unless the start is feasible),
// F_star (null unless a feasible point was found), I (Eq. 18, null when undefined),
// feasible_start, feasible_end, status, reason, evaluations, infeasible_evaluations,
// bound_rejections, best_weights and initial_weights (spec.x0) as variable name -> value,
// best_margins (constraint name -> g at best_x). Non-finite numbers are null.
nlohmann::json ResultJson(const Problem& problem, const RunSpec& spec, const RunRecord& run);

// Writes dir/result.json (ResultJson and the NLopt version) and dir/history.csv
// (History::ToTable with run metadata).
void WriteRunFiles(const std::filesystem::path& dir, const Problem& problem, const RunSpec& spec,
                   const RunRecord& run);

// A History from the f and feasibility of each evaluation, in order (e.g. a campaign unit's
// record, whose history keeps them): index, f, feasible, any_feasible and best_feasible_f as
// the optimizers record them; no x and no g. Throws wbmo::Error when the sizes differ.
History HistoryOf(const std::vector<double>& f, const std::vector<bool>& feasible);

// Over several runs (seeds) of one problem with known optimum f_opt.
struct RunsSummary {
  int runs = 0;
  int successes = 0;  // best feasible f within rel_tol of f_opt
  // Median over successful runs of the evaluations needed to get there (History index + 1).
  std::optional<double> median_evaluations;
  double median_final_f = 0.0;  // median F* over runs with a feasible point (0 if none)
  int feasible_runs = 0;
};
RunsSummary SummarizeRuns(const std::vector<RunRecord>& runs, double f_opt, double rel_tol);

// Median of values (mean of the two middle ones for an even count); values must be non-empty.
double Median(std::vector<double> values);

}  // namespace wbmo::optim
