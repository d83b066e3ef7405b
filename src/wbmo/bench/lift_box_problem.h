// Where the task meets the optimizers: the lift-box roll-out (task::LiftBoxTask) as an
// optim::Problem, and the campaign's ProblemSource over its initial sets (Table I).
//
//   minimize F(x) (Eq. 13)  s.t.  g(x) = margins (stand, grasp, return, qp) <= 0,
//   x = [w_waist_z (5); w_com_x (5)] (Eq. 14) in [0, 1]^5 x [-0.5, 0.5]^5.
// One evaluation = one MuJoCo roll-out of the set's ProMP with x in place of its waist-Z and
// CoM-X mean weights (the hands stay at the set's means). A roll-out whose cost or margins come
// out non-finite is passed on as such (optim counts it as an infeasible evaluation).
//
// Start points: a set's mean weights, clipped to the bounds when a demonstration's ProMP
// lies outside them (reported once on stderr; results.json's initial_weights are the clipped
// ones).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "wbmo/bench/problem_source.h"
#include "wbmo/optim/optimizer.h"
#include "wbmo/sim/log.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::bench {

// The roll-out of one initial set as a Problem. Owns a task::LiftBoxWorker (its own MuJoCo
// data and controller): one instance per thread.
class LiftBoxProblem : public optim::Problem {
 public:
  LiftBoxProblem(std::shared_ptr<const task::LiftBoxTask> task, std::string set);

  std::string name() const override { return "lift_box"; }
  Vec lower() const override { return task_->lower(); }
  Vec upper() const override { return task_->upper(); }
  std::vector<std::string> constraint_names() const override { return task_->margin_names(); }
  std::vector<std::string> variable_names() const override { return task_->variable_names(); }
  // f = F (Eq. 13), g = the four margins (task/lift_box.h). Keeps the task's Evaluation
  // (last()) and the roll-out log (log()).
  optim::Evaluation Evaluate(const Vec& x) override;
  // The same roll-out ended once a standing margin is > 0 (task::EarlyStop::kWhenInfeasible):
  // feasible roll-outs are unchanged.
  optim::Evaluation EvaluateVerdict(const Vec& x) override;

  const std::string& set() const { return set_; }
  const task::Evaluation& last() const { return last_; }
  const task::LiftBoxLog& log() const { return worker_.log(); }

 private:
  optim::Evaluation Evaluate(const Vec& x, task::EarlyStop early_stop);

  std::shared_ptr<const task::LiftBoxTask> task_;
  std::string set_;
  task::LiftBoxWorker worker_;
  task::Evaluation last_;
};

// x0 of a set: its mean weights clipped to the bounds; *clipped (optional) says whether
// clipping changed anything.
Vec LiftBoxStartPoint(const task::LiftBoxTask& task, const std::string& set,
                      bool* clipped = nullptr);

// The campaign over the lift-box task (Table I sets x algorithms x seeds).
class LiftBoxSource : public ProblemSource {
 public:
  explicit LiftBoxSource(std::shared_ptr<const task::LiftBoxTask> task);

  std::string name() const override { return "lift_box"; }
  std::vector<std::string> SetNames() const override { return task_->SetNames(); }
  Vec StartPoint(const std::string& set) const override;
  std::unique_ptr<optim::Problem> MakeProblem(const std::string& set) const override;
  // The config without its optimization section (canonical YAML) and the bytes of the robot
  // model files, the manifest and every demonstration file it names.
  std::string Fingerprint() const override;
  nlohmann::json Versions() const override;  // mujoco
  // Figs. 8-9 data and the videos, for the campaign's trajectory set (default `all`):
  //   trajectories.csv  t (s, task phase) and the optimized references y(t) of the ProMP mean
  //                     (waist_z, com_x): initial:<traj>, <algorithm>:<seed>:<traj> for every
  //                     finished unit of that set with a feasible F*
  //   torques.csv       t and the torques of the hips, torso and shoulders joints,
  //                     initial:<group>:<joint> and optimized:<group>:<joint>, from roll-outs
  //                     re-run with x0 and with the best x of all units of that set
  //   videos/<set>_initial.mp4, videos/<set>_best.mp4   the same two roll-outs (a warning
  //                     when offscreen rendering or ffmpeg is unavailable)
  //   rollouts.json     F, margins, outcome of those two re-runs (a determinism check: the
  //                     re-run F of the best x equals its recorded F*)
  void WriteArtifacts(const nlohmann::json& units, const CampaignSpec& spec,
                      const std::filesystem::path& out, bool videos) const override;

  const task::LiftBoxTask& task() const { return *task_; }
  std::shared_ptr<const task::LiftBoxTask> task_ptr() const { return task_; }

 private:
  std::shared_ptr<const task::LiftBoxTask> task_;
};

}  // namespace wbmo::bench
