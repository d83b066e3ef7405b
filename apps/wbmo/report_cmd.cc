// wbmo report: the results page of a benchmark campaign, one self-contained report.html.
//   wbmo report results/full [--ablation results/ablation] [--out report.html]
// The page (scripts/plot/report.py) holds Table II, the initial roll-outs, the figures (SVG
// inlined; run `wbmo plot` first), the videos (linked), the ablation table, the config, its
// fingerprint and the versions, and every unit with its convergence curve on demand.
#include <filesystem>
#include <string>
#include <vector>

#include "command.h"
#include "wbmo/common/error.h"

namespace wbmo::app {
namespace {

struct ReportOptions {
  std::string results;
  std::string ablation;
  std::string out;
};

void AddReportCommand(CLI::App& root) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = root.add_subcommand(
      "report", "Write the campaign's results page, one self-contained <folder>/report.html");
  cmd->add_option("results", o->results, "results folder of `wbmo benchmark`")->required();
  cmd->add_option("--ablation", o->ablation,
                  "ablation folder (default: <results>/../ablation when it exists)");
  cmd->add_option("--out", o->out, "output file (default: <results>/report.html)");
  cmd->callback([o] {
    const std::filesystem::path file = std::filesystem::path(o->results) / "results.json";
    if (!std::filesystem::exists(file))
      Fail({file.string(), 0, ""}, "no results.json here: run `wbmo benchmark --out {}` first",
           o->results);
    if (!o->ablation.empty() && !std::filesystem::is_directory(o->ablation))
      Fail({"", 0, "--ablation"}, "'{}' is not a folder", o->ablation);
    std::vector<std::string> args = {o->results};
    if (!o->ablation.empty()) args.insert(args.end(), {"--ablation", o->ablation});
    if (!o->out.empty()) args.insert(args.end(), {"--out", o->out});
    RunPlotScript("report.py", args);
  });
}

WBMO_REGISTER_COMMAND(report, AddReportCommand);

}  // namespace
}  // namespace wbmo::app
