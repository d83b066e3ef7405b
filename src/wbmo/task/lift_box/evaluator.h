// The lift-box task as the optimizers see it (paper Section IV-A): Evaluate(set, x) rolls
// out the set's ProMP with the optimized weights x in MuJoCo and returns the Evaluation: cost
// F (Eq. 13, cost.h), the margins (Eqs. 15-17 and standing, margins.h), the verdict and why.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"
#include "wbmo/sim/rollout.h"
#include "wbmo/task/lift_box/config.h"
#include "wbmo/task/lift_box/initial_sets.h"
#include "wbmo/task/lift_box/log.h"
#include "wbmo/task/lift_box/margins.h"
#include "wbmo/task/lift_box/simulation.h"

namespace wbmo::task {

// How far a roll-out runs (simulation.h, "Verdict only").
enum class EarlyStop {
  kOff,              // to the end (or a fall): every margin graded, for COBYLA and AGS
  kWhenInfeasible,   // also ends once a standing margin is > 0 (sim::Outcome::kStopped): for
                     // callers that need F and the margins only of feasible roll-outs
};

struct Evaluation {
  double cost = 0.0;  // F, Eq. 13
  Vec margins;        // margin_names order, <= 0 feasible
  std::vector<std::string> margin_names;
  bool feasible = false;  // every margin <= 0
  std::string reason;     // "" when feasible; else why not
  sim::Outcome outcome = sim::Outcome::kCompleted;
  int steps = 0;          // control ticks simulated
  int planned_steps = 0;  // N
  int grasp_step = -1;    // tick of the grasp (payload attached), -1 if none
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;

  double margin(std::string_view name) const;  // throws for an unknown name
};

// The one JSON form of an Evaluation (wbmo rollout --json, a campaign's rollouts.json): cost
// (F), feasible, margins (name -> value), reason, outcome, steps, planned_steps, grasp_step,
// sim_seconds, wall_seconds, and the evaluated weights x (variable name -> value).
nlohmann::json EvaluationJson(const Evaluation& e, const std::vector<std::string>& variables,
                              const Vec& x);

// Cost, margins, feasibility and the reason from a finished roll-out log.
Evaluation Summarize(const LiftBoxLog& log, const Eigen::Ref<const Vec>& v,
                     const MarginOptions& options, bool count_limit_torques);


// Everything shared by all evaluations, immutable after construction and safe to read from
// any number of threads: the config, the robot model, the initial sets (Table I).
//
// The optimization vector (Eq. 14) is x = [w_waist_z (n_bf); w_com_x (n_bf)] (config
// `variables`, in order), bounds [0, 1] and [-0.5, 0.5]. An evaluation depends on x AND on
// the initial set: x replaces the set's waist-Z and CoM-X mean weights, the other
// trajectories (the hands) stay at that set's ProMP means (paper Section IV-A).
//
// Building an evaluator (e.g. bench's optim::Problem adapter, one per thread):
//   auto task = LiftBoxTask::Load("configs/lift_box.yaml");       // shared_ptr<const>
//   LiftBoxWorker worker(task);                                    // per thread
//   Vec x0 = task->StartPoint("r_all");
//   Evaluation e = worker.Evaluate("r_all", x0);   // e.cost = f, e.margins = g (<= 0 ok)
// or, from any thread without owning a worker, task->Evaluate("r_all", x) (a pool of
// workers, one per concurrent caller).
class LiftBoxTask {
 public:
  // Loads the config, the robot, retargets the manifest's demonstrations and fits the
  // initial sets. Throws wbmo::Error naming the file and key on any bad input.
  static std::shared_ptr<const LiftBoxTask> Load(const std::filesystem::path& config_file);
  // The same from a loaded config (e.g. bench's campaign loader, which reads the file once).
  static std::shared_ptr<const LiftBoxTask> Load(LiftBoxConfig config);
  // From parts (tests: synthetic sets). `model` must be the config's robot.
  LiftBoxTask(LiftBoxConfig config, std::shared_ptr<const robot::RobotModel> model,
              std::vector<InitialSet> sets);
  ~LiftBoxTask();

