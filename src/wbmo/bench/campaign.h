// The benchmark campaign of the paper (Section IV-B/C, Table II): every initial set x every
// configured algorithm x every seed of that algorithm. One (set, algorithm, seed) run is one
// unit of work; units are independent and deterministic, so they can run in any order, on any
// thread or MPI rank, and a campaign can be resumed unit by unit.
//
//   auto source = MakeTestProblemSource(...);        // or MakeLiftBoxSource(config)
//   CampaignSpec spec = ParseCampaignSpec(yaml.Map("optimization"));
//   CampaignOptions options{.out = "results/", .jobs = 2};
//   CampaignOutcome outcome = RunCampaign(*source, spec, options);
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
// ftol_rel (NLopt stopping tolerances), sigma_tolerance (CMA-ES).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/common/error.h"
#include "wbmo/common/types.h"
#include "wbmo/common/yaml.h"
#include "wbmo/optim/optimizer.h"

namespace wbmo::bench {

// ---- Spec -----------------------------------------------------------------------------------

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

// ---- Problem source -------------------------------------------------------------------------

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

// ---- Units ----------------------------------------------------------------------------------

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

// The set of Fig. 5 (spec.convergence_set, default the first set) and of Figs. 8-9 and the
// video (spec.trajectory_set, default "all" when there is one, else the first set); throws
// wbmo::Error for a configured set that does not exist.
std::string ConvergenceSet(const CampaignSpec& spec, const std::vector<std::string>& sets);
std::string TrajectorySet(const CampaignSpec& spec, const std::vector<std::string>& sets);

// FNV-1a 64-bit hash of `text`, 16 hex digits.
std::string Fnv1a64Hex(std::string_view text);

// FNV-1a 64 of the source fingerprint, spec.ResultDefiningJson() and the build (`build`,
// default BuildInfo(): wbmo's git version, MuJoCo's and NLopt's versions, build type; see
// build_info.h), 16 hex digits. A campaign folder resumes only with the same build.
std::string ConfigHash(const ProblemSource& source, const CampaignSpec& spec);
std::string ConfigHash(const ProblemSource& source, const CampaignSpec& spec,
                       const nlohmann::json& build);

// Memory a campaign needs at its peak, bytes, estimated before anything is allocated: every
// unit's record kept for the report (without history), and per worker thread (plus one record
// in the outbox) the history of its longest run as JSON and text (`variables` + `constraints`
// + 2 numbers per evaluation).
struct MemoryEstimate {
  double bytes = 0.0;
  long long units = 0;
  std::string key;  // the key that dominates: "optimization.algorithms[i].runs" or ".budget"
};
MemoryEstimate EstimateCampaignMemory(const CampaignSpec& spec, int sets, int variables,
                                      int constraints, int jobs);
// Throws wbmo::Error naming the dominant key when `estimate` exceeds `limit_bytes`.
void CheckCampaignMemory(const MemoryEstimate& estimate, double limit_bytes);
// Half of this machine's physical memory, bytes (the default limit of RunCampaign).
double CampaignMemoryLimit();

// Runs one unit on `problem` and returns its record (results.json entry, report.h) with the
// full history under "history". `on_evaluation` (may be empty) is called after every
// evaluation.
nlohmann::json RunUnit(const Unit& unit, const CampaignSpec& spec, const ProblemSource& source,
                       optim::Problem& problem, const std::string& config_hash,
                       const nlohmann::json& versions,
                       const std::function<void()>& on_evaluation = {});

// ---- The campaign ---------------------------------------------------------------------------

struct CampaignOptions {
  std::filesystem::path out;  // results folder
  int jobs = 0;               // worker threads per process; 0 = all cores (shared by the
                              // ranks on one host under MPI)
  std::vector<std::string> only_sets;
  std::vector<std::string> only_algorithms;
  std::string config_file;          // recorded in results.json
  nlohmann::json versions;          // e.g. {"wbmo": "0.1.0"}, merged with the library versions
  int progress = -1;                // -1 auto (bar on a terminal), 0 plain lines, 1 bar, -2 quiet
  double progress_interval = 30.0;  // s between plain progress lines
  bool write_report = true;         // results.json, table.md, table.csv, artifacts (rank 0)
  bool videos = true;               // the source's videos among its artifacts
};

struct CampaignOutcome {
  bool is_root = true;    // this process wrote the report (rank 0 or no MPI)
  int units_total = 0;    // units of the (filtered) campaign
  int units_skipped = 0;  // already finished before this run
  int units_run = 0;      // run by this invocation (all ranks)
  double wall_seconds = 0.0;
  std::string config_hash;
};

// Runs every unfinished unit (threads, and MPI ranks when launched under mpirun), writing each
// finished unit at once to out/units/<id>.json (temporary name + rename), then (rank 0) the
// report: out/results.json, out/table.md, out/table.csv and source.WriteArtifacts. Refuses
// (wbmo::Error) an out folder holding a campaign with another config hash (another config or
// another build), a folder another process is running a campaign in (store.h), --jobs beyond
// kMaxJobs, and a campaign whose memory estimate exceeds CampaignMemoryLimit().
CampaignOutcome RunCampaign(const ProblemSource& source, const CampaignSpec& spec,
                            const CampaignOptions& options);

// Number of worker threads for `jobs` (0 = hardware threads / ranks on this host, >= 1).
int ResolveJobs(int jobs);

}  // namespace wbmo::bench
