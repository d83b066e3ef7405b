// wbmo benchmark: the paper's benchmark campaign (Table II, Figs. 5-9) in one command.
//   wbmo benchmark --config configs/lift_box.yaml --out results/ [--jobs N]
//                  [--only-sets r1,r_all] [--only-algorithms cobyla,ccmaes]
//                  [--progress auto|bar|plain|none] [--progress-interval S] [--no-plots]
//                  [--no-videos] [--json]
//   mpirun -np 4 wbmo benchmark ...     the same campaign shared among MPI ranks (hosts)
// Rerunning the same command resumes: finished units (out/units/**.json) are kept.
#include <cstdio>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/bench/campaign.h"
#include "wbmo/bench/config.h"
#include "wbmo/bench/mpi_session.h"
#include "wbmo/common/error.h"

namespace wbmo::app {
namespace {

struct BenchmarkOptions {
  std::string config;
  std::string out;
  int jobs = 0;
  std::vector<std::string> only_sets;
  std::vector<std::string> only_algorithms;
  std::string progress = "auto";
  double progress_interval = 30.0;
  bool no_plots = false;
  bool no_videos = false;
  bool json = false;
};

int ProgressCode(const std::string& p) {
  if (p == "auto") return -1;
  if (p == "plain") return 0;
  if (p == "bar") return 1;
  if (p == "none") return -2;
  Fail({"", 0, "--progress"}, "expected auto, bar, plain or none, got '{}'", p);
}

void Run(const BenchmarkOptions& o) {
  bench::MpiSession mpi;
  try {
    bench::LoadedCampaign loaded = bench::LoadCampaign(o.config);
    bench::CampaignOptions co;
    co.out = o.out;
    co.jobs = o.jobs;
    co.only_sets = o.only_sets;
    co.only_algorithms = o.only_algorithms;
    co.config_file = o.config;
    co.versions = {{"wbmo", WBMO_VERSION}};
    co.progress = ProgressCode(o.progress);
    co.progress_interval = o.progress_interval;
    co.videos = !o.no_videos;
    const bench::CampaignOutcome outcome = bench::RunCampaign(*loaded.source, loaded.spec, co);
    if (!outcome.is_root) return;
    if (!o.no_plots) {
      try {
        RunPlotScript("campaign.py", {o.out});
      } catch (const Error& e) {
        std::fprintf(stderr, "wbmo: warning: %s (the results are complete; `wbmo plot %s`)\n",
                     e.what(), o.out.c_str());
      }
    }
    if (o.json) {
      PrintJson({{"out", o.out},
                 {"config_hash", outcome.config_hash},
                 {"units", outcome.units_total},
                 {"units_skipped", outcome.units_skipped},
                 {"units_run", outcome.units_run},
                 {"ranks", mpi.size()},
                 {"jobs", bench::ResolveJobs(o.jobs)},
                 {"wall_seconds", outcome.wall_seconds}});
    } else {
      std::fprintf(stderr,
                   "benchmark: %d units (%d run now, %d finished before) in %.1f s; see %s\n",
                   outcome.units_total, outcome.units_run, outcome.units_skipped,
                   outcome.wall_seconds, (std::filesystem::path(o.out) / "table.md").c_str());
    }
  } catch (const std::exception& e) {
    // Out of memory names the command and what to lower, not only "std::bad_alloc".
    const bool oom = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    const std::string what =
        oom ? fmt::format(
                  "benchmark --config {}: out of memory ({}); lower the campaign's runs "
                  "or budget (optimization.algorithms), or --jobs",
                  o.config, e.what())
            : std::string(e.what());
    // One rank failing must not leave the others waiting for it.
    if (mpi.active() && mpi.size() > 1) {
      std::fprintf(stderr, "wbmo: error (MPI rank %d): %s\n", mpi.rank(), what.c_str());
      std::fflush(stderr);
      mpi.Abort(1);
    }
    if (oom) throw Error(what);
    throw;
  }
}

void AddBenchmarkCommand(CLI::App& root) {
  auto o = std::make_shared<BenchmarkOptions>();
  CLI::App* cmd = root.add_subcommand(
      "benchmark",
      "Run the benchmark campaign (every initial set x algorithm x seed; resumable; threads and "
      "MPI) and write results.json, table.md, table.csv and the figures");
  cmd->add_option("--config", o->config, "experiment config (configs/lift_box.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "results folder (rerun to resume)")->required();
  cmd->add_option("--jobs,-j", o->jobs,
                  "worker threads per process (default: all cores, shared by the MPI ranks of "
                  "a host)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--only-sets", o->only_sets, "run only these initial sets")->delimiter(',');
  cmd->add_option("--only-algorithms", o->only_algorithms, "run only these algorithms")
      ->delimiter(',');
  cmd->add_option("--progress", o->progress, "auto (bar on a terminal), bar, plain, none");
  cmd->add_option("--progress-interval", o->progress_interval,
                  "seconds between plain progress lines")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-plots", o->no_plots, "do not run scripts/plot/campaign.py at the end");
  cmd->add_flag("--no-videos", o->no_videos, "do not render the roll-out videos (MP4)");
  cmd->add_flag("--json", o->json, "print a JSON summary on stdout");
  cmd->callback([o] { Run(*o); });
}

WBMO_REGISTER_COMMAND(benchmark, AddBenchmarkCommand);

}  // namespace
}  // namespace wbmo::app
