// `wbmo physics profile|compare`: where MuJoCo spends a roll-out's physics, and whether other
// physics settings (a config's rollout.physics, sim/physics.h) give the same answers as a
// reference for less time.
//
//   wbmo physics profile --config configs/lift_box.yaml --set all [--weights w.json] [--json]
//     one roll-out with MuJoCo's stage timers on: per stage (mjtTimer) the calls, total ms,
//     us per physics step and share of the step; contacts, constraint rows and solver
//     iterations per step (mean, max), steps stopped at the iteration limit.
//   wbmo physics compare --config candidate.yaml [--reference configs/reference_physics.yaml]
//                        [--random 20] [--seed 1] [--random-set all] [--repeats 1]
//                        [--csv table.csv] [--json]
//     every initial set at x0 and --random seeded uniform x (variable bounds) on --random-set,
//     rolled out under both configs interleaved (task/lift_box/physics_compare.h): per case
//     the verdicts, F and its relative difference, the largest waist / CoM / hand deviation
//     (mm), the wall times; then the wall-time ratio and PASS/FAIL against the criteria
//     (every verdict identical, F within 0.5 %, trajectories within 2 mm).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/common/data_dir.h"
#include "wbmo/common/json.h"
#include "wbmo/common/table.h"
#include "wbmo/sim/physics.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::app {
namespace {

struct PhysicsCmdOptions {
  std::string config;  // empty: the shipped configs/lift_box.yaml
  std::string reference;
  std::string set = "all";
  std::string weights;
  int random = 20;
  long seed = 1;
  int repeats = 1;
  std::string csv;
  bool json = false;
};

std::filesystem::path ConfigOrShipped(const std::string& file, const char* shipped) {
  return file.empty() ? DataPath(shipped) : std::filesystem::path(file);
}

// ---- profile ----------------------------------------------------------------------------------

nlohmann::json ProfileJson(const std::string& set, const task::Evaluation& e,
                           const sim::PhysicsProfile& p, const mjModel* m) {
  const double steps = static_cast<double>(std::max(p.steps, 1L));
  nlohmann::json stages = nlohmann::json::array();
  for (int i = 0; i < mjNTIMER; ++i) {
    const mjTimerStat& t = p.timers[static_cast<std::size_t>(i)];
    if (t.number == 0) continue;
    stages.push_back({{"stage", sim::TimerName(i)},
                      {"calls", t.number},
                      {"ms", 1e-3 * t.duration},
                      {"us_per_step", t.duration / steps}});
  }
  return {{"set", set},
          {"physics", sim::DescribePhysics(m)},
          {"outcome", sim::OutcomeName(e.outcome)},
          {"steps", p.steps},
          {"wall_seconds", e.wall_seconds},
          {"stages", stages},
          {"ncon", {{"mean", p.ncon_sum / steps}, {"max", p.ncon_max}}},
          {"nefc", {{"mean", p.nefc_sum / steps}, {"max", p.nefc_max}}},
          {"solver_iter",
           {{"mean", p.iter_sum / steps}, {"max", p.iter_max}, {"at_limit", p.iter_at_limit}}}};
}

void PrintProfile(const nlohmann::json& j) {
  std::cout << fmt::format("physics profile of set {} ({}): {} physics steps, {:.3f} s wall\n",
                           j["set"].get<std::string>(), j["outcome"].get<std::string>(),
                           j["steps"].get<long>(), j["wall_seconds"].get<double>());
  std::cout << "  " << j["physics"].get<std::string>() << "\n";
  // Shares relative to the step timer (mj_step, or mj_step1 + mj_step2).
  double step_us = 0.0;
  for (const auto& s : j["stages"])
    if (s["stage"] == "step") step_us = s["us_per_step"].get<double>();
  std::cout << fmt::format("  {:<16} {:>8} {:>10} {:>9} {:>7}\n", "stage", "calls", "total ms",
                           "us/step", "% step");
  for (const auto& s : j["stages"]) {
    const double us = s["us_per_step"].get<double>();
    std::cout << fmt::format("  {:<16} {:>8} {:>10.2f} {:>9.2f} {:>7}\n",
                             s["stage"].get<std::string>(), s["calls"].get<int>(),
                             s["ms"].get<double>(), us,
                             step_us > 0 ? fmt::format("{:.1f}", 100.0 * us / step_us) : "");
  }
  std::cout << fmt::format("  contacts per step        mean {:6.2f}  max {}\n",
                           j["ncon"]["mean"].get<double>(), j["ncon"]["max"].get<int>());
  std::cout << fmt::format("  constraint rows per step mean {:6.2f}  max {}\n",
                           j["nefc"]["mean"].get<double>(), j["nefc"]["max"].get<int>());
  std::cout << fmt::format("  solver iterations        mean {:6.2f}  max {}  at the limit {}\n",
                           j["solver_iter"]["mean"].get<double>(),
                           j["solver_iter"]["max"].get<int>(),
                           j["solver_iter"]["at_limit"].get<int>());
}

void RunProfile(const PhysicsCmdOptions& o) {
  const auto t = task::LiftBoxTask::Load(ConfigOrShipped(o.config, "configs/lift_box.yaml"));
  const task::InitialSet& set = t->Set(o.set);
  const Vec x = o.weights.empty()
                    ? t->StartPoint(set.name)
                    : ReadNamedValues(LoadJsonFile(o.weights), t->variable_names(), o.weights);
  task::LiftBoxWorker worker(t);
  sim::PhysicsProfile profile;
  worker.set_physics_profile(&profile);
  task::Evaluation e;
  {
    const sim::ScopedStageTimers timers;
    e = worker.Evaluate(set, x);
  }
  const nlohmann::json j = ProfileJson(set.name, e, profile, t->model().mj());
  if (o.json) {
    PrintJson(j);
  } else {
    PrintProfile(j);
  }
}

// ---- compare ----------------------------------------------------------------------------------

std::string Verdict(const task::Evaluation& e) {
  return fmt::format("{}/{}", e.feasible ? "ok" : "infeasible", sim::OutcomeName(e.outcome));
}

Table ComparisonTable(const task::PhysicsComparison& c) {
  Table t;
  t.columns = {"case",      "same_verdict",  "cost_reference", "cost_candidate", "cost_pct",
               "waist_mm",  "com_mm",        "lhand_mm",       "rhand_mm",       "wall_reference",
               "wall_candidate"};
  t.data.resize(static_cast<Eigen::Index>(c.cases.size()), static_cast<Eigen::Index>(t.columns.size()));
  for (std::size_t i = 0; i < c.cases.size(); ++i) {
    const task::CaseComparison& r = c.cases[i];
    const auto k = static_cast<Eigen::Index>(i);
    t.data.row(k) << static_cast<double>(i), r.same_verdict ? 1.0 : 0.0, r.cost_reference,
        r.cost_candidate, r.cost_difference_pct, r.deviation_mm[0], r.deviation_mm[1],
        r.deviation_mm[2], r.deviation_mm[3], r.wall_reference, r.wall_candidate;
    t.SetMeta(fmt::format("case_{}", i), r.label);
  }
  t.SetMeta("wall_ratio", fmt::format("{:.4f}", c.wall_ratio()));
  return t;
}

nlohmann::json ComparisonJson(const task::PhysicsComparison& c, const task::PhysicsCriteria& k,
                              const std::string& physics, const std::string& reference) {
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& r : c.cases) {
    nlohmann::json dev;
    for (std::size_t i = 0; i < task::kComparedPoints.size(); ++i)
      dev[task::kComparedPoints[i]] = r.deviation_mm[i];
    cases.push_back({{"case", r.label},
                     {"verdict_reference", Verdict(r.reference)},
                     {"verdict_candidate", Verdict(r.candidate)},
                     {"same_verdict", r.same_verdict},
                     {"cost_reference", r.cost_reference},
                     {"cost_candidate", r.cost_candidate},
                     {"cost_pct", r.cost_difference_pct},
                     {"deviation_mm", dev},
                     {"wall_reference", r.wall_reference},
                     {"wall_candidate", r.wall_candidate}});
  }
  return {{"physics", physics},
          {"reference_physics", reference},
          {"cases", cases},
          {"wall_ratio", c.wall_ratio()},
          {"max_deviation_mm", c.max_deviation_mm()},
          {"max_cost_pct", c.max_cost_pct()},
          {"verdict_changes", c.verdict_changes()},
          {"passes", c.Passes(k)}};
}

