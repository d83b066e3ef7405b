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

// ---- Spec -----------------------------------------------------------------------------------

std::vector<std::uint64_t> AlgorithmSpec::Seeds() const {
  std::vector<std::uint64_t> seeds;
  for (int r = 0; r < runs; ++r) seeds.push_back(first_seed + static_cast<std::uint64_t>(r));
  return seeds;
}

json CampaignSpec::ResultDefiningJson() const {
  json algs = json::array();
  for (const auto& a : algorithms) {
    json j;
    j["name"] = a.name;
    j["budget"] = a.budget;
    j["runs"] = a.runs;
    j["first_seed"] = a.first_seed;
    j["initial_step"] = a.initial_step ? json(*a.initial_step) : json(nullptr);
    j["xtol_rel"] = a.xtol_rel ? json(*a.xtol_rel) : json(nullptr);
    j["ftol_rel"] = a.ftol_rel ? json(*a.ftol_rel) : json(nullptr);
    j["sigma_tolerance"] = a.sigma_tolerance ? json(*a.sigma_tolerance) : json(nullptr);
    algs.push_back(j);
  }
  return {{"algorithms", algs}, {"feasibility_tolerance", feasibility_tolerance}};
}

const AlgorithmSpec& CampaignSpec::Algorithm(const std::string& name) const {
  for (const auto& a : algorithms)
    if (a.name == name) return a;
  throw Error(fmt::format("the campaign has no algorithm '{}'", name));
}

CampaignSpec ParseCampaignSpec(const YamlMap& m) {
  CampaignSpec spec;
  spec.feasibility_tolerance =
      m.Has("feasibility_tolerance") ? m.GetInRange("feasibility_tolerance", 0.0, 1e3) : 0.0;
  spec.convergence_set = m.Get<std::string>("convergence_set", "");
  spec.trajectory_set = m.Get<std::string>("trajectory_set", "");
  spec.convergence_where = m.Where("convergence_set");
  spec.trajectory_where = m.Where("trajectory_set");
  const auto list = m.MapList("algorithms");
  if (list.empty()) m.Fail("algorithms", "expected at least one algorithm");
  std::set<std::string> seen;
  for (const YamlMap& a : list) {
    AlgorithmSpec s;
    s.name = a.Get<std::string>("name");
    try {
      (void)optim::MakeOptimizer(s.name);
    } catch (const Error& e) {
      a.Fail("name", e.what());
    }
    if (!seen.insert(s.name).second)
      a.Fail("name", fmt::format("algorithm '{}' is listed twice", s.name));
    s.label = a.Get<std::string>("label", s.name);
    // Read as double first: an integer beyond int's range is then "out of range", not a
    // conversion error.
    const auto count = [&](const char* key, int lo, int hi, int fallback, const char* what) {
      if (!a.Has(key)) return fallback;
      const double v = a.Get<double>(key);
      if (!(v >= lo && v <= hi) || v != std::floor(v))
        a.Fail(key, fmt::format("expected an integer in [{}, {}] ({}), got {}", lo, hi, what,
                                a.Get<std::string>(key)));
      return static_cast<int>(v);
    };
    if (!a.Has("budget")) (void)a.Get<int>("budget");  // the loader's "missing key" error
    s.budget = count("budget", 1, kMaxBudget, 0, "K, evaluations per run");
    s.runs = count("runs", 1, kMaxRuns, 1, "seeds");
    const int first = count("first_seed", 0, kMaxFirstSeed, 1, "the first seed");
    s.first_seed = static_cast<std::uint64_t>(first);
    if (a.Has("initial_step")) s.initial_step = a.GetInRange("initial_step", 1e-12, 10.0);
    if (a.Has("xtol_rel")) s.xtol_rel = a.GetInRange("xtol_rel", 0.0, 1.0);
    if (a.Has("ftol_rel")) s.ftol_rel = a.GetInRange("ftol_rel", 0.0, 1.0);
    if (a.Has("sigma_tolerance")) s.sigma_tolerance = a.GetInRange("sigma_tolerance", 0.0, 1.0);
    a.Finish();
    spec.algorithms.push_back(std::move(s));
  }
  m.Finish();
  return spec;
}

