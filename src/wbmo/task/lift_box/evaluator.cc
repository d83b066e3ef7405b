#include "wbmo/task/lift_box/evaluator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/common/json.h"
#include "wbmo/retarget/manifest.h"
#include "wbmo/task/lift_box/cost.h"

namespace wbmo::task {

double Evaluation::margin(std::string_view name) const {
  for (std::size_t i = 0; i < margin_names.size(); ++i) {
    if (margin_names[i] == name) return margins[static_cast<Eigen::Index>(i)];
  }
  throw Error(fmt::format("unknown margin '{}'", name));
}

nlohmann::json EvaluationJson(const Evaluation& e, const std::vector<std::string>& variables,
                              const Vec& x) {
  return {{"cost", e.cost},
          {"feasible", e.feasible},
          {"margins", NamedValues(e.margin_names, e.margins)},
          {"reason", e.reason},
          {"outcome", sim::OutcomeName(e.outcome)},
          {"steps", e.steps},
          {"planned_steps", e.planned_steps},
          {"grasp_step", e.grasp_step},
          {"sim_seconds", e.sim_seconds},
          {"wall_seconds", e.wall_seconds},
          {"weights", NamedValues(variables, x)}};
}

namespace {

// What a violated margin means, for the reason text.
std::string MarginMeaning(const std::string& name) {
  static const std::map<std::string, std::string> what = {
      {"stand", "not standing (CoM vs support polygon, fall)"},
      {"front", "CoM beyond the front of the support polygon"},
      {"back", "CoM beyond the back of the support polygon"},
      {"left", "CoM beyond the left of the support polygon"},
      {"right", "CoM beyond the right of the support polygon"},
      {"height", "waist too low (fall)"},
      {"contact", "a foot off the floor or another body on it"},
      {"posture", "waist tilt beyond the posture limit"},
      {"grasp", "grasp region not reached (Eqs. 15-16)"},
      {"return", "hands not raised after the grasp (Eq. 17)"},
      {"qp", "roll-out aborted"}};
  const auto it = what.find(name);
  return it == what.end() ? name : it->second;
}

std::string MarginUnit(const std::string& name) {
  if (name == "qp") return "";
  if (name == "contact") return " s";
  if (name == "posture") return " rad";
  return " m";
}

}  // namespace

Evaluation Summarize(const LiftBoxLog& log, const Eigen::Ref<const Vec>& v,
                     const MarginOptions& options, bool count_limit_torques) {
  Evaluation e;
  e.cost = EffortCost(log.rollout, v, count_limit_torques);
  e.margins = ComputeMargins(log, options);
  e.margin_names = MarginNames(options);
  e.feasible = (e.margins.array() <= 0.0).all() && std::isfinite(e.cost);
  e.outcome = log.rollout.outcome;
  e.steps = log.rollout.steps;
  e.planned_steps = log.rollout.planned_steps;
  e.grasp_step = log.grasp_step;
  e.sim_seconds = log.rollout.sim_seconds;
  e.wall_seconds = log.rollout.wall_seconds;
  if (e.feasible) return e;

  // The reason: the roll-out's own (fall, QP, instability) first, then every failed margin.
  std::string reason = log.rollout.outcome == sim::Outcome::kCompleted ? "" : log.rollout.reason;
  for (std::size_t i = 0; i < e.margin_names.size(); ++i) {
    const std::string& name = e.margin_names[i];
    const double g = e.margins[static_cast<Eigen::Index>(i)];
    if (g <= 0.0) continue;
    if (name == "qp" && !reason.empty()) continue;  // the abort is already the reason
    reason += fmt::format("{}{} (margin {} = {:+.4f}{})", reason.empty() ? "" : "; ",
                          MarginMeaning(name), name, g, MarginUnit(name));
  }
  if (reason.empty()) reason = "cost is not finite";
  e.reason = reason;
  return e;
}

// ---- LiftBoxTask ------------------------------------------------------------------------------

struct LiftBoxTask::Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<LiftBoxWorker>> idle;
};

std::shared_ptr<const LiftBoxTask> LiftBoxTask::Load(const std::filesystem::path& config_file) {
  return Load(LoadLiftBoxConfig(config_file));
}

std::shared_ptr<const LiftBoxTask> LiftBoxTask::Load(LiftBoxConfig config) {
  const sim::PhysicsOptions& physics = config.physics;
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::Load(
      config.robot, [&physics](mjModel* m) { sim::ApplyPhysics(physics, m); }));
  const retarget::Manifest manifest = retarget::LoadManifest(config.manifest);
  std::vector<InitialSet> sets =
      BuildInitialSets(config, LoadDemonstrations(config, manifest, *model));
  auto task =
      std::make_shared<LiftBoxTask>(std::move(config), std::move(model), std::move(sets));
  std::set<std::filesystem::path> files;
  for (const auto& entry : manifest.entries) files.insert(entry.file);
  task->demonstration_files_.assign(files.begin(), files.end());
  return task;
}

