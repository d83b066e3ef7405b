#include "wbmo/bench/campaign.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "wbmo/bench/build_info.h"
#include "wbmo/bench/mpi_session.h"
#include "wbmo/bench/progress.h"
#include "wbmo/bench/report.h"
#include "wbmo/bench/scheduler.h"
#include "wbmo/bench/store.h"
#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"

namespace wbmo::bench {
namespace fs = std::filesystem;
using nlohmann::json;


std::string Fnv1a64Hex(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string ConfigHash(const ProblemSource& source, const CampaignSpec& spec) {
  return ConfigHash(source, spec, BuildInfo());
}

std::string ConfigHash(const ProblemSource& source, const CampaignSpec& spec, const json& build) {
  return Fnv1a64Hex(source.Fingerprint() + "\n" + spec.ResultDefiningJson().dump() + "\nbuild " +
                    build.dump());
}

MemoryEstimate EstimateCampaignMemory(const CampaignSpec& spec, int sets, int variables,
                                      int constraints, int jobs) {
  // A record without history (~60 keys and names) and a Unit; a number in a JSON history (the
  // nlohmann value, its array slot, its text in the dump and in the outbox's copy).
  constexpr double kPerRecord = 16e3;
  constexpr double kPerNumber = 96.0;
  const double per_evaluation = (variables + constraints + 2) * kPerNumber;
  MemoryEstimate e;
  double records = 0.0, worst_history = 0.0, worst_records = 0.0;
  std::string runs_key, budget_key;
  for (std::size_t i = 0; i < spec.algorithms.size(); ++i) {
    const AlgorithmSpec& a = spec.algorithms[i];
    const double units = static_cast<double>(sets) * a.runs;
    e.units += static_cast<long long>(units);
    records += units * kPerRecord;
    if (units * kPerRecord >= worst_records) {
      worst_records = units * kPerRecord;
      runs_key = fmt::format("optimization.algorithms[{}].runs", i);
    }
    if (a.budget * per_evaluation >= worst_history) {
      worst_history = a.budget * per_evaluation;
      budget_key = fmt::format("optimization.algorithms[{}].budget", i);
    }
  }
  const double histories = (std::max(1, jobs) + 1) * worst_history;
  e.bytes = records + histories;
  e.key = records >= histories ? runs_key : budget_key;
  return e;
}

void CheckCampaignMemory(const MemoryEstimate& e, double limit_bytes) {
  if (e.bytes <= limit_bytes) return;
  throw Error(fmt::format(
      "{}: the campaign would need about {:.1f} GB of memory ({} units; a history per worker "
      "thread), more than the {:.1f} GB allowed (half of this machine's memory); lower it, or "
      "--jobs",
      e.key, e.bytes / 1e9, e.units, limit_bytes / 1e9));
}

double CampaignMemoryLimit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 4e9;
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}


// ---- The campaign ---------------------------------------------------------------------------

int ResolveJobs(int jobs) {
  if (jobs > 0) return jobs;
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, hw / std::max(1, MpiSession::LocalRanks()));
}

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string HostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