void ProblemSource::WriteArtifacts(const json&, const CampaignSpec&, const fs::path&, bool) const {}

// ---- Units ----------------------------------------------------------------------------------

std::string Unit::Id() const { return fmt::format("{}/{}/seed-{}", set, algorithm, seed); }

namespace {

bool SafeName(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::vector<Unit> MakeUnits(const CampaignSpec& spec, const std::vector<std::string>& sets,
                            const std::vector<std::string>& only_sets,
                            const std::vector<std::string>& only_algorithms) {
  for (const auto& s : only_sets)
    if (std::find(sets.begin(), sets.end(), s) == sets.end())
      throw Error(fmt::format("--only-sets: unknown set '{}' (sets: {})", s, Join(sets)));
  std::vector<std::string> names;
  for (const auto& a : spec.algorithms) names.push_back(a.name);
  for (const auto& a : only_algorithms)
    if (std::find(names.begin(), names.end(), a) == names.end())
      throw Error(
          fmt::format("--only-algorithms: unknown algorithm '{}' (campaign: {})", a, Join(names)));
  const auto keep = [](const std::vector<std::string>& filter, const std::string& name) {
    return filter.empty() || std::find(filter.begin(), filter.end(), name) != filter.end();
  };
  std::vector<Unit> units;
  int index = 0;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (!SafeName(sets[s]))
      throw Error(
          fmt::format("set name '{}' cannot name a file (letters, digits, _ - .)", sets[s]));
    for (std::size_t a = 0; a < spec.algorithms.size(); ++a) {
      const AlgorithmSpec& alg = spec.algorithms[a];
      for (std::uint64_t seed : alg.Seeds()) {
        Unit u;
        u.index = index++;
        u.set = sets[s];
        u.set_index = static_cast<int>(s);
        u.algorithm = alg.name;
        u.algorithm_index = static_cast<int>(a);
        u.seed = seed;
        u.budget = alg.budget;
        if (keep(only_sets, u.set) && keep(only_algorithms, u.algorithm)) units.push_back(u);
      }
    }
  }
  return units;
}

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

namespace {

// `where`: the key's config entry (file, line, optimization.<key>).
std::string KnownSet(const std::string& set, const std::vector<std::string>& sets,
                     const ErrorContext& where) {
  if (std::find(sets.begin(), sets.end(), set) == sets.end())
    Fail(where, "unknown set '{}' (sets: {})", set, Join(sets));
  return set;
}

}  // namespace

std::string ConvergenceSet(const CampaignSpec& spec, const std::vector<std::string>& sets) {
  if (!spec.convergence_set.empty())
    return KnownSet(spec.convergence_set, sets, spec.convergence_where);
  return sets.empty() ? std::string() : sets.front();
}

std::string TrajectorySet(const CampaignSpec& spec, const std::vector<std::string>& sets) {
  if (!spec.trajectory_set.empty())
    return KnownSet(spec.trajectory_set, sets, spec.trajectory_where);
  if (std::find(sets.begin(), sets.end(), "all") != sets.end()) return "all";
  return sets.empty() ? std::string() : sets.front();
}

// ---- One unit -------------------------------------------------------------------------------

namespace {

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Named(const std::vector<std::string>& names, const Vec& x) {
  json j = json::object();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const std::string key = i < static_cast<Eigen::Index>(names.size())
                                ? names[static_cast<std::size_t>(i)]
                                : fmt::format("x{}", i);
    j[key] = Finite(x[i]);
  }
  return j;
}

json Row(const Vec& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(Finite(v[i]));
  return j;
}

json HistoryJson(const optim::History& h) {
  json f = json::array(), feasible = json::array(), g = json::array(), x = json::array();
  for (const auto& e : h.entries) {
    f.push_back(Finite(e.f));
    feasible.push_back(e.feasible ? 1 : 0);
    g.push_back(Row(e.g));
    x.push_back(Row(e.x));
  }
  return {{"variables", h.variable_names},
          {"constraints", h.constraint_names},
          {"f", f},
          {"feasible", feasible},
          {"g", g},
          {"x", x}};
}

}  // namespace

