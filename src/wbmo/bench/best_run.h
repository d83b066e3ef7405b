// The best finished run of one set in a campaign folder (`wbmo export --from DIR --best`).
//
// A run is feasible when its record (report.h) has feasible_end true and a finite F_star; the
// best run of a set is its feasible run with the lowest F_star over every algorithm and seed
// (on a tie the smallest id, so that both sources below give the same run).
//
// The records: the unit files out/units/<set>/**.json, the campaign's own state (they include
// units finished after the last results.json), each checked as the campaign checks it
// (ParseUnitRecord; a file that fails is reported on stderr and left out, as the campaign would
// rerun it); when the folder has no units/ folder, the "units" of out/results.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wbmo::bench {

struct BestRun {
  std::string id;  // e.g. "r1/cobyla/seed-1"
  std::string algorithm;
  std::uint64_t seed = 0;
  double f_star = 0.0;
  nlohmann::json best_weights;  // variable name -> value (common/json.h ReadNamedValues)
  std::string file;             // the record's file: its unit file or results.json
  int runs = 0;                 // records of the set
  int feasible_runs = 0;        // of which feasible
};

// Index of the best feasible record of `set` among `records` (records of other sets are
// ignored); nullopt when none is feasible.
std::optional<std::size_t> BestFeasibleRecord(const std::vector<nlohmann::json>& records,
                                              const std::string& set);

// The best run of `set` in the campaign folder `campaign`. Throws wbmo::Error naming the folder
// or file when there is no campaign there (neither units/ nor results.json), when a record of
// results.json lacks a key (naming it), when the set has no run (listing the sets that have),
// and when no run of the set is feasible (with how many ended infeasible).
BestRun FindBestRun(const std::filesystem::path& campaign, const std::string& set);

}  // namespace wbmo::bench