LiftBoxTask::LiftBoxTask(LiftBoxConfig config, std::shared_ptr<const robot::RobotModel> model,
                         std::vector<InitialSet> sets)
    : config_(std::move(config)),
      model_(std::move(model)),
      sets_(std::move(sets)),
      pool_(std::make_unique<Pool>()) {
  if (std::abs(model_->timestep() - config_.physics_dt) > 1e-12)
    Fail(config_.Where("rollout.physics_dt"), "{} s differs from the model's timestep {} s ({})",
         config_.physics_dt, model_->timestep(), model_->model_file().string());
  // The box must be a mocap body of the model (the error names the config key).
  try {
    (void)Payload(*model_, config_.scene.payload_mass, config_.scene.payload_body);
  } catch (const Error& e) {
    Fail(config_.Where("payload.body"), "{}", e.what());
  }
  if (sets_.empty()) Fail(config_.Where("sets.combined"), "no initial set");
  const promp::ProMP& first = sets_.front().promp;
  for (const auto& set : sets_) {
    if (set.promp.names() != config_.trajectories || set.promp.num_basis() != config_.promp.n_bf)
      throw Error(
          fmt::format("initial set {}: its ProMP does not have the config's trajectories "
                      "and n_bf",
                      set.name));
  }
  const int n = first.num_basis();
  for (const Variable& var : config_.variables) {
    blocks_.emplace_back(first.WeightOffset(var.trajectory), n);
    for (int i = 0; i < n; ++i) variable_names_.push_back(fmt::format("{}[{}]", var.trajectory, i));
  }
  const auto dim = static_cast<Eigen::Index>(variable_names_.size());
  lower_.resize(dim);
  upper_.resize(dim);
  for (std::size_t b = 0; b < config_.variables.size(); ++b) {
    lower_.segment(static_cast<Eigen::Index>(b) * n, n).setConstant(config_.variables[b].lower);
    upper_.segment(static_cast<Eigen::Index>(b) * n, n).setConstant(config_.variables[b].upper);
  }
  for (const auto& spec : config_.channels)
    channels_.push_back({spec.task, spec.axis, first.TrajectoryIndex(spec.trajectory)});
  v_ = JointWeights(config_, *model_);
  margin_options_ = MarginOptionsOf(config_);
  margin_names_ = MarginNames(margin_options_);
}

LiftBoxTask::~LiftBoxTask() = default;

std::vector<std::string> LiftBoxTask::SetNames() const {
  std::vector<std::string> names;
  for (const auto& s : sets_) names.push_back(s.name);
  return names;
}

const InitialSet& LiftBoxTask::Set(const std::string& name) const {
  for (const auto& s : sets_) {
    if (s.name == name) return s;
  }
  throw Error(
      fmt::format("unknown initial set '{}' (sets: {})", name, fmt::join(SetNames(), ", ")));
}

Vec LiftBoxTask::StartPoint(const std::string& set) const {
  const InitialSet& s = Set(set);
  Vec x(dimension());
  Eigen::Index at = 0;
  for (const auto& [offset, length] : blocks_) {
    x.segment(at, length) = s.promp.weights().segment(offset, length);
    at += length;
  }
  return x;
}

Vec LiftBoxTask::FullWeights(const InitialSet& set, const Eigen::Ref<const Vec>& x) const {
  Vec w;
  FullWeights(set, x, &w);
  return w;
}

void LiftBoxTask::FullWeights(const InitialSet& set, const Eigen::Ref<const Vec>& x, Vec* w) const {
  if (x.size() != dimension())
    throw Error(fmt::format("expected {} optimization variables, got {}", dimension(), x.size()));
  *w = set.promp.weights();
  Eigen::Index at = 0;
  for (const auto& [offset, length] : blocks_) {
    w->segment(offset, length) = x.segment(at, length);
    at += length;
  }
}

Evaluation LiftBoxTask::Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x,
                                 LiftBoxLog* log, EarlyStop early_stop) const {
  std::unique_ptr<LiftBoxWorker> worker;
  {
    std::lock_guard<std::mutex> lock(pool_->mutex);
    if (!pool_->idle.empty()) {
      worker = std::move(pool_->idle.back());
      pool_->idle.pop_back();
    }
  }
  if (!worker) worker = std::make_unique<LiftBoxWorker>(this);
  Evaluation e = worker->Evaluate(set, x, early_stop);
  if (log) *log = worker->log();
  std::lock_guard<std::mutex> lock(pool_->mutex);
  pool_->idle.push_back(std::move(worker));
  return e;
}

// ---- LiftBoxWorker ----------------------------------------------------------------------------

LiftBoxWorker::LiftBoxWorker(std::shared_ptr<const LiftBoxTask> task) : LiftBoxWorker(task.get()) {
  keep_ = std::move(task);
}

LiftBoxWorker::LiftBoxWorker(const LiftBoxTask* task) : task_(task) {
  const LiftBoxConfig& c = task_->config();
  const robot::RobotModel& model = task_->model();
  rollout_ = std::make_unique<sim::Rollout>(model, c.controller, c.rollout);
  meter_ = std::make_unique<BodyPointMeter>(model);
  references_ = std::make_unique<LiftBoxReferences>(model, c.controller, rollout_->controller(),
                                                    task_->channels(), c.rollout.duration,
                                                    c.scene.blend_time, meter_.get());
  observer_ =
      std::make_unique<LiftBoxObserver>(model, rollout_->controller(), c.scene, meter_.get());
}

LiftBoxWorker::~LiftBoxWorker() = default;

Evaluation LiftBoxWorker::Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x,
                                   EarlyStop early_stop) {
  return Evaluate(task_->Set(set), x, early_stop);
}

Evaluation LiftBoxWorker::Evaluate(const InitialSet& set, const Eigen::Ref<const Vec>& x,
                                   EarlyStop early_stop) {
  task_->FullWeights(set, x, &w_);
  log_.Allocate(rollout_->planned_steps(), static_cast<int>(task_->channels().size()));
  references_->Prepare(&set.promp, w_, &log_);
  observer_->Prepare(&log_, early_stop == EarlyStop::kWhenInfeasible
                                ? &task_->margin_options()
                                : nullptr);
  rollout_->Run(references_.get(), observer_.get(), &log_.rollout);
  return Summarize(log_, task_->joint_weights(), task_->margin_options(),
                   task_->config().count_limit_torques);
}

}  // namespace wbmo::task
