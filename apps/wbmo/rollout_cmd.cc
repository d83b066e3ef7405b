// `wbmo rollout`: one lift-box roll-out of an initial set (or of given weights) in MuJoCo with
// the controller in the loop: cost F (Eq. 13), margins (Eqs. 15-17, standing), verdict; and
// optionally its log (CSV), plot (Fig. 9 style) and video (MP4).
//
//   wbmo rollout --config configs/lift_box.yaml --set r_all [--weights w.json]
//                [--log log.csv] [--plot rollout.png] [--video rollout.mp4] [--json]
//   wbmo rollout --config configs/lift_box.yaml --set all-sets [--json]
//
// --weights: the optimization vector x (Eq. 14) as a JSON array of numbers, an object
// {"x": [...]}, or an object mapping every variable name ("waist_z[0]" ...) to its value
// (e.g. the best_weights of a benchmark result, or the "weights" this command prints).
// --json: one object with set, cost, feasible, margins {stand, grasp, return, qp}, reason,
// outcome, steps, planned_steps, grasp_step, sim_seconds, wall_seconds, weights (and video);
// with --set all-sets: {"sets": [one such object per initial set]}.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/common/data_dir.h"
#include "wbmo/common/error.h"
#include "wbmo/common/json.h"
#include "wbmo/common/table.h"
#include "wbmo/sim/render.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::app {
namespace {

struct RolloutOptions {
  std::string config;  // empty: the shipped configs/lift_box.yaml
  std::string set = "r_all";
  std::string weights;
  std::string log;
  std::string plot;
  std::string video;
  bool json = false;
};

// Names of the weights outside the variables' bounds (they are evaluated as given).
std::vector<std::string> OutsideBounds(const Vec& x, const task::LiftBoxTask& t) {
  std::vector<std::string> out;
  for (int i = 0; i < t.dimension(); ++i)
    if (!(x[i] >= t.lower()[i] && x[i] <= t.upper()[i]))
      out.push_back(t.variable_names()[static_cast<std::size_t>(i)]);
  return out;
}

// The largest joint-limit constraint torque of a roll-out (|N m|) and its joint and time.
struct LimitLoad {
  double torque = 0.0;
  std::string joint;
  double time = 0.0;
};
LimitLoad LargestLimitTorque(const sim::RolloutLog& log) {
  LimitLoad out;
  for (int k = 0; k < log.steps; ++k) {
    for (Eigen::Index j = 0; j < log.tau_limit.cols(); ++j) {
      if (std::abs(log.tau_limit(k, j)) > std::abs(out.torque)) {
        out.torque = log.tau_limit(k, j);
        out.joint = log.joint_names[static_cast<std::size_t>(j)];
        out.time = log.time[k];
      }
    }
  }
  return out;
}

// The evaluation's JSON (task::EvaluationJson) with what this command adds: the set, the
// largest joint-limit torque, the weights outside their bounds.
nlohmann::json EvaluationJson(const std::string& set, const task::Evaluation& e,
                              const task::LiftBoxTask& t, const Vec& x,
                              const sim::RolloutLog& log) {
  nlohmann::json j = task::EvaluationJson(e, t.variable_names(), x);
  const LimitLoad limit = LargestLimitTorque(log);
  j["set"] = set;
  j["max_limit_torque"] = {{"torque", limit.torque}, {"joint", limit.joint}, {"time", limit.time}};
  j["weights_outside_bounds"] = OutsideBounds(x, t);
  return j;
}

void PrintEvaluation(const std::string& set, const task::Evaluation& e,
                     const sim::RolloutLog& log) {
  std::cout << fmt::format("set {}: {}\n", set, e.feasible ? "FEASIBLE" : "INFEASIBLE");
  std::cout << fmt::format("  cost F (Eq. 13)  {:.4f}\n", e.cost);
  for (std::size_t i = 0; i < e.margin_names.size(); ++i) {
    const double g = e.margins[static_cast<Eigen::Index>(i)];
    std::cout << fmt::format("  margin {:<8}  {:+.4f}{}\n", e.margin_names[i], g,
                             g > 0 ? "  VIOLATED" : "");
  }
  const LimitLoad limit = LargestLimitTorque(log);
  if (limit.joint.empty()) {
    std::cout << "  joint-limit constraint torque: none (no joint on its stop)\n";
  } else {
    std::cout << fmt::format(
        "  largest joint-limit constraint torque {:+.3f} N m ({}, t = {:.3f} s)\n", limit.torque,
        limit.joint, limit.time);
  }
  const double grasp_t = e.grasp_step >= 0 ? log.time[e.grasp_step] : -1.0;
  std::cout << fmt::format("  outcome {}, {} of {} control ticks, grasp {}\n",
                           sim::OutcomeName(e.outcome), e.steps, e.planned_steps,
                           grasp_t >= 0 ? fmt::format("at t = {:.3f} s", grasp_t) : "never");
  if (!e.reason.empty()) std::cout << "  reason: " << e.reason << "\n";
  std::cout << fmt::format("  simulated {:.3f} s in {:.3f} s wall\n", e.sim_seconds,
                           e.wall_seconds);
}

Table LogWithVerdict(const std::string& set, const task::Evaluation& e,
                     const task::LiftBoxLog& log) {
  Table t = task::LogTable(log);
  t.SetMeta("set", set);
  t.SetMeta("cost", fmt::format("{:.6g}", e.cost));
  t.SetMeta("feasible", e.feasible ? "true" : "false");
  for (std::size_t i = 0; i < e.margin_names.size(); ++i)
    t.SetMeta("margin_" + e.margin_names[i],
              fmt::format("{:.6g}", e.margins[static_cast<Eigen::Index>(i)]));
  if (!e.reason.empty()) t.SetMeta("reason", e.reason);
  return t;
}

void RunAllSets(const task::LiftBoxTask& t, bool json) {
  task::LiftBoxWorker worker(&t);
  nlohmann::json all = nlohmann::json::array();
  if (!json) {
    std::cout << fmt::format("{:<7} {:>10} {:>9}", "set", "verdict", "F");
    for (const auto& name : t.margin_names()) std::cout << fmt::format(" {:>8}", name);
    std::cout << fmt::format(" {:>9}  {}\n", "limit Nm", "why");
  }
  for (const auto& set : t.sets()) {
    const Vec x = t.StartPoint(set.name);
    const task::Evaluation e = worker.Evaluate(set, x);
    all.push_back(EvaluationJson(set.name, e, t, x, worker.log().rollout));
    if (!json) {
      std::cout << fmt::format("{:<7} {:>10} {:>9.3f}", set.name,
                               e.feasible ? "feasible" : "INFEASIBLE", e.cost);
      for (Eigen::Index i = 0; i < e.margins.size(); ++i)
        std::cout << fmt::format(" {:>+8.4f}", e.margins[i]);
      std::cout << fmt::format(" {:>+9.3f}  {}\n", LargestLimitTorque(worker.log().rollout).torque,
                               e.feasible ? "" : e.reason);
    }
  }
  if (json) PrintJson({{"sets", all}});
}

void Run(const RolloutOptions& o) {
  const auto t = task::LiftBoxTask::Load(o.config.empty() ? DataPath("configs/lift_box.yaml")
                                                          : std::filesystem::path(o.config));
  if (o.set == "all-sets") {
    if (!o.weights.empty() || !o.log.empty() || !o.plot.empty() || !o.video.empty())
      throw Error("--set all-sets takes no --weights, --log, --plot or --video");
    RunAllSets(*t, o.json);
    return;
  }
  const task::InitialSet& set = t->Set(o.set);
  const Vec x = o.weights.empty() ? t->StartPoint(set.name) : ReadNamedValues(LoadJsonFile(o.weights), t->variable_names(), o.weights);
  if (!o.weights.empty()) {
    for (int i = 0; i < t->dimension(); ++i)
      if (!(x[i] >= t->lower()[i] && x[i] <= t->upper()[i]))
        std::cerr << fmt::format(
            "wbmo: warning: {}: {}: {:g} is outside its bounds [{:g}, {:g}] (evaluated as "
            "given)\n",
            o.weights, t->variable_names()[static_cast<std::size_t>(i)], x[i], t->lower()[i],
            t->upper()[i]);
  }
  task::LiftBoxWorker worker(t);
  const task::Evaluation e = worker.Evaluate(set, x);
  const task::LiftBoxLog& run = worker.log();
  const sim::RolloutLog& log = run.rollout;

  std::string log_file = o.log;
  if (log_file.empty() && !o.plot.empty()) log_file = o.plot + ".csv";
  if (!log_file.empty()) WriteCsv(log_file, LogWithVerdict(set.name, e, run));
  if (!o.plot.empty()) RunPlotScript("rollout.py", {log_file, o.plot, set.name});
  nlohmann::json out = EvaluationJson(set.name, e, *t, x, log);
  if (!o.video.empty()) {
    const sim::VideoResult v = sim::WriteRolloutVideo(
        t->model(), log, o.video, task::VideoSceneOf(run, t->model(), t->config().scene));
    out["video"] = {{"file", o.video},
                    {"frames", v.frames},
                    {"ms_per_frame", 1e3 * v.seconds_per_frame},
                    {"backend", v.backend}};
  }
  if (o.json) {
    PrintJson(out);
  } else {
    PrintEvaluation(set.name, e, log);
    if (!log_file.empty()) std::cout << "  log: " << log_file << "\n";
    if (!o.plot.empty()) std::cout << "  plot: " << o.plot << "\n";
    if (!o.video.empty())
      std::cout << fmt::format("  video: {} ({} frames, {:.0f} ms/frame, {})\n", o.video,
                               out["video"]["frames"].get<int>(),
                               out["video"]["ms_per_frame"].get<double>(),
                               out["video"]["backend"].get<std::string>());
  }
}

void AddRolloutCommand(CLI::App& root) {
  auto o = std::make_shared<RolloutOptions>();
  CLI::App* cmd = root.add_subcommand(
      "rollout", "simulate the lift-box task for an initial set: cost F, margins, verdict");
  cmd->add_option("--config", o->config,
                  "experiment config (default: the shipped configs/lift_box.yaml)");
  cmd->add_option("--set", o->set, "initial set (r1, r_all, ...) or all-sets")
      ->capture_default_str();
  cmd->add_option("--weights", o->weights, "JSON file with the optimization vector x (Eq. 14)");
  cmd->add_option("--log", o->log, "write the per-tick log (CSV)");
  cmd->add_option("--plot", o->plot, "write references vs achieved and torques (PNG)");
  cmd->add_option("--video", o->video, "write an MP4 of the roll-out (needs ffmpeg)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o] { Run(*o); });
}

}  // namespace

WBMO_REGISTER_COMMAND(rollout, AddRolloutCommand);

}  // namespace wbmo::app