void PrintComparison(const task::PhysicsComparison& c, const task::PhysicsCriteria& k,
                     const std::string& physics, const std::string& reference) {
  std::cout << "candidate: " << physics << "\nreference: " << reference << "\n";
  std::cout << fmt::format("{:<8} {:<24} {:<24} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}\n",
                           "case", "reference", "candidate", "F", "dF %", "waist mm", "CoM mm",
                           "lhand mm", "rhand mm", "wall c/r");
  for (const auto& r : c.cases) {
    std::cout << fmt::format(
        "{:<8} {:<24} {:<24} {:>9.3f} {:>8.4f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>9.3f}{}\n",
        r.label, Verdict(r.reference), Verdict(r.candidate), r.cost_reference,
        r.cost_difference_pct, r.deviation_mm[0], r.deviation_mm[1], r.deviation_mm[2],
        r.deviation_mm[3], r.wall_candidate / r.wall_reference,
        r.same_verdict ? "" : "  VERDICT CHANGED");
  }
  std::cout << fmt::format(
      "wall ratio {:.3f} (candidate {:.2f} s / reference {:.2f} s); max deviation {:.3f} mm "
      "(<= {} mm); max dF {:.4f} % (<= {} %); verdict changes {}: {}\n",
      c.wall_ratio(), c.wall_candidate, c.wall_reference, c.max_deviation_mm(),
      k.max_deviation_mm, c.max_cost_pct(), k.max_cost_pct, c.verdict_changes(),
      c.Passes(k) ? "PASS" : "FAIL");
}

