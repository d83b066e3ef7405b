// wbmo retarget: human lift windows -> robot Cartesian trajectories (paper Eq. 10).
//   wbmo retarget <file> --robot <robot> [--window auto|auto@T|T0:T1] [--out demo.csv]
//                 [--plot demo.png] [--samples N] [--roles roles.yaml]
//                 [--max-foot-motion m] [--json]
//   wbmo retarget --manifest data/demos/manifest.yaml --robot models/icub
//                 [--out-dir dir] [--plot-dir dir] [--json]
// With several lifts selected from one file, --out demo.csv writes demo-1.csv, demo-2.csv, ...
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/reader.h"
#include "wbmo/retarget/manifest.h"
#include "wbmo/retarget/retarget.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::app {
namespace {

namespace fs = std::filesystem;

struct RetargetCliOptions {
  std::string input;
  std::string manifest;
  std::string robot;
  std::string window = "auto";
  std::string out;
  std::string out_dir;
  std::string plot;
  std::string plot_dir;
  std::string roles;
  int samples = 100;
  double max_foot_motion = mocap::LiftOptions{}.max_foot_motion;
  bool json = false;
};

fs::path Numbered(const fs::path& file, std::size_t k, std::size_t n) {
  if (n <= 1) return file;
  return file.parent_path() /
         fmt::format("{}-{}{}", file.stem().string(), k + 1, file.extension().string());
}

void Plot(const retarget::Demonstration& d, const fs::path& csv, const fs::path& png) {
  (void)d;
  RunPlotScript("demo.py", {csv.string(), png.string()});
}

nlohmann::json ToJson(const retarget::Demonstration& d, const std::string& out,
                      const std::string& plot) {
  return {{"id", d.id},
          {"source", d.source},
          {"group", d.group},
          {"window", {d.t0, d.t1}},
          {"duration", d.duration},
          {"picking_hand", d.picking_hand},
          {"com_source", d.com_source},
          {"samples", d.samples()},
          {"ratios", d.ratio},
          {"chains", d.chains},
          {"human_length", d.human_length},
          {"robot_length", d.robot_length},
          {"out", out},
          {"plot", plot}};
}

void Print(const retarget::Demonstration& d, const std::string& out, const std::string& plot) {
  std::cout << fmt::format(
      "{} ({}{}): window {:.3f}-{:.3f} s ({:.3f} s), picking hand {}, CoM {}\n", d.id, d.source,
      d.group.empty() ? "" : ", " + d.group, d.t0, d.t1, d.duration, d.picking_hand, d.com_source);
  for (const auto& [chain, k] : d.ratio) {
    if (!d.human_length.count(chain)) continue;
    std::cout << fmt::format("  chain {:<6} human {:.4f} m  robot {:.4f} m  ratio {:.4f}\n", chain,
                             d.human_length.at(chain), d.robot_length.at(chain), k);
  }
  for (const auto& [q, chains] : d.chains)
    std::cout << fmt::format("  {:<6} <- {:<10} k = {:.4f}\n", q, chains, d.ratio.at(q));
  if (!out.empty()) std::cout << "  wrote " << out << "\n";
  if (!plot.empty()) std::cout << "  plot  " << plot << "\n";
}

void Emit(const std::vector<retarget::Demonstration>& demos, const std::vector<std::string>& outs,
          const std::vector<std::string>& plots, bool json) {
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < demos.size(); ++k)
      list.push_back(ToJson(demos[k], outs[k], plots[k]));
    PrintJson({{"demonstrations", list}});
    return;
  }
  for (std::size_t k = 0; k < demos.size(); ++k) Print(demos[k], outs[k], plots[k]);
}

// Writes the CSV (always, to a temporary file when only a plot is wanted) and the plot.
void Save(const retarget::Demonstration& d, const fs::path& csv, const fs::path& png,
          std::string* out, std::string* plot) {
  if (!csv.empty()) {
    retarget::SaveDemonstration(csv, d);
    *out = csv.string();
  }
  if (png.empty()) return;
  if (png.has_parent_path()) fs::create_directories(png.parent_path());
  if (csv.empty()) {  // the plot script reads a CSV: write a temporary one
    const fs::path tmp =
        fs::temp_directory_path() / fmt::format("wbmo_retarget_{}_{}.csv", ::getpid(), d.id);
    retarget::SaveDemonstration(tmp, d);
    Plot(d, tmp, png);
    fs::remove(tmp);
  } else {
    Plot(d, csv, png);
  }
  *plot = png.string();
}

