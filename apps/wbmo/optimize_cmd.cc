// wbmo optimize: one constrained optimizer on one problem (or N seeds of it).
//   wbmo optimize --problem g06 --algorithm ccmaes|bo|cobyla|ags|isres|<NLopt name>
//                 --budget K --seed S [--runs N] [--jobs J] [--start feasible|infeasible]
//                 [--out dir] [--initial-step s] [--sigma-tol t] [--feasibility-tol t]
//                 [--xtol-rel t] [--ftol-rel t] [--rel-tol 1e-4] [--no-progress] [--json]
// One run: prints the Result; --out writes out/result.json and out/history.csv.
// --runs N (seeds S..S+N-1): a campaign (bench::RunCampaign) of one set x one algorithm x N
// seeds on J threads, then, from its unit records, the success rate (F* within --rel-tol of the
// known optimum), median evaluations to get there, median final F*. --out is the campaign
// folder (campaign.json, units/<set>/<algorithm>/seed-<S>.json, results.json, table.md,
// table.csv, log.jsonl) with summary.json; the same command again resumes (finished seeds are
// kept), another one is refused. Without --out the campaign runs in a temporary folder,
// removed afterwards.
// The campaign's progress bar (bench/progress.h) goes to stderr when stderr is a terminal.
//
// Problems: the known test problems of optim/test_problems.h (--problem, through
// bench::TestProblemSource: set "feasible" or "infeasible" by --start), or the lift-box
// roll-out of one initial set (--config configs/lift_box.yaml --set r_all, through
// bench::LiftBoxSource: 10 weights of Eq. 14, margins stand/grasp/return/qp).
//   wbmo optimize --config configs/lift_box.yaml --set r_all --algorithm cobyla --budget 500
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/bench/campaign.h"
#include "wbmo/bench/config.h"
#include "wbmo/bench/progress.h"
#include "wbmo/bench/report.h"
#include "wbmo/bench/store.h"
#include "wbmo/bench/test_problem_source.h"
#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Upper bounds of the counts (issue #12: a count without one can run forever).
constexpr long kMaxBudget = 10000000;
constexpr long kMaxRuns = 10000;

struct OptimizeOptions {
  std::string problem;
  std::string config;  // lift-box experiment config (instead of --problem)
  std::string set;     // its initial set
  std::string algorithm = "ccmaes";
  int budget = 500;
  std::uint64_t seed = 1;
  int runs = 1;
  int jobs = 0;
  std::string start = "feasible";
  std::string out;
  std::optional<double> initial_step;
  std::optional<double> sigma_tol;
  double feasibility_tol = 0.0;
  std::optional<double> xtol_rel;
  std::optional<double> ftol_rel;
  double rel_tol = 1e-4;
  bool no_early_stop = false;
  bool no_progress = false;
  bool json = false;
};

// One set of another source: the campaign of `wbmo optimize --runs` (its table, progress line
// and units hold that set only). The set is part of the fingerprint: a campaign folder of
// another set is refused, not mixed.
class OneSetSource : public bench::ProblemSource {
 public:
  OneSetSource(std::unique_ptr<bench::ProblemSource> source, std::string set)
      : source_(std::move(source)), set_(std::move(set)) {
    (void)source_->StartPoint(set_);  // throws for an unknown set
  }
  std::string name() const override { return source_->name(); }
  std::vector<std::string> SetNames() const override { return {set_}; }
  Vec StartPoint(const std::string& set) const override { return source_->StartPoint(Known(set)); }
  std::unique_ptr<optim::Problem> MakeProblem(const std::string& set) const override {
    return source_->MakeProblem(Known(set));
  }
  std::string Fingerprint() const override { return source_->Fingerprint() + "\nset " + set_; }
  json Versions() const override { return source_->Versions(); }
  void WriteArtifacts(const json& units, const bench::CampaignSpec& spec, const fs::path& out,
                      bool videos) const override {
    source_->WriteArtifacts(units, spec, out, videos);
  }

 private:
  const std::string& Known(const std::string& set) const {
    if (set != set_)
      throw Error(fmt::format("internal: set '{}' of a campaign of '{}'", set, set_));
    return set_;
  }
  std::unique_ptr<bench::ProblemSource> source_;
  std::string set_;
};

// What optimize runs: the source of its one set, the label of the start point in a single
// run's result ("<start>_start" for a known problem, the set for the lift box) and, for a
// known problem, the optimum.
struct ProblemChoice {
  std::unique_ptr<OneSetSource> source;
  std::string set;
  std::string label;
  std::optional<double> f_opt;
};