double NumberOr(const json& j, const char* key, double fallback) {
  auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// The versions recorded with every unit: the caller's, the problem's libraries', the build's.
json CampaignVersions(const ProblemSource& source, const CampaignOptions& options) {
  json versions = options.versions.is_object() ? options.versions : json::object();
  const json source_versions = source.Versions();
  for (const auto& [k, v] : source_versions.items()) versions[k] = v;
  const json build = BuildInfo();
  for (const auto& [k, v] : build.items()) versions[k == "wbmo" ? "wbmo_build" : k] = v;
  return versions;
}

// campaign.json: what the folder holds (problem, config, hash, sets, spec, labels, the
// figures' sets, versions).
json CampaignManifest(const ProblemSource& source, const CampaignSpec& spec,
                      const CampaignOptions& options, const std::vector<std::string>& sets,
                      const std::string& hash, const json& versions) {
  json manifest;
  manifest["problem"] = source.name();
  manifest["config_file"] = options.config_file;
  manifest["config_hash"] = hash;
  manifest["sets"] = sets;
  manifest["spec"] = spec.ResultDefiningJson();
  json labels = json::object();
  for (const auto& a : spec.algorithms) labels[a.name] = a.label;
  manifest["labels"] = labels;
  manifest["convergence_set"] = ConvergenceSet(spec, sets);
  manifest["trajectory_set"] = TrajectorySet(spec, sets);
  manifest["versions"] = versions;
  return manifest;
}

// The folder's state: rank 0 opens the store and finds the units still to run; every rank
// learns whether it may go (the same config hash everywhere).
struct FolderState {
  std::unique_ptr<UnitStore> store;  // rank 0 only
  std::vector<int> pending;          // unit indices to run
  std::vector<json> finished_before;  // records (without history) of the units already done
};

FolderState OpenFolder(const CampaignOptions& options, const std::vector<Unit>& units,
                       const std::string& hash, json manifest, const std::string& started,
                       const MpiSession* mpi, bool root) {
  FolderState state;
  std::string failure;
  if (root) {
    try {
      manifest["created"] = started;
      state.store = std::make_unique<UnitStore>(options.out, hash, manifest);
      for (const Unit& u : units) {
        auto rec = state.store->Load(u);
        if (rec)
          state.finished_before.push_back(WithoutHistory(*rec));
        else
          state.pending.push_back(u.index);
      }
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (mpi != nullptr) {
    const json go = json::parse(mpi->Broadcast(json{{"error", failure}, {"hash", hash}}.dump()));
    failure = go["error"].get<std::string>();
    if (failure.empty() && go["hash"].get<std::string>() != hash)
      failure = fmt::format("MPI rank {}: the config hashes to {} here but to {} on rank 0",
                            mpi->rank(), hash, go["hash"].get<std::string>());
  }
  if (!failure.empty()) throw Error(failure);
  return state;
}

ProgressMode ProgressModeOf(const CampaignOptions& options, bool root) {
  ProgressMode mode = ProgressMode::kQuiet;
  if (options.progress == -1) mode = AutoProgressMode(stderr);
  if (options.progress == 0) mode = ProgressMode::kPlain;
  if (options.progress == 1) mode = ProgressMode::kBar;
  return root ? mode : ProgressMode::kQuiet;
}

// One worker thread: runs units, keeping one Problem (its work memory) per set.
class CampaignWorker : public UnitWorker {
 public:
  CampaignWorker(const ProblemSource& source, const CampaignSpec& spec,
                 const std::vector<Unit>& all_units, const std::string& hash,
                 const json& versions, Progress* progress, std::vector<std::atomic<bool>>* local)
      : source_(source),
        spec_(spec),
        units_(all_units),
        hash_(hash),
        versions_(versions),
        progress_(progress),
        local_(local) {}
  std::string Run(int index) override {
    const Unit& u = units_.at(static_cast<std::size_t>(index));
    std::function<void()> count;
    if (progress_ != nullptr) {
      (*local_)[static_cast<std::size_t>(index)].store(true);
      count = [p = progress_] { p->AddEvaluations(1); };
    }
    auto& problem = problems_[u.set];
    if (!problem) problem = source_.MakeProblem(u.set);
    return RunUnit(u, spec_, source_, *problem, hash_, versions_, count).dump();
  }

 private:
  const ProblemSource& source_;
  const CampaignSpec& spec_;
  const std::vector<Unit>& units_;
  const std::string& hash_;
  const json& versions_;
  Progress* progress_;
  std::vector<std::atomic<bool>>* local_;
  std::map<std::string, std::unique_ptr<optim::Problem>> problems_;  // by set
};

// Runs the pending units on `jobs` threads (and the MPI ranks), storing each finished record
// at once (rank 0). Returns the number of units run.
int RunPending(const ProblemSource& source, const CampaignSpec& spec,
               const std::vector<Unit>& all_units, const FolderState& state,
               const std::string& hash, const json& versions, int jobs, bool root,
               Progress* progress) {
  // Which units rank 0 runs itself (their evaluations were counted as they ran).
  std::vector<std::atomic<bool>> local(all_units.size());
  for (auto& l : local) l.store(false);
  ScheduleOptions so;
  so.jobs = jobs;
  so.on_done = [&](int index, const std::string& text) {
    const Unit& u = all_units.at(static_cast<std::size_t>(index));
    json record = json::parse(text);
    if (record.value("id", std::string()) != u.Id())
      throw Error(fmt::format("internal: record {} delivered for unit {}",
                              record.value("id", std::string("?")), u.Id()));
    state.store->Write(u, record);
    progress->UnitDone(u.set, u.budget, record.value("evaluations", 0),
                       local[static_cast<std::size_t>(index)].load(),
                       NumberOr(record, "F_star", NAN));
  };
  so.on_tick = [&] { progress->Tick(); };
  const WorkerFactory make = [&](int) -> std::unique_ptr<UnitWorker> {
    return std::make_unique<CampaignWorker>(source, spec, all_units, hash, versions,
                                            root ? progress : nullptr, &local);
  };
  return RunUnits(state.pending, make, so);
}

// Rank 0 after the run: the report over every finished unit of the folder (filters
// included), the source's artifacts, and one line in log.jsonl (`log` with the time the
// report was done as "finished").
void WriteOutputs(const ProblemSource& source, const CampaignSpec& spec,
                  const CampaignOptions& options, const std::vector<std::string>& sets,
                  const std::vector<Unit>& all_units, const UnitStore& store, json log) {
  std::vector<json> records;
  for (const Unit& u : all_units) {
    if (auto rec = store.Load(u)) records.push_back(WithoutHistory(*rec));
  }
  const json stored_manifest = ReadJsonFile(options.out / "campaign.json");
  if (options.write_report) {
    WriteReport(options.out, spec, sets, all_units, records, stored_manifest);
    json list = json::array();
    for (auto& r : records) list.push_back(r);
    source.WriteArtifacts(list, spec, options.out, options.videos);
  }
  log["finished"] = UtcNow();
  std::ofstream(options.out / "log.jsonl", std::ios::app) << log.dump() << "\n";
}

}  // namespace

CampaignOutcome RunCampaign(const ProblemSource& source, const CampaignSpec& spec,
                            const CampaignOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = UtcNow();
  const MpiSession* mpi = MpiSession::Current();
  const bool root = mpi == nullptr || mpi->is_root();
  const int ranks = mpi != nullptr && mpi->active() ? mpi->size() : 1;
  if (options.jobs < 0 || options.jobs > kMaxJobs)
    throw Error(fmt::format("--jobs: expected 0 (all cores) to {} threads, got {}", kMaxJobs,
                            options.jobs));
  const int jobs = ResolveJobs(options.jobs);

  // 1. The units, after refusing a campaign that cannot fit before allocating any of it.
  const std::vector<std::string> sets = source.SetNames();
  if (!sets.empty()) {
    const auto probe = source.MakeProblem(sets.front());
    CheckCampaignMemory(
        EstimateCampaignMemory(spec, static_cast<int>(sets.size()),
                               static_cast<int>(source.StartPoint(sets.front()).size()),
                               static_cast<int>(probe->constraint_names().size()), jobs),
        CampaignMemoryLimit());
  }
  const std::vector<Unit> all_units = MakeUnits(spec, sets);
  const std::vector<Unit> units = MakeUnits(spec, sets, options.only_sets, options.only_algorithms);
  const std::string hash = ConfigHash(source, spec);
  const json versions = CampaignVersions(source, options);

  // 2. The folder: what is finished, what is to run.
  CampaignOutcome outcome;
  outcome.is_root = root;
  outcome.units_total = static_cast<int>(units.size());
  outcome.config_hash = hash;
  const FolderState state =
      OpenFolder(options, units, hash, CampaignManifest(source, spec, options, sets, hash, versions),
                 started, mpi, root);
  outcome.units_skipped = static_cast<int>(state.finished_before.size());

  // 3. Progress (rank 0) and the run.
  long long budget = 0;
  for (int i : state.pending) budget += all_units[static_cast<std::size_t>(i)].budget;
  const ProgressMode mode = ProgressModeOf(options, root);
  Progress progress(mode, stderr, options.progress_interval, sets, outcome.units_total,
                    outcome.units_skipped, budget);
  for (const auto& r : state.finished_before)
    progress.Known(r.value("set", std::string()), NumberOr(r, "F_star", NAN));
  if (root && mode == ProgressMode::kPlain)
    std::fprintf(stderr,
                 "benchmark: %d units (%d finished before, %d to run) on %d rank(s) x %d "
                 "thread(s); results in %s\n",
                 outcome.units_total, outcome.units_skipped,
                 static_cast<int>(state.pending.size()), ranks, jobs,
                 options.out.string().c_str());
  outcome.units_run =
      RunPending(source, spec, all_units, state, hash, versions, jobs, root, &progress);
  progress.Finish();
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!root) return outcome;

  // 4. The report and the log.
  const json log = {{"started", started},
                    {"host", HostName()},
                    {"ranks", ranks},
                    {"jobs", jobs},
                    {"units", outcome.units_total},
                    {"units_skipped", outcome.units_skipped},
                    {"units_run", outcome.units_run},
                    {"wall_seconds", outcome.wall_seconds}};
  WriteOutputs(source, spec, options, sets, all_units, *state.store, log);
  return outcome;
}

}  // namespace wbmo::bench