void RunCompare(const PhysicsCmdOptions& o) {
  const auto cand = task::LiftBoxTask::Load(ConfigOrShipped(o.config, "configs/lift_box.yaml"));
  const auto ref =
      task::LiftBoxTask::Load(ConfigOrShipped(o.reference, "configs/reference_physics.yaml"));
  const auto cases =
      task::PhysicsCases(*ref, o.set, o.random, static_cast<std::uint64_t>(o.seed));
  const task::PhysicsComparison c = task::ComparePhysics(*cand, *ref, cases, o.repeats);
  const task::PhysicsCriteria criteria;
  const std::string physics = sim::DescribePhysics(cand->model().mj());
  const std::string reference = sim::DescribePhysics(ref->model().mj());
  if (!o.csv.empty()) WriteCsv(o.csv, ComparisonTable(c));
  if (o.json) {
    PrintJson(ComparisonJson(c, criteria, physics, reference));
  } else {
    PrintComparison(c, criteria, physics, reference);
  }
}

void AddPhysicsCommand(CLI::App& root) {
  auto* physics = root.add_subcommand(
      "physics", "MuJoCo's cost in a roll-out: profile it, compare physics settings");
  physics->require_subcommand(1);
  auto o = std::make_shared<PhysicsCmdOptions>();

  auto* profile = physics->add_subcommand(
      "profile", "one roll-out with MuJoCo's stage timers: time per stage, contacts, iterations");
  profile->add_option("--config", o->config,
                      "experiment config (default: the shipped configs/lift_box.yaml)");
  profile->add_option("--set", o->set, "initial set")->capture_default_str();
  profile->add_option("--weights", o->weights, "JSON file with the optimization vector x");
  profile->add_flag("--json", o->json, "print one JSON object");
  profile->callback([o] { RunProfile(*o); });

  auto* compare = physics->add_subcommand(
      "compare", "a config's physics against a reference: verdicts, F, trajectories, wall time");
  compare->add_option("--config", o->config,
                      "candidate config (default: the shipped configs/lift_box.yaml)");
  compare->add_option("--reference", o->reference,
                      "reference config (default: the shipped configs/reference_physics.yaml)");
  compare->add_option("--random", o->random, "random weight vectors besides the initial sets")
      ->check(IntegerIn(0, 100000))
      ->capture_default_str();
  compare->add_option("--seed", o->seed, "seed of the random weight vectors")
      ->check(IntegerIn(0, 2147483647))
      ->capture_default_str();
  compare->add_option("--random-set", o->set, "the set the random weight vectors are applied to")
      ->capture_default_str();
  compare->add_option("--repeats", o->repeats, "roll-outs per case and config (timing)")
      ->check(IntegerIn(1, 1000))
      ->capture_default_str();
  compare->add_option("--csv", o->csv, "write the per-case table (CSV)");
  compare->add_flag("--json", o->json, "print one JSON object");
  compare->callback([o] { RunCompare(*o); });
}

}  // namespace

WBMO_REGISTER_COMMAND(physics, AddPhysicsCommand);

}  // namespace wbmo::app