ProblemChoice MakeProblemChoice(const OptimizeOptions& o) {
  ProblemChoice c;
  if (!o.config.empty()) {
    if (o.set.empty()) Fail({"", 0, "--set"}, "required with --config (an initial set: r_all...)");
    c.set = c.label = o.set;
    c.source = std::make_unique<OneSetSource>(bench::LoadLiftBoxSource(o.config, nullptr), o.set);
    return c;
  }
  auto source = std::make_unique<bench::TestProblemSource>(o.problem);  // unknown names throw
  if (o.start != "feasible" && o.start != "infeasible")
    Fail({"", 0, "--start"}, "expected feasible or infeasible, got '{}'", o.start);
  const auto sets = source->SetNames();
  if (std::find(sets.begin(), sets.end(), o.start) == sets.end())
    Fail({"", 0, "--start"}, "problem '{}' has bounds only: no infeasible start point", o.problem);
  c.set = o.start;
  c.label = o.start + "_start";
  c.f_opt = optim::MakeTestProblem(o.problem)->f_opt();
  c.source = std::make_unique<OneSetSource>(std::move(source), o.start);
  return c;
}

// Progress on stderr: the campaign's bar on a terminal unless --no-progress, else nothing.
int ProgressCode(const OptimizeOptions& o) {
  return !o.no_progress && isatty(fileno(stderr)) ? 1 : -2;
}

std::string Fmt(double v) { return fmt::format("{:.10g}", v); }

void PrintResult(const optim::Problem& p, const optim::RunSpec& spec, const optim::RunRecord& run,
                 std::optional<int> evals_to_opt, double rel_tol) {
  const optim::Result& r = run.result;
  std::cout << fmt::format("{} / {} (seed {}, {}): {}: {}\n", p.name(), r.algorithm, r.seed,
                           spec.set, optim::StatusName(r.status), r.reason);
  if (r.evaluations == 0) return;
  std::cout << fmt::format("  F_initial {} ({})   F* {}{}", Fmt(r.f_initial),
                           r.initial_feasible ? "feasible" : "infeasible",
                           r.best_x.size() ? Fmt(r.best_f) : "-",
                           r.feasible ? "" : " (no feasible point; least violation)");
  if (const auto i = optim::ImprovementOf(r)) std::cout << fmt::format("   I {:.2f}%", 100 * *i);
  std::cout << fmt::format("\n  evaluations {} of {} ({} infeasible", r.evaluations, r.budget,
                           r.infeasible_evaluations);
  if (r.bound_rejections) std::cout << fmt::format(", {} bound rejections", r.bound_rejections);
  std::cout << ")\n";
  if (evals_to_opt)
    std::cout << fmt::format("  within {:g} of the optimum after {} evaluations\n", rel_tol,
                             *evals_to_opt);
  const auto names = p.variable_names();
  std::string xs;
  for (Eigen::Index i = 0; i < r.best_x.size(); ++i)
    xs +=
        fmt::format("{}{}={}", i ? " " : "", names[static_cast<std::size_t>(i)], Fmt(r.best_x[i]));
  std::cout << "  best x: " << xs << "\n";
}

// ---- One run: optim::RunOptimizer, result.json and history.csv -----------------------------