json RunUnit(const Unit& unit, const CampaignSpec& spec, const ProblemSource& source,
             optim::Problem& problem, const std::string& config_hash, const json& versions,
             const std::function<void()>& on_evaluation) {
  const AlgorithmSpec& alg = spec.Algorithm(unit.algorithm);
  optim::RunSpec rs;
  rs.algorithm = unit.algorithm;
  rs.set = unit.set;
  rs.x0 = source.StartPoint(unit.set);
  rs.options.budget = unit.budget;
  rs.options.seed = unit.seed;
  rs.options.initial_step = alg.initial_step;
  rs.options.xtol_rel = alg.xtol_rel;
  rs.options.ftol_rel = alg.ftol_rel;
  if (alg.sigma_tolerance) rs.options.sigma_tolerance = *alg.sigma_tolerance;
  rs.options.feasibility_tolerance = spec.feasibility_tolerance;
  if (on_evaluation)
    rs.options.on_evaluation = [&](const optim::HistoryEntry&, int) { on_evaluation(); };

  const auto t0 = std::chrono::steady_clock::now();
  optim::RunRecord run = optim::RunOptimizer(problem, rs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const optim::Result& r = run.result;

  const auto variables = problem.variable_names();
  const auto constraints = problem.constraint_names();
  json margins = json::object();
  for (const auto& e : run.history.entries) {
    if (e.x.size() == r.best_x.size() && e.x == r.best_x) {
      margins = Named(constraints, e.g);
      break;
    }
  }
  const auto improvement = optim::ImprovementOf(r);
  json j;
  j["id"] = unit.Id();
  j["problem"] = problem.name();
  j["set"] = unit.set;
  j["algorithm"] = unit.algorithm;
  j["label"] = alg.label;
  j["seed"] = unit.seed;
  j["budget"] = unit.budget;
  j["F_initial"] = r.evaluations > 0 && r.initial_feasible ? Finite(r.f_initial) : json(nullptr);
  j["F_star"] = r.feasible ? Finite(r.best_f) : json(nullptr);
  j["I"] = improvement ? Finite(*improvement) : json(nullptr);
  j["feasible_start"] = r.evaluations > 0 && r.initial_feasible;
  j["feasible_end"] = r.feasible;
  j["status"] = optim::StatusName(r.status);
  j["reason"] = r.reason;
  j["evaluations"] = r.evaluations;
  j["infeasible_evaluations"] = r.infeasible_evaluations;
  j["bound_rejections"] = r.bound_rejections;
  j["wall_seconds"] = wall;
  j["best_weights"] = Named(variables, r.best_x);
  j["initial_weights"] = Named(variables, rs.x0);
  j["best_margins"] = margins;
  j["versions"] = versions;
  j["config_hash"] = config_hash;
  j["history"] = HistoryJson(run.history);
  return j;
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

  const std::vector<std::string> sets = source.SetNames();
  // Refuse a campaign that cannot fit before allocating any of it.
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

  json versions = options.versions.is_object() ? options.versions : json::object();
  const json source_versions = source.Versions();
  for (const auto& [k, v] : source_versions.items()) versions[k] = v;
  const json build = BuildInfo();
  for (const auto& [k, v] : build.items()) versions[k == "wbmo" ? "wbmo_build" : k] = v;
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

  CampaignOutcome outcome;
  outcome.is_root = root;
  outcome.units_total = static_cast<int>(units.size());
  outcome.config_hash = hash;

  // Rank 0 opens the store and finds the unfinished units; every rank learns whether it may go.
  std::unique_ptr<UnitStore> store;
  std::vector<int> pending;
  std::vector<json> finished_before;
  std::string failure;
  if (root) {
    try {
      json m = manifest;
      m["created"] = started;
      store = std::make_unique<UnitStore>(options.out, hash, m);
      for (const Unit& u : units) {
        auto rec = store->Load(u);
        if (rec)
          finished_before.push_back(WithoutHistory(*rec));
        else
          pending.push_back(u.index);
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
  outcome.units_skipped = static_cast<int>(finished_before.size());

  // Progress (rank 0).
  long long budget = 0;
  for (int i : pending) budget += all_units[static_cast<std::size_t>(i)].budget;
  ProgressMode mode = ProgressMode::kQuiet;
  if (options.progress == -1) mode = AutoProgressMode(stderr);
  if (options.progress == 0) mode = ProgressMode::kPlain;
  if (options.progress == 1) mode = ProgressMode::kBar;
  if (!root) mode = ProgressMode::kQuiet;
  Progress progress(mode, stderr, options.progress_interval, sets, outcome.units_total,
                    outcome.units_skipped, budget);
  for (const auto& r : finished_before)
    progress.Known(r.value("set", std::string()), NumberOr(r, "F_star", NAN));
  if (root && mode == ProgressMode::kPlain)
    std::fprintf(stderr,
                 "benchmark: %d units (%d finished before, %d to run) on %d rank(s) x %d "
                 "thread(s); results in %s\n",
                 outcome.units_total, outcome.units_skipped, static_cast<int>(pending.size()),
                 ranks, jobs, options.out.string().c_str());

  // Which units rank 0 runs itself (their evaluations were counted as they ran).
  std::vector<std::atomic<bool>> local(all_units.size());
  for (auto& l : local) l.store(false);

  class Worker : public UnitWorker {
   public:
    Worker(const ProblemSource& source, const CampaignSpec& spec,
           const std::vector<Unit>& all_units, const std::string& hash, const json& versions,
           Progress* progress, std::vector<std::atomic<bool>>* local)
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

  ScheduleOptions so;
  so.jobs = jobs;
  so.on_done = [&](int index, const std::string& text) {
    const Unit& u = all_units.at(static_cast<std::size_t>(index));
    json record = json::parse(text);
    if (record.value("id", std::string()) != u.Id())
      throw Error(fmt::format("internal: record {} delivered for unit {}",
                              record.value("id", std::string("?")), u.Id()));
    store->Write(u, record);
    progress.UnitDone(u.set, u.budget, record.value("evaluations", 0),
                      local[static_cast<std::size_t>(index)].load(),
                      NumberOr(record, "F_star", NAN));
  };
  so.on_tick = [&] { progress.Tick(); };
  const WorkerFactory make = [&](int) -> std::unique_ptr<UnitWorker> {
    return std::make_unique<Worker>(source, spec, all_units, hash, versions,
                                    root ? &progress : nullptr, &local);
  };
  outcome.units_run = RunUnits(pending, make, so);
  progress.Finish();

  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!root) return outcome;

  // The report covers every finished unit of the campaign in this folder (filters included).
  std::vector<json> records;
  for (const Unit& u : all_units) {
    if (auto rec = store->Load(u)) records.push_back(WithoutHistory(*rec));
  }
  const json stored_manifest = ReadJsonFile(options.out / "campaign.json");
  if (options.write_report) {
    WriteReport(options.out, spec, sets, all_units, records, stored_manifest);
    json list = json::array();
    for (auto& r : records) list.push_back(r);
    source.WriteArtifacts(list, spec, options.out, options.videos);
  }
  json log = {{"started", started},
              {"finished", UtcNow()},
              {"host", HostName()},
              {"ranks", ranks},
              {"jobs", jobs},
              {"units", outcome.units_total},
              {"units_skipped", outcome.units_skipped},
              {"units_run", outcome.units_run},
              {"wall_seconds", outcome.wall_seconds}};
  std::ofstream(options.out / "log.jsonl", std::ios::app) << log.dump() << "\n";
  return outcome;
}

}  // namespace wbmo::bench
