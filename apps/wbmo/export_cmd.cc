// `wbmo export`: the lift-box roll-out of a set (as `wbmo rollout` runs it) written for a robot
// or a viewer: trajectory.csv, trajectory.yaml (trajectory_msgs/JointTrajectory) and
// keyframes.xml (the MJCF with one key per sample) in --out (sim/export.h has the formats).
//
//   wbmo export --config configs/lift_box.yaml --set r_all --out out/r_all
//               [--weights w.json | --from results/full --best] [--rate 50]
//
// Weights: the set's own (its ProMP means), a --weights file (as `wbmo rollout --weights`), or
// the best feasible run of the set in a campaign folder (--from DIR --best, bench/best_run.h).
// --rate: samples per second (default 50 Hz: every 4th tick of the 200 Hz controller, 251
// samples for the 5 s roll-out; the last tick always); --rate 200 keeps every tick.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/bench/best_run.h"
#include "wbmo/common/error.h"
#include "wbmo/common/json.h"
#include "wbmo/sim/export.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::app {
namespace {

struct ExportCliOptions {
  std::string config = "configs/lift_box.yaml";
  std::string set;
  std::string weights;
  std::string from;
  bool best = false;
  std::string out;
  double rate = 50.0;
};

// The weights to roll out and where they come from (for the files' metadata).
struct Weights {
  Vec x;
  std::string source;
  std::string unit;         // --from: the chosen unit's id
  double recorded_f = NAN;  // --from: its F*
};

// Before anything is loaded: which weights the options ask for.
void CheckWeightOptions(const ExportCliOptions& o) {
  if (!o.weights.empty() && !o.from.empty())
    throw Error("--weights and --from are exclusive: give the weights file or the campaign");
  if (!o.from.empty() && !o.best)
    throw Error("--from needs --best (the best feasible run of the set in that campaign)");
  if (o.best && o.from.empty()) throw Error("--best needs --from DIR (a campaign folder)");
}

Weights ChooseWeights(const ExportCliOptions& o, const task::LiftBoxTask& t,
                      const task::InitialSet& set) {
  Weights w;
  if (!o.from.empty()) {
    const bench::BestRun best = bench::FindBestRun(o.from, set.name);
    w.x = ReadNamedValues(best.best_weights, t.variable_names(), best.file + ": best_weights");
    w.unit = best.id;
    w.recorded_f = best.f_star;
    w.source =
        fmt::format("{} (best feasible of {} runs of {}, {} feasible: {}, F* = {:.6g})", best.file,
                    best.runs, set.name, best.feasible_runs, best.id, best.f_star);
    return w;
  }
  if (!o.weights.empty()) {
    w.x = ReadNamedValues(LoadJsonFile(o.weights), t.variable_names(), o.weights);
    w.source = o.weights;
    for (int i = 0; i < t.dimension(); ++i)
      if (!(w.x[i] >= t.lower()[i] && w.x[i] <= t.upper()[i]))
        std::cerr << fmt::format(
            "wbmo: warning: {}: {}: {:g} is outside its bounds [{:g}, {:g}] (evaluated as "
            "given)\n",
            o.weights, t.variable_names()[static_cast<std::size_t>(i)], w.x[i], t.lower()[i],
            t.upper()[i]);
    return w;
  }
  w.x = t.StartPoint(set.name);
  w.source = "the set's ProMP mean weights";
  return w;
}

void Run(const ExportCliOptions& o) {
  CheckWeightOptions(o);
  const auto t = task::LiftBoxTask::Load(o.config);
  const task::InitialSet* found = nullptr;
  try {
    found = &t->Set(o.set);
  } catch (const Error& e) {
    throw Error({o.config, 0, "--set"}, e.what());
  }
  const task::InitialSet& set = *found;
  const Weights w = ChooseWeights(o, *t, set);
  sim::MakeExportFolder(o.out);  // before the roll-out

  task::LiftBoxWorker worker(t);
  const task::Evaluation e = worker.Evaluate(set, w.x);
  const task::LiftBoxLog& run = worker.log();

  sim::ExportOptions options;
  options.rate = o.rate;
  const sim::VideoScene scene = task::VideoSceneOf(run, t->model(), t->config().scene);
  if (scene.prop_mocap >= 0 && scene.prop_path != nullptr)
    options.mocap.push_back({scene.prop_mocap, scene.prop_path});
  options.meta = {{"robot", t->model().name()},
                  {"config", o.config},
                  {"set", set.name},
                  {"weights", w.source},
                  {"cost_F", fmt::format("{:.17g}", e.cost)},
                  {"feasible", e.feasible ? "true" : "false"},
                  {"outcome", sim::OutcomeName(e.outcome)}};
  if (!e.reason.empty()) options.meta.emplace_back("reason", e.reason);
  const sim::ExportResult r = sim::ExportMotion(t->model(), run.rollout, o.out, options);
  const sim::ExportedMotion& m = r.motion;

  std::cout << fmt::format("set {}: {}, F = {:.4f}{}\n", set.name,
                           e.feasible ? "FEASIBLE" : "INFEASIBLE", e.cost,
                           e.reason.empty() ? "" : " (" + e.reason + ")");
  std::cout << "  weights: " << w.source << "\n";
  if (!w.unit.empty() && e.cost != w.recorded_f)
    std::cerr << fmt::format(
        "wbmo: warning: the roll-out of {} gives F = {:.17g}, the campaign recorded {:.17g} "
        "(another config or build?)\n",
        w.unit, e.cost, w.recorded_f);
  if (!e.feasible)
    std::cerr << "wbmo: warning: exporting an infeasible roll-out (" << e.reason << ")\n";
  const std::size_t n = m.ticks.size();
  const bool last_added = n >= 2 && m.ticks[n - 1] - m.ticks[n - 2] != m.stride;
  std::cout << fmt::format(
      "  {} samples at {:g} Hz (1 in {} of the {} control ticks{}), t = 0 .. {:g} s, {} joints\n",
      n, m.rate, m.stride, run.rollout.steps, last_added ? ", and the last" : "",
      m.time[m.time.size() - 1], m.joint_names.size());
  if (m.clamped > 0)
    std::cout << fmt::format(
        "  clamped {} positions into their joint range (MuJoCo's soft limits), at most {:.2f} "
        "mrad ({}, t = {:.3f} s)\n",
        m.clamped, 1e3 * m.max_clamp, m.max_clamp_joint, m.max_clamp_time);
  std::cout << fmt::format("  {}  t, base pose, q/dq/tau/tau_limit per joint\n", r.csv.string());
  std::cout << fmt::format("  {}  trajectory_msgs/JointTrajectory, {} points, base_pose\n",
                           r.yaml.string(), m.ticks.size());
  std::cout << fmt::format("  {}  {} with {} keys (reloaded and checked)\n", r.keyframes.string(),
                           t->model().model_file().filename().string(), m.ticks.size());
  std::cout << fmt::format("  view: mujoco-simulate {}\n", r.keyframes.string());
}

void AddExportCommand(CLI::App& root) {
  auto o = std::make_shared<ExportCliOptions>();
  CLI::App* cmd =
      root.add_subcommand("export",
                          "roll out a set and write the motion: trajectory.csv, trajectory.yaml "
                          "(JointTrajectory), keyframes.xml (MJCF with keys)");
  cmd->add_option("--config", o->config, "experiment config")->capture_default_str();
  cmd->add_option("--set", o->set, "initial set (r1, r_all, ...)")->required();
  cmd->add_option("--weights", o->weights, "JSON file with the optimization vector x (Eq. 14)");
  cmd->add_option("--from", o->from, "campaign folder (with --best)");
  cmd->add_flag("--best", o->best, "the best feasible run of the set in --from");
  cmd->add_option("--out", o->out, "output folder (created)")->required();
  cmd->add_option("--rate", o->rate, "samples per second (every control tick at most)")
      ->capture_default_str()
      ->check(NumberIn(0.0, 1e6, /*lo_open=*/true));
  cmd->callback([o] { Run(*o); });
}

}  // namespace

WBMO_REGISTER_COMMAND(export, AddExportCommand);

}  // namespace wbmo::app