void RunOnce(const OptimizeOptions& o, const ProblemChoice& c) {
  const std::unique_ptr<optim::Problem> problem = c.source->MakeProblem(c.set);
  optim::RunSpec spec;
  spec.algorithm = o.algorithm;
  spec.x0 = c.source->StartPoint(c.set);
  spec.set = c.label;
  spec.options.budget = o.budget;
  spec.options.seed = o.seed;
  spec.options.initial_step = o.initial_step;
  if (o.sigma_tol) spec.options.sigma_tolerance = *o.sigma_tol;
  spec.options.feasibility_tolerance = o.feasibility_tol;
  spec.options.xtol_rel = o.xtol_rel;
  spec.options.ftol_rel = o.ftol_rel;
  spec.options.early_stop = !o.no_early_stop;
  // The campaign's progress display for one unit: evaluations so far and the best feasible f.
  const int mode = ProgressCode(o);
  bench::Progress bar(mode == 1 ? bench::ProgressMode::kBar : bench::ProgressMode::kQuiet, stderr,
                      0.0, {c.set}, 1, 0, o.budget);
  spec.options.on_evaluation = [&](const optim::HistoryEntry& e, int) {
    bar.AddEvaluations(1);
    if (e.any_feasible) bar.Known(c.set, e.best_feasible_f);
    bar.Tick();
  };
  const optim::RunRecord run = optim::RunOptimizer(*problem, spec);
  bar.UnitDone(c.set, o.budget, run.result.evaluations, true, NAN);
  bar.Finish();
  if (run.result.status == optim::Status::kInvalidProblem)
    Fail({"", 0, "--problem"}, "{}", run.result.reason);

  std::optional<int> evals_to_opt;
  if (c.f_opt)
    if (const int idx = run.history.FirstIndexWithin(*c.f_opt, o.rel_tol); idx >= 0)
      evals_to_opt = idx + 1;
  if (!o.out.empty()) optim::WriteRunFiles(o.out, *problem, spec, run);
  if (o.json) {
    json j = optim::ResultJson(*problem, spec, run);
    j["evaluations_to_optimum"] = evals_to_opt ? json(*evals_to_opt) : nullptr;
    if (!o.out.empty()) j["out"] = o.out;
    PrintJson(j);
    return;
  }
  PrintResult(*problem, spec, run, evals_to_opt, o.rel_tol);
  if (!o.out.empty())
    std::cout << fmt::format("  wrote {}/result.json and {}/history.csv\n", o.out, o.out);
}

// ---- N seeds: a campaign of one set and one algorithm ---------------------------------------

bench::CampaignSpec MakeCampaignSpec(const OptimizeOptions& o, const ProblemChoice& c,
                                     const std::string& algorithm) {
  bench::AlgorithmSpec a;
  a.name = o.algorithm;
  a.label = algorithm;
  a.budget = o.budget;
  a.runs = o.runs;
  a.first_seed = o.seed;
  a.initial_step = o.initial_step;
  a.xtol_rel = o.xtol_rel;
  a.ftol_rel = o.ftol_rel;
  a.sigma_tolerance = o.sigma_tol;
  a.early_stop = !o.no_early_stop;
  bench::CampaignSpec spec;
  spec.algorithms = {a};
  spec.feasibility_tolerance = o.feasibility_tol;
  spec.convergence_set = spec.trajectory_set = c.set;  // the lift box's artifacts: this set
  return spec;
}

// The campaign's folder: --out, or a fresh temporary one, removed at destruction.
class CampaignFolder {
 public:
  explicit CampaignFolder(const std::string& out) : path_(out) {
    if (!out.empty()) return;
    std::string name = (fs::temp_directory_path() / "wbmo-optimize-XXXXXX").string();
    if (::mkdtemp(name.data()) == nullptr)
      Fail({name, 0, ""}, "cannot create a temporary folder: {}", std::strerror(errno));
    path_ = name;
    temporary_ = true;
  }
  ~CampaignFolder() {
    std::error_code ec;
    if (temporary_) fs::remove_all(path_, ec);
  }
  CampaignFolder(const CampaignFolder&) = delete;
  CampaignFolder& operator=(const CampaignFolder&) = delete;

  const fs::path& path() const { return path_; }
  bool temporary() const { return temporary_; }

 private:
  fs::path path_;
  bool temporary_ = false;
};

// The finished records (with histories) of every unit, in seed order, read back through the
// store (schema and config hash checked).
std::vector<json> LoadRecords(const fs::path& out, const std::string& hash,
                              const bench::ProblemSource& source, const bench::CampaignSpec& spec) {
  const bench::UnitStore store(out, hash, bench::ReadJsonFile(out / "campaign.json"));
  std::vector<json> records;
  for (const bench::Unit& u : bench::MakeUnits(spec, source.SetNames())) {
    auto record = store.Load(u);
    if (!record) throw Error(fmt::format("internal: unit {} did not finish", u.Id()));
    records.push_back(std::move(*record));
  }
  return records;
}

// A unit record as optim::SummarizeRuns sees a run: whether it ended feasible, its F*, and
// the f and feasibility of every evaluation (the record's history).
optim::RunRecord RunOfRecord(const json& record) {
  optim::RunRecord run;
  run.result.feasible = record.at("feasible_end").get<bool>();
  const json& f_star = record.at("F_star");
  run.result.best_f =
      f_star.is_number() ? f_star.get<double>() : std::numeric_limits<double>::quiet_NaN();
  std::vector<double> f;
  std::vector<bool> feasible;
  for (const json& v : record.at("history").at("f"))
    f.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
  for (const json& v : record.at("history").at("feasible")) feasible.push_back(v.get<int>() != 0);
  run.history = optim::HistoryOf(f, feasible);
  return run;
}

