// wbmo optimize: one constrained optimizer on one problem (or N seeds of it).
//   wbmo optimize --problem g06 --algorithm ccmaes|cobyla|ags|isres|<NLopt name>
//                 --budget K --seed S [--runs N] [--start feasible|infeasible] [--out dir]
//                 [--initial-step s] [--sigma-tol t] [--feasibility-tol t] [--xtol-rel t]
//                 [--ftol-rel t] [--rel-tol 1e-4] [--no-progress] [--json]
// One run: prints the Result; --out writes out/result.json and out/history.csv.
// --runs N (seeds S..S+N-1): success rate (F* within --rel-tol of the known optimum), median
// evaluations to get there, median final F*; --out writes out/seed_<S>/{result.json,history.csv}
// and out/summary.json.
// A progress bar with ETA goes to stderr when stderr is a terminal.
//
// Problems: the known test problems of optim/test_problems.h (--problem), or the lift-box
// roll-out of one initial set (--config configs/lift_box.yaml --set r_all, through
// bench::LiftBoxSource: 10 weights of Eq. 14, margins stand/grasp/return/qp).
//   wbmo optimize --config configs/lift_box.yaml --set r_all --algorithm cobyla --budget 500
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/bench/config.h"
#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::app {
namespace {

namespace fs = std::filesystem;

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
  std::string start = "feasible";
  std::string out;
  std::optional<double> initial_step;
  std::optional<double> sigma_tol;
  double feasibility_tol = 0.0;
  std::optional<double> xtol_rel;
  std::optional<double> ftol_rel;
  double rel_tol = 1e-4;
  bool no_progress = false;
  bool json = false;
};

// What a run optimizes: a fresh Problem instance, the start point, its label and, for known
// problems, the optimum.
struct ProblemChoice {
  std::unique_ptr<optim::Problem> problem;
  Vec x0;
  std::string set;
  std::optional<double> f_opt;
};

ProblemChoice MakeProblemChoice(const OptimizeOptions& o) {
  if (!o.config.empty()) {
    if (o.set.empty()) Fail({"", 0, "--set"}, "required with --config (an initial set: r_all...)");
    // Loaded once (retargeting and ProMP fits), then one Problem (work memory) per run.
    static std::unique_ptr<bench::ProblemSource> source;
    if (!source) source = bench::LoadLiftBoxSource(o.config, nullptr);
    ProblemChoice c;
    c.problem = source->MakeProblem(o.set);
    c.x0 = source->StartPoint(o.set);
    c.set = o.set;
    return c;
  }
  auto p = optim::MakeTestProblem(o.problem);
  ProblemChoice c;
  if (o.start == "feasible") {
    c.x0 = p->x_feasible();
  } else if (o.start == "infeasible") {
    if (p->x_infeasible().size() == 0)
      Fail({"", 0, "--start"}, "problem '{}' has bounds only: no infeasible start point",
           o.problem);
    c.x0 = p->x_infeasible();
  } else {
    Fail({"", 0, "--start"}, "expected feasible or infeasible, got '{}'", o.start);
  }
  c.set = o.start + "_start";
  c.f_opt = p->f_opt();
  c.problem = std::move(p);
  return c;
}

// Single-line progress bar on a terminal: evaluations done, best feasible f, ETA.
class ProgressBar {
 public:
  ProgressBar(bool enabled, long long total) : enabled_(enabled), total_(total) {}