void Run(const RetargetCliOptions& o) {
  if (o.input.empty() == o.manifest.empty())
    throw Error("give either a recording file or --manifest (not both)");
  const auto model = robot::RobotModel::Load(o.robot);
  const retarget::RobotTargets robot = retarget::RobotTargetsOf(model);
  retarget::RetargetOptions ro;
  ro.samples = o.samples;
  std::vector<retarget::Demonstration> demos;
  std::vector<std::string> outs, plots;

  if (!o.manifest.empty()) {
    const retarget::Manifest m = retarget::LoadManifest(o.manifest);
    for (const auto& e : m.entries) {
      demos.push_back(retarget::MakeDemonstration(e, robot, ro));
      std::string out, plot;
      const fs::path csv = o.out_dir.empty() ? fs::path() : fs::path(o.out_dir) / (e.id + ".csv");
      const fs::path png = o.plot_dir.empty() ? fs::path() : fs::path(o.plot_dir) / (e.id + ".png");
      Save(demos.back(), csv, png, &out, &plot);
      outs.push_back(out);
      plots.push_back(plot);
    }
    Emit(demos, outs, plots, o.json);
    return;
  }

  const mocap::Recording rec = mocap::ReadRecording(o.input);
  const mocap::SkeletonRoles roles =
      o.roles.empty() ? mocap::DefaultRoles(rec) : mocap::LoadRoles(rec, o.roles);
  const ErrorContext where{"", 0, "--window"};
  mocap::LiftOptions lift;
  lift.max_foot_motion = o.max_foot_motion;
  const auto lifts =
      mocap::SelectLifts(rec, roles, mocap::ParseWindowSpec(o.window, where), lift, where);
  for (std::size_t k = 0; k < lifts.size(); ++k) {
    demos.push_back(retarget::Retarget(rec, roles, lifts[k], robot, ro));
    if (lifts.size() > 1) demos.back().id += fmt::format("-{}", k + 1);
    std::string out, plot;
    Save(demos.back(), o.out.empty() ? fs::path() : Numbered(o.out, k, lifts.size()),
         o.plot.empty() ? fs::path() : Numbered(o.plot, k, lifts.size()), &out, &plot);
    outs.push_back(out);
    plots.push_back(plot);
  }
  Emit(demos, outs, plots, o.json);
}

void AddRetargetCommand(CLI::App& root) {
  auto o = std::make_shared<RetargetCliOptions>();
  auto* cmd = root.add_subcommand(
      "retarget", "Retarget human lift windows to a robot by limb ratios (paper Eq. 10)");
  cmd->add_option("file", o->input, "recording (.mvnx or .bvh)")->check(CLI::ExistingFile);
  cmd->add_option("--manifest", o->manifest,
                  "retarget every entry of a manifest (data/demos/manifest.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--robot", o->robot, "robot folder or its robot.yaml")->required();
  cmd->add_option("--window", o->window, "auto | auto@T | T0:T1 (seconds)")->capture_default_str();
  cmd->add_option("--out", o->out, "demonstration CSV");
  cmd->add_option("--out-dir", o->out_dir, "with --manifest: folder for <id>.csv");
  cmd->add_option("--plot", o->plot, "PNG: human and robot trajectories over the phase");
  cmd->add_option("--plot-dir", o->plot_dir, "with --manifest: folder for <id>.png");
  cmd->add_option("--roles", o->roles, "skeleton roles YAML (default: by skeleton)");
  cmd->add_option("--samples", o->samples, "phase samples N")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  cmd->add_option("--max-foot-motion", o->max_foot_motion,
                  "m: a foot relocated further than this is a step (window rejected)")
      ->check(CLI::Range(0.001, 0.5))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o] { Run(*o); });
}

}  // namespace

WBMO_REGISTER_COMMAND(retarget, AddRetargetCommand);

}  // namespace wbmo::app
