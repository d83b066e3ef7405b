// The lift-box task (paper Section IV-A): experiment config, cost F (Eq. 13), graded
// constraint margins (Eqs. 15-17 and standing), and Evaluate(weights) -> Evaluation, the
// function the optimizers call.
//
// Margins (g <= 0 is feasible; graded, never 0/1 flags, because COBYLA builds linear models
// of them and the (1+1)-CMA-ES averages their constraint vectors). Computed from the MEASURED
// state of the roll-out log, rows k = 0 .. steps-1; N = planned ticks, lost = (N - steps) / N.
// Standing, directional (MarginOptions::directional, the default): one margin per way of
// falling, so that falling forwards and falling backwards are separate constraints:
//   front, back, left, right = max_k of the CoM's overshoot beyond the support polygon's
//             extent on that side (sim::SupportState::overshoot, m; < 0 inside; a lost
//             polygon counts 1 m). Within the polygon's bounding box rather than the polygon:
//             the double-support polygon of parallel soles is nearly that box.
//   height  = min_waist_height - min_k Z_waist (m)
//   contact = max_k (longest time a foot has been off the floor) - max_foot_air_time (s)
//   posture = max_k waist tilt - max_waist_tilt (rad), only with the optional posture limit
// A fall adds fall_penalty * lost to max(margin, 0) of the margin of its cause (support: the
// worst side), so a fall is always infeasible and an earlier fall is worse.
// Standing, combined (the earlier model, for the ablation): one margin
//   stand   = max_k d_k, d_k = signed distance of the CoM projection to the support polygon's
//             edge (> 0 outside); after a fall max(stand, 0) + fall_penalty * lost.
// Then, in both forms:
//   grasp   = min_k c_k, c_k = max over hands of max(x_min - X, Z - z_max) (Eqs. 15-16,
//             sim::GraspViolation): < 0 iff both hands were in the box region at some tick.
//   return  = z_min - max_{k >= k*} min(Z_lhand, Z_rhand) (Eq. 17), k* = the tick of the
//             grasp (the first k with c_k < 0, when the payload was attached) or, if the
//             grasp never held, the best grasp tick argmin_k c_k.
//   qp      = lost in (0, 1] when the roll-out was aborted by a QP failure or a simulation
//             instability, -1 otherwise.
// An empty log (fall during the settle period) gives fall_penalty on every standing margin and
// 1 on grasp, return and qp.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wbmo/common/error.h"
#include "wbmo/common/types.h"
#include "wbmo/common/yaml.h"
#include "wbmo/control/controller.h"
#include "wbmo/promp/promp.h"
#include "wbmo/retarget/retarget.h"
#include "wbmo/sim/log.h"
#include "wbmo/sim/payload.h"
#include "wbmo/sim/rollout.h"

namespace wbmo::task {

// ---- Config ---------------------------------------------------------------------------------

// The optimized weights of one trajectory (paper Eq. 14): all n_bf weights, each in
// [lower, upper].
struct Variable {
  std::string trajectory;
  double lower = 0.0;
  double upper = 0.0;
};

struct LiftBoxConfig {
  std::filesystem::path file;             // the config file (errors and relative paths)
  std::filesystem::path robot;            // robot.yaml or its folder
  std::filesystem::path manifest;         // demonstrations manifest
  retarget::RetargetOptions retargeting;  // Eq. 10 options (samples, chains per quantity)
  promp::FitOptions promp;                // n_bf, width, ridge, covariance prior
  // ProMP trajectories in order, and the task axes each drives (Eqs. 11-12: hand_x and
  // hand_z drive both hands).
  std::vector<std::string> trajectories;
  struct ChannelSpec {
    std::string task;
    int axis = 0;
    std::string trajectory;
  };
  std::vector<ChannelSpec> channels;
  std::vector<Variable> variables;       // Eq. 14, in order: x = [w_waist_z; w_com_x]
  control::ControllerConfig controller;  // stack (Eq. 4), tasks, gains, control period
  double physics_dt = 0.001;             // s, must equal the model's timestep
  sim::RolloutOptions rollout;           // periods, duration, grasp region, payload, fall criteria
  double return_z_min = 0.40;            // Eq. 17, m
  double fall_penalty = 0.1;             // m of the stand margin per whole roll-out lost to a fall
  std::map<std::string, double> group_weights;  // v_i of Eq. 13 per joint group
  double default_weight = 1.0;                  // v_i of joints in no weighted group
  bool count_limit_torques = true;  // Eq. 13's tau includes the joint-limit constraint torques
  bool directional_margins = true;  // standing margins per side (header comment) or one
  // A variant's `overrides:` (dotted key -> value, applied to the base), as YAML text, for
  // the fingerprint and the reports; empty for a whole experiment.
  std::string overrides;
  // Combined initial sets in config order: name -> manifest groups.
  std::vector<std::pair<std::string, std::vector<std::string>>> combined_sets;
  bool single_demo_sets = true;  // every demonstration is also a set (its id)
  YAML::Node optimization;       // campaign section (algorithms, budgets, seeds): bench::
  // Where keys were, for errors found later (e.g. physics_dt vs the model): key -> context.
  std::map<std::string, ErrorContext> where;