// summary.json without "runs_detail": the success rate and medians over the records.
json SummaryJson(const OptimizeOptions& o, const std::string& algorithm,
                 std::optional<double> f_opt, const std::vector<optim::RunRecord>& runs) {
  const optim::RunsSummary s = optim::SummarizeRuns(runs, f_opt.value_or(0.0), o.rel_tol);
  return {{"problem", o.problem},
          {"algorithm", algorithm},
          {"start", o.start},
          {"budget", o.budget},
          {"seeds", {o.seed, o.seed + static_cast<std::uint64_t>(o.runs) - 1}},
          {"rel_tol", o.rel_tol},
          {"f_opt", f_opt ? json(*f_opt) : nullptr},
          {"runs", s.runs},
          {"successes", s.successes},
          {"success_rate", static_cast<double>(s.successes) / s.runs},
          {"median_evaluations_to_optimum",
           s.median_evaluations ? json(*s.median_evaluations) : nullptr},
          {"feasible_runs", s.feasible_runs},
          {"median_final_f", s.feasible_runs ? json(s.median_final_f) : nullptr}};
}

void PrintSummary(const OptimizeOptions& o, const json& s, int finished_before) {
  const std::string f_opt = s["f_opt"].is_number() ? Fmt(s["f_opt"].get<double>()) : "?";
  const int runs = s["runs"].get<int>(), successes = s["successes"].get<int>();
  const json& evals = s["median_evaluations_to_optimum"];
  const json& final_f = s["median_final_f"];
  std::cout << fmt::format("{} / {} ({} start), budget {}, seeds {}..{}\n", o.problem,
                           s["algorithm"].get<std::string>(), o.start, o.budget, o.seed,
                           o.seed + static_cast<std::uint64_t>(o.runs) - 1);
  std::cout << fmt::format("  success (F* within {:g} of {}): {}/{} = {:.0f}%\n", o.rel_tol, f_opt,
                           successes, runs, 100.0 * successes / runs);
  std::cout << fmt::format(
      "  median evaluations to the optimum: {}\n",
      evals.is_number() ? fmt::format("{:g}", evals.get<double>()) : "- (no run got there)");
  std::cout << fmt::format("  median final F*: {} ({} of {} runs feasible)\n",
                           final_f.is_number() ? Fmt(final_f.get<double>()) : "-",
                           s["feasible_runs"].get<int>(), runs);
  if (o.out.empty()) return;
  if (finished_before > 0)
    std::cout << fmt::format("  resumed: {} of {} runs were finished before\n", finished_before,
                             runs);
  std::cout << fmt::format("  wrote {}/summary.json and the campaign (units/, results.json)\n",
                           o.out);
}

void RunSeeds(const OptimizeOptions& o, const ProblemChoice& c, const std::string& algorithm) {
  const bench::CampaignSpec spec = MakeCampaignSpec(o, c, algorithm);
  const CampaignFolder folder(o.out);
  bench::CampaignOptions co;
  co.out = folder.path();
  co.jobs = o.jobs;
  co.config_file =
      o.config.empty() ? fmt::format("wbmo optimize --problem {}", o.problem) : o.config;
  co.versions = {{"wbmo", WBMO_VERSION}};
  co.progress = ProgressCode(o);
  co.write_report = !folder.temporary();
  co.videos = false;
  const bench::CampaignOutcome outcome = bench::RunCampaign(*c.source, spec, co);

  const std::vector<json> records =
      LoadRecords(folder.path(), outcome.config_hash, *c.source, spec);
  std::vector<optim::RunRecord> runs;
  json per_run = json::array();
  for (const json& record : records) {
    if (record.at("status") == optim::StatusName(optim::Status::kInvalidProblem))
      Fail({"", 0, "--problem"}, "{}", record.at("reason").get<std::string>());
    runs.push_back(RunOfRecord(record));
    std::optional<int> evals_to_opt;
    if (c.f_opt)
      if (const int idx = runs.back().history.FirstIndexWithin(*c.f_opt, o.rel_tol); idx >= 0)
        evals_to_opt = idx + 1;
    json detail = bench::WithoutHistory(record);
    detail["evaluations_to_optimum"] = evals_to_opt ? json(*evals_to_opt) : nullptr;
    per_run.push_back(std::move(detail));
  }
  json summary = SummaryJson(o, algorithm, c.f_opt, runs);
  if (!o.out.empty()) {
    json file = summary;
    file["runs_detail"] = per_run;
    bench::WriteFileAtomically(fs::path(o.out) / "summary.json", file.dump(2) + "\n");
    summary["out"] = o.out;
    summary["runs_finished_before"] = outcome.units_skipped;
  }
  if (o.json)
    PrintJson(summary);
  else
    PrintSummary(o, summary, outcome.units_skipped);
}

