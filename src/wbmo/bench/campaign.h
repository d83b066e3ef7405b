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
// The pieces: spec.h (the campaign section), problem_source.h (what is optimized), unit.h
// (one run and its record), store.h (unit files, resume), report.h (Table II), scheduler.h
// (threads and MPI ranks).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/bench/problem_source.h"
#include "wbmo/bench/spec.h"
#include "wbmo/bench/unit.h"

namespace wbmo::bench {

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