  void Update(long long done, const std::string& label, bool any_feasible, double best) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double frac = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar += std::string(width - filled, '.');
    const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    std::fprintf(stderr, "\r[%s] %lld/%lld %s  best %s  elapsed %s  ETA %s   ", bar.c_str(), done,
                 total_, label.c_str(), any_feasible ? fmt::format("{:.6g}", best).c_str() : "-",
                 Duration(elapsed).c_str(), Duration(eta).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  void Finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  static std::string Duration(double s) {
    const long t = static_cast<long>(s + 0.5);
    return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                     : fmt::format("{}:{:02}", t / 60, t % 60);
  }

  bool enabled_;
  long long total_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

optim::RunSpec MakeSpec(const OptimizeOptions& o, const ProblemChoice& c, std::uint64_t seed) {
  optim::RunSpec spec;
  spec.algorithm = o.algorithm;
  spec.x0 = c.x0;
  spec.set = c.set;
  spec.options.budget = o.budget;
  spec.options.seed = seed;
  spec.options.initial_step = o.initial_step;
  if (o.sigma_tol) spec.options.sigma_tolerance = *o.sigma_tol;
  spec.options.feasibility_tolerance = o.feasibility_tol;
  spec.options.xtol_rel = o.xtol_rel;
  spec.options.ftol_rel = o.ftol_rel;
  return spec;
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

void Run(const OptimizeOptions& o) {
  if (o.problem.empty() == o.config.empty())
    Fail({"", 0, "--problem"},
         "give either --problem (a known test problem, e.g. g06) or --config with --set");
  (void)optim::MakeOptimizer(o.algorithm);  // unknown names fail before any work
  if (o.runs < 1) Fail({"", 0, "--runs"}, "expected at least 1, got {}", o.runs);
  ProgressBar bar(!o.no_progress && isatty(fileno(stderr)),
                  static_cast<long long>(o.runs) * o.budget);
  std::vector<optim::RunRecord> runs;
  std::optional<double> f_opt;
  nlohmann::json per_run = nlohmann::json::array();
  for (int k = 0; k < o.runs; ++k) {
    ProblemChoice c = MakeProblemChoice(o);
    f_opt = c.f_opt;
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
    optim::RunSpec spec = MakeSpec(o, c, seed);
    const long long before = static_cast<long long>(k) * o.budget;
    const std::string label = o.runs > 1 ? fmt::format("(run {}/{})", k + 1, o.runs) : "evals";
    spec.options.on_evaluation = [&](const optim::HistoryEntry& e, int) {
      bar.Update(before + e.index + 1, label, e.any_feasible, e.best_feasible_f);
    };
    optim::RunRecord run = optim::RunOptimizer(*c.problem, spec);
    if (run.result.status == optim::Status::kInvalidProblem) {
      bar.Finish();
      Fail({"", 0, "--problem"}, "{}", run.result.reason);
    }
    std::optional<int> evals_to_opt;
    if (f_opt)
      if (const int idx = run.history.FirstIndexWithin(*f_opt, o.rel_tol); idx >= 0)
        evals_to_opt = idx + 1;
    nlohmann::json j = optim::ResultJson(*c.problem, spec, run);
    j["evaluations_to_optimum"] = evals_to_opt ? nlohmann::json(*evals_to_opt) : nullptr;
    if (!o.out.empty()) {
      const fs::path dir =
          o.runs > 1 ? fs::path(o.out) / fmt::format("seed_{}", seed) : fs::path(o.out);
      optim::WriteRunFiles(dir, *c.problem, spec, run);
    }
    if (o.runs == 1) {
      bar.Finish();
      if (o.json) {
        if (!o.out.empty()) j["out"] = o.out;
        PrintJson(j);
      } else {
        PrintResult(*c.problem, spec, run, evals_to_opt, o.rel_tol);
        if (!o.out.empty())
          std::cout << fmt::format("  wrote {}/result.json and {}/history.csv\n", o.out, o.out);
      }
      return;
    }
    per_run.push_back(j);
    runs.push_back(std::move(run));
  }
  bar.Finish();

  const optim::RunsSummary s = optim::SummarizeRuns(runs, f_opt.value_or(0.0), o.rel_tol);
  nlohmann::json summary = {
      {"problem", o.problem},
      {"algorithm", runs.front().result.algorithm},
      {"start", o.start},
      {"budget", o.budget},
      {"seeds", {o.seed, o.seed + static_cast<std::uint64_t>(o.runs) - 1}},
      {"rel_tol", o.rel_tol},
      {"f_opt", f_opt ? nlohmann::json(*f_opt) : nullptr},
      {"runs", s.runs},
      {"successes", s.successes},
      {"success_rate", static_cast<double>(s.successes) / s.runs},
      {"median_evaluations_to_optimum",
       s.median_evaluations ? nlohmann::json(*s.median_evaluations) : nullptr},
      {"feasible_runs", s.feasible_runs},
      {"median_final_f", s.feasible_runs ? nlohmann::json(s.median_final_f) : nullptr}};
  if (!o.out.empty()) {
    nlohmann::json file = summary;
    file["runs_detail"] = per_run;
    const fs::path path = fs::path(o.out) / "summary.json";
    std::ofstream(path) << file.dump(2) << "\n";
    summary["out"] = o.out;
  }
  if (o.json) {
    PrintJson(summary);
    return;
  }
  std::cout << fmt::format("{} / {} ({} start), budget {}, seeds {}..{}\n", o.problem,
                           runs.front().result.algorithm, o.start, o.budget, o.seed,
                           o.seed + static_cast<std::uint64_t>(o.runs) - 1);
  std::cout << fmt::format("  success (F* within {:g} of {}): {}/{} = {:.0f}%\n", o.rel_tol,
                           f_opt ? Fmt(*f_opt) : "?", s.successes, s.runs,
                           100.0 * s.successes / s.runs);
  std::cout << fmt::format(
      "  median evaluations to the optimum: {}\n",
      s.median_evaluations ? fmt::format("{:g}", *s.median_evaluations) : "- (no run got there)");
  std::cout << fmt::format("  median final F*: {} ({} of {} runs feasible)\n",
                           s.feasible_runs ? Fmt(s.median_final_f) : "-", s.feasible_runs, s.runs);
  if (!o.out.empty()) std::cout << fmt::format("  wrote {}/summary.json and seed_*/\n", o.out);
}

void AddOptimizeCommand(CLI::App& root) {
  auto o = std::make_shared<OptimizeOptions>();
  std::string known;
  for (const auto& n : optim::TestProblemNames()) known += (known.empty() ? "" : ", ") + n;
  std::string algos;
  for (const auto& n : optim::AlgorithmNames()) algos += (algos.empty() ? "" : ", ") + n;
  CLI::App* cmd = root.add_subcommand(
      "optimize", "Minimize a constrained problem with the (1+1)-CMA-ES or an NLopt algorithm");
  cmd->add_option("--problem", o->problem, "known test problem: " + known);
  cmd->add_option("--config", o->config, "lift-box experiment (configs/lift_box.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->set, "initial set of --config (r1, r_all, all, ...)");
  cmd->add_option("--algorithm", o->algorithm, algos + ", or an NLopt name (e.g. LN_COBYLA)");
  cmd->add_option("--budget", o->budget, "evaluations K (the start point included)")
      ->check(IntegerIn(1, kMaxBudget));
  cmd->add_option("--seed", o->seed, "seed (first seed with --runs)");
  cmd->add_option("--runs", o->runs, "number of seeds: seed, seed+1, ...")
      ->check(IntegerIn(1, kMaxRuns));
  cmd->add_option("--start", o->start, "feasible (default) or infeasible start point");
  cmd->add_option("--out", o->out, "folder for result.json and history.csv");
  cmd->add_option("--initial-step", o->initial_step,
                  "initial step relative to each bound range (CMA-ES sigma_0, default 0.1; "
                  "NLopt default otherwise)")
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
  cmd->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  cmd->add_flag("--json", o->json, "print one JSON object on stdout");
  cmd->callback([o] { Run(*o); });
}

WBMO_REGISTER_COMMAND(optimize, AddOptimizeCommand);

}  // namespace
}  // namespace wbmo::app