void Run(const OptimizeOptions& o) {
  if (o.problem.empty() == o.config.empty())
    Fail({"", 0, "--problem"},
         "give either --problem (a known test problem, e.g. g06) or --config with --set");
  // Unknown names fail before any work; Result::algorithm is the optimizer's own name.
  const std::string algorithm = optim::MakeOptimizer(o.algorithm)->name();
  if (o.runs < 1) Fail({"", 0, "--runs"}, "expected at least 1, got {}", o.runs);
  const ProblemChoice c = MakeProblemChoice(o);
  if (o.runs == 1)
    RunOnce(o, c);
  else
    RunSeeds(o, c, algorithm);
}

void AddOptimizeCommand(CLI::App& root) {
  auto o = std::make_shared<OptimizeOptions>();
  std::string known;
  for (const auto& n : optim::TestProblemNames()) known += (known.empty() ? "" : ", ") + n;
  std::string algos;
  for (const auto& n : optim::AlgorithmNames()) algos += (algos.empty() ? "" : ", ") + n;
  CLI::App* cmd = root.add_subcommand(
      "optimize",
      "Minimize a constrained problem with the (1+1)-CMA-ES, Bayesian optimization (bo) or an "
      "NLopt algorithm");
  cmd->add_option("--problem", o->problem, "known test problem: " + known);
  cmd->add_option("--config", o->config, "lift-box experiment (configs/lift_box.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->set, "initial set of --config (r1, r_all, all, ...)");
  cmd->add_option("--algorithm", o->algorithm, algos + ", or an NLopt name (e.g. LN_COBYLA)");
  cmd->add_option("--budget", o->budget, "evaluations K (the start point included)")
      ->check(IntegerIn(1, kMaxBudget));
  cmd->add_option("--seed", o->seed, "seed (first seed with --runs)");
  cmd->add_option("--runs", o->runs, "number of seeds: seed, seed+1, ... (a campaign)")
      ->check(IntegerIn(1, kMaxRuns));
  cmd->add_option("--jobs,-j", o->jobs, "with --runs: worker threads (default: all cores)")
      ->check(IntegerIn(0, bench::kMaxJobs));
  cmd->add_option("--start", o->start, "feasible (default) or infeasible start point");
  cmd->add_option("--out", o->out,
                  "folder for result.json and history.csv; with --runs the campaign folder "
                  "(rerun to resume)");
  cmd->add_option("--initial-step", o->initial_step,
                  "initial step relative to each bound range (CMA-ES sigma_0, default 0.1; "
                  "bo: initial trust-region half-width, default 0.2; NLopt default otherwise)")
      ->check(NumberIn(0.0, 1.0, true));
  cmd->add_option("--sigma-tol", o->sigma_tol, "CMA-ES: stop when sigma < this (1e-10)")
      ->check(NumberIn(0.0, 1.0, true));
  cmd->add_option("--feasibility-tol", o->feasibility_tol,
                  "a point is feasible when every g <= this (default 0)")
      ->check(NumberIn(0.0, 1e6));
  cmd->add_option("--xtol-rel", o->xtol_rel, "NLopt xtol_rel (default: unset)")
      ->check(NumberIn(0.0, 1.0));
  cmd->add_option("--ftol-rel", o->ftol_rel, "NLopt ftol_rel (default: unset)")
      ->check(NumberIn(0.0, 1.0));
  cmd->add_option("--rel-tol", o->rel_tol, "success: |F* - f_opt| <= rel-tol |f_opt| (1e-4)")
      ->check(NumberIn(0.0, 1.0, true));
  cmd->add_flag("--no-early-stop", o->no_early_stop,
               "CMA-ES: simulate infeasible offspring to the end (default: stop them once "
               "infeasible for good)");
  cmd->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  cmd->add_flag("--json", o->json, "print one JSON object on stdout");
  cmd->callback([o] { Run(*o); });
}

WBMO_REGISTER_COMMAND(optimize, AddOptimizeCommand);

}  // namespace
}  // namespace wbmo::app