  const LiftBoxConfig& config() const { return config_; }
  const robot::RobotModel& model() const { return *model_; }
  std::shared_ptr<const robot::RobotModel> model_ptr() const { return model_; }
  const std::vector<InitialSet>& sets() const { return sets_; }
  std::vector<std::string> SetNames() const;
  const InitialSet& Set(const std::string& name) const;  // throws wbmo::Error listing the sets

  // ---- What an optim::Problem needs ----
  int dimension() const { return static_cast<int>(lower_.size()); }  // 10 for the paper
  const Vec& lower() const { return lower_; }
  const Vec& upper() const { return upper_; }
  // "waist_z[0]" .. "waist_z[4]", "com_x[0]" .. "com_x[4]".
  const std::vector<std::string>& variable_names() const { return variable_names_; }
  const std::vector<std::string>& margin_names() const { return margin_names_; }
  // x0 of a set: its mean weights of the optimized trajectories (not clipped to the bounds;
  // the bench decides what to do with a start outside them).
  Vec StartPoint(const std::string& set) const;
  // The full ProMP weight vector (K) of `set` with x in place of the optimized weights.
  Vec FullWeights(const InitialSet& set, const Eigen::Ref<const Vec>& x) const;
  // The same into *w (no allocation when w already has size K).
  void FullWeights(const InitialSet& set, const Eigen::Ref<const Vec>& x, Vec* w) const;
  // v_i of Eq. 13 per joint (robot joints order).
  const Vec& joint_weights() const { return v_; }
  const MarginOptions& margin_options() const { return margin_options_; }
  // The recordings the manifest names (resolved paths, sorted; empty for a task built from
  // parts), for fingerprints.
  const std::vector<std::filesystem::path>& demonstration_files() const {
    return demonstration_files_;
  }
  // The roll-out channels (task axis <- trajectory index) of the config.
  const std::vector<Channel>& channels() const { return channels_; }

  // Thread-safe evaluation through a pool of workers (created on demand, one per concurrent
  // caller, reused). Deterministic: the result does not depend on which worker runs it.
  Evaluation Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x,
                      LiftBoxLog* log = nullptr, EarlyStop early_stop = EarlyStop::kOff) const;

 private:
  struct Pool;
  LiftBoxConfig config_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::vector<InitialSet> sets_;
  Vec lower_, upper_, v_;
  std::vector<std::string> variable_names_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> blocks_;  // (offset in K, length)
  std::vector<Channel> channels_;
  MarginOptions margin_options_;
  std::vector<std::string> margin_names_;
  std::vector<std::filesystem::path> demonstration_files_;
  std::unique_ptr<Pool> pool_;
};

// One thread's evaluator: owns a sim::Rollout (its mjData and controller), the task's
// references and observer (simulation.h) and the log. Not thread-safe; create one per
// thread. After the first call Evaluate reuses the log and the simulation memory; only the
// controller is rebuilt per roll-out (sim::Rollout).
class LiftBoxWorker {
 public:
  explicit LiftBoxWorker(std::shared_ptr<const LiftBoxTask> task);
  // Without ownership: `task` must outlive the worker (LiftBoxTask's own pool).
  explicit LiftBoxWorker(const LiftBoxTask* task);
  ~LiftBoxWorker();

  // Rolls out `set` with optimized weights x (size dimension(), any values: bounds are the
  // optimizer's business) and evaluates the log: cost, margins, feasibility, reason.
  Evaluation Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x,
                      EarlyStop early_stop = EarlyStop::kOff);
  Evaluation Evaluate(const InitialSet& set, const Eigen::Ref<const Vec>& x,
                      EarlyStop early_stop = EarlyStop::kOff);
  // The log of the last Evaluate.
  const LiftBoxLog& log() const { return log_; }
  // Counts the physics of the following Evaluates into *profile (sim::Rollout::set_profile).
  void set_physics_profile(sim::PhysicsProfile* profile) { rollout_->set_profile(profile); }

 private:
  std::shared_ptr<const LiftBoxTask> keep_;
  const LiftBoxTask* task_;
  std::unique_ptr<sim::Rollout> rollout_;
  std::unique_ptr<BodyPointMeter> meter_;
  std::unique_ptr<LiftBoxReferences> references_;
  std::unique_ptr<LiftBoxObserver> observer_;
  LiftBoxLog log_;
  Vec w_;
};

}  // namespace wbmo::task
