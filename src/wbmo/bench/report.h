// The campaign report: results.json, and Table II of the paper as table.md and table.csv.
//
// A unit record (one results.json "units" entry, also the body of out/units/<id>.json, which
// adds "history"):
//   id, problem, set, algorithm, label, seed, budget,
//   F_initial   f(x0), null when the start is infeasible (or was not evaluated)
//   F_star      best feasible f (x0 included), null when no feasible point was found
//   I           Eq. 18, 1 - F_star / F_initial (optim::RelativeImprovement), null when either
//               is null (a fraction; the tables show percent)
//   feasible_start, feasible_end, status (optim::StatusName), reason,
//   evaluations, infeasible_evaluations (unsafe roll-outs), bound_rejections, wall_seconds,
//   best_weights, initial_weights (variable name -> value), best_margins (constraint name ->
//   g_j at the best point), versions, config_hash.
//   history (unit files only): variables, constraints, f[k], feasible[k] (0/1), g[k][j], x[k][i]
//   per evaluation k; non-finite values are null.
//
// Table II layout, one row per set (in the source's order): initial F, then per algorithm F*,
// I and the number of infeasible (unsafe) evaluations. An algorithm with several runs (seeds)
// shows the median and the IQR (first - third quartile, linear interpolation) over its runs.
// Markers as in the paper: `/` where the start is infeasible (no F_initial, no I), `//` where
// the algorithm cannot start (status infeasible_start); "none" where a run ended without any
// feasible point; an empty cell where no unit of that column has finished yet.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/bench/spec.h"
#include "wbmo/bench/unit.h"

namespace wbmo::bench {

// Quantile p in [0, 1] of non-empty values, linear interpolation between order statistics
// (the "type 7" definition, as numpy's default); p = 0.5 is the median of optim::Median.
double Quantile(std::vector<double> values, double p);

struct Spread {
  double median = 0.0, q1 = 0.0, q3 = 0.0;
  int n = 0;
};
Spread SpreadOf(const std::vector<double>& values);  // n = 0 for no values

// One (set, algorithm) cell group of Table II.
struct AlgorithmCell {
  int runs = 0;          // finished units
  int expected = 0;      // units of the campaign
  int cannot_start = 0;  // status infeasible_start
  int feasible = 0;      // runs with a feasible F*
  Spread f_star;         // over feasible runs
  Spread improvement;    // I in percent, over runs where it is defined
  Spread unsafe;         // infeasible evaluations, over all runs
  long long unsafe_total = 0;
};

struct SetRow {
  std::string set;
  bool started = false;  // some unit of this set has finished
  bool start_feasible = false;
  std::optional<double> f_initial;
  bool f_initial_consistent = true;  // every unit saw the same F_initial (determinism check)
  std::vector<AlgorithmCell> cells;  // spec.algorithms order
};

// Table II from the finished records (any order) of a campaign whose units are `units`.
std::vector<SetRow> Summarize(const CampaignSpec& spec, const std::vector<std::string>& sets,
                              const std::vector<Unit>& units,
                              const std::vector<nlohmann::json>& records);

// table.md: a title block (`meta` lines), the table, a legend.
std::string TableMarkdown(const CampaignSpec& spec, const std::vector<SetRow>& rows,
                          const std::vector<std::string>& meta);
// table.csv: set, F_initial, start_feasible, then per algorithm <name>_runs,
// <name>_feasible_runs, <name>_cannot_start, <name>_F_star, <name>_F_star_q1,
// <name>_F_star_q3, <name>_I_pct, <name>_I_pct_q1, <name>_I_pct_q3, <name>_unsafe,
// <name>_unsafe_q1, <name>_unsafe_q3, <name>_unsafe_total (medians/quartiles over runs; a single
// run has q1 = q3 = the value). Markers as in table.md.
std::string TableCsv(const CampaignSpec& spec, const std::vector<SetRow>& rows);

// The record without "history" (results.json entry).
nlohmann::json WithoutHistory(const nlohmann::json& record);

// Writes out/results.json ({"campaign": manifest + counts, "units": records in unit order,
// without histories}), out/table.md and out/table.csv.
void WriteReport(const std::filesystem::path& out, const CampaignSpec& spec,
                 const std::vector<std::string>& sets, const std::vector<Unit>& units,
                 const std::vector<nlohmann::json>& records, const nlohmann::json& manifest);

}  // namespace wbmo::bench