  ErrorContext Where(const std::string& key) const;
};

// Loads and validates configs/lift_box.yaml. Unknown keys and out-of-range values throw
// wbmo::Error naming the file, line and key. The `controller` section is control::'s
// (control::LoadControllerConfig; its control_period is the roll-out's control tick);
// `optimization` is plain data for bench::. A file with a `base: <experiment.yaml>` key holds
// only `optimization`: the base's experiment with other campaign budgets (configs/quick.yaml);
// `file` is then the base's path (the experiment's fingerprint is the base's).
LiftBoxConfig LoadLiftBoxConfig(const std::filesystem::path& file);
LiftBoxConfig ParseLiftBoxConfig(const YamlMap& root);

// ---- Cost (Eq. 13) --------------------------------------------------------------------------

// v_i of Eq. 13 per actuated joint (robot::RobotModel::joints() order) from the config's group
// weights; joints in no weighted group get default_weight. A joint in two groups with
// different weights is an error (naming the cost.weights key).
Vec JointWeights(const LiftBoxConfig& config, const robot::RobotModel& model);

// Eq. 13: F = sum_{k=0}^{N-1} (1/n_j) sum_{i=1}^{n_j} (v_i tau_i(k) / tau_i^max)^2.
// T of the paper = N = log.planned_steps control ticks (task phase + hold, the same for every
// weight vector); tau_i(k) = the joint's actuator torque averaged over the physics steps of
// tick k (N m), tau^max = log.tau_max. A roll-out cut short after log.steps < N ticks (fall,
// QP failure, instability) is padded: each missing tick counts (1/n_j) sum_i v_i^2, the value
// with every joint at its torque limit (the most a tick can cost within the limits), so a
// fall never looks cheap.
// With count_limit_torques, tau_i(k) is the actuator torque plus the torque of MuJoCo's
// joint-limit constraint on the joint (log.tau_limit): a joint resting on its stop carries
// load that a real joint's motor or structure pays for, so it is not free effort.
double EffortCost(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                  bool count_limit_torques);

// ---- Margins --------------------------------------------------------------------------------

struct MarginOptions {
  sim::GraspRegion grasp;           // Eqs. 15-16
  double return_z_min = 0.40;       // Eq. 17
  double fall_penalty = 0.1;        // m
  bool directional = true;          // standing margins per side (header comment)
  double min_waist_height = 0.25;   // m (sim::FallCriteria)
  double max_foot_air_time = 0.10;  // s
  double max_waist_tilt = 0.0;      // rad; > 0: a posture margin
};
MarginOptions MarginOptionsOf(const LiftBoxConfig& config);

// The margin names in Evaluation::margins order: directional "front", "back", "left",
// "right", "height", "contact"[, "posture"], or combined "stand"; then "grasp", "return", "qp".
std::vector<std::string> MarginNames(const MarginOptions& options);

// The margins (MarginNames(options) order) of a roll-out log (header comment).
Vec ComputeMargins(const sim::RolloutLog& log, const MarginOptions& options);

// ---- Evaluation -----------------------------------------------------------------------------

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

// Cost, margins, feasibility and the reason from a finished roll-out log.
Evaluation Summarize(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                     const MarginOptions& options, bool count_limit_torques);

// ---- The task: what the optimizers evaluate ---------------------------------------------------

struct InitialSet;  // initial_sets.h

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
  // The roll-out channels (task axis <- trajectory index) of the config.
  const std::vector<sim::Channel>& channels() const { return channels_; }

  // Thread-safe evaluation through a pool of workers (created on demand, one per concurrent
  // caller, reused). Deterministic: the result does not depend on which worker runs it.
  Evaluation Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x,
                      sim::RolloutLog* log = nullptr) const;

 private:
  struct Pool;
  LiftBoxConfig config_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::vector<InitialSet> sets_;
  Vec lower_, upper_, v_;
  std::vector<std::string> variable_names_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> blocks_;  // (offset in K, length)
  std::vector<sim::Channel> channels_;
  MarginOptions margin_options_;
  std::vector<std::string> margin_names_;
  std::unique_ptr<Pool> pool_;
};

// One thread's evaluator: owns a sim::Rollout (its mjData, controller and log). Not
// thread-safe; create one per thread. After the first call Evaluate reuses the log and the
// simulation memory; only the controller is rebuilt per roll-out (sim::Rollout).
class LiftBoxWorker {
 public:
  explicit LiftBoxWorker(std::shared_ptr<const LiftBoxTask> task);
  // Without ownership: `task` must outlive the worker (LiftBoxTask's own pool).
  explicit LiftBoxWorker(const LiftBoxTask* task);
  ~LiftBoxWorker();

  // Rolls out `set` with optimized weights x (size dimension(), any values: bounds are the
  // optimizer's business) and evaluates the log: cost, margins, feasibility, reason.
  Evaluation Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x);
  Evaluation Evaluate(const InitialSet& set, const Eigen::Ref<const Vec>& x);
  // The log of the last Evaluate.
  const sim::RolloutLog& log() const { return log_; }

 private:
  std::shared_ptr<const LiftBoxTask> keep_;
  const LiftBoxTask* task_;
  std::unique_ptr<sim::Rollout> rollout_;
  sim::RolloutLog log_;
  Vec w_;
};

}  // namespace wbmo::task
