#include "wbmo/task/lift_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "wbmo/task/initial_sets.h"

namespace wbmo::task {
namespace {

int AxisIndex(char c) {
  switch (c) {
    case 'x':
      return 0;
    case 'y':
      return 1;
    case 'z':
      return 2;
    default:
      return -1;
  }
}

void Remember(LiftBoxConfig* c, const YamlMap& map, const std::string& key) {
  ErrorContext where = map.Where(key);
  c->where[where.element] = where;
}

void ParseRollout(const YamlMap& r, LiftBoxConfig* c) {
  c->physics_dt = r.GetInRange("physics_dt", 1e-5, 0.01);
  Remember(c, r, "physics_dt");
  sim::RolloutOptions& o = c->rollout;
  o.settle_time = r.GetInRange("settle_time", 0.0, 10.0);
  o.duration = r.GetInRange("duration", 0.1, 120.0);
  o.blend_time = r.GetInRange("blend_time", 0.0, o.duration);
  o.hold_time = r.GetInRange("hold_time", 0.0, 60.0);
  o.max_joint_speed = r.Get<double>("max_joint_speed", o.max_joint_speed);
  if (!(o.max_joint_speed > 0)) r.Fail("max_joint_speed", "expected a positive number");
  r.Finish();
}

void ParseThresholds(const YamlMap& t, LiftBoxConfig* c) {
  const YamlMap grasp = t.Map("grasp");
  c->rollout.grasp.x_min = grasp.GetInRange("x_min", -2.0, 2.0);
  c->rollout.grasp.z_max = grasp.GetInRange("z_max", 0.0, 3.0);
  grasp.Finish();
  const YamlMap ret = t.Map("return");
  c->return_z_min = ret.GetInRange("z_min", 0.0, 3.0);
  ret.Finish();
  const YamlMap s = t.Map("standing");
  sim::FallCriteria& f = c->rollout.fall;
  f.min_waist_height = s.GetInRange("min_waist_height", 0.0, 3.0);
  // Optional posture limit (not a fall criterion; sim::FallCriteria): absent = none.
  f.max_waist_tilt = s.Has("max_waist_tilt_deg")
                         ? s.GetInRange("max_waist_tilt_deg", 1.0, 180.0) * M_PI / 180.0
                         : 0.0;
  f.max_com_outside = s.GetInRange("max_com_outside", 0.0, 1.0);
  f.max_foot_air_time = s.GetInRange("max_foot_air_time", 0.0, 10.0);
  f.no_other_contact = s.Get<bool>("no_other_contact");
  c->fall_penalty = s.GetInRange("fall_penalty", 1e-6, 100.0);
  const std::string margins = s.Get<std::string>("margins", "directional");
  if (margins != "directional" && margins != "combined")
    s.Fail("margins", "expected directional or combined");
  c->directional_margins = margins == "directional";
  s.Finish();
  t.Finish();
}

void ParseCost(const YamlMap& cost, LiftBoxConfig* c) {
  const YamlMap w = cost.Map("weights");
  // Group names are the robot's (robot.yaml `groups`), checked by JointWeights.
  for (const std::string& g : w.Keys()) c->group_weights[g] = w.GetInRange(g, 0.0, 1000.0);
  Remember(c, cost, "weights");
  w.Finish();
  c->default_weight = cost.GetInRange("default_weight", 0.0, 1000.0);
  c->count_limit_torques = cost.Get<bool>("limit_torques", true);
  cost.Finish();
}

void ParseTrajectories(const YamlMap& t, LiftBoxConfig* c) {
  std::set<std::string> used_channels;
  for (const std::string& name : t.Keys()) {
    c->trajectories.push_back(name);
    for (const std::string& ch : t.GetList<std::string>(name)) {
      const auto dot = ch.rfind('.');
      const std::string task = dot == std::string::npos ? "" : ch.substr(0, dot);
      const int axis =
          dot != std::string::npos && dot + 2 == ch.size() ? AxisIndex(ch[dot + 1]) : -1;
      if (axis < 0 || task.empty())
        t.Fail(name, fmt::format("'{}' is not a task axis: expected <Task>.<x|y|z>, Task a frame "
                                 "or com task of the controller",
                                 ch));
      if (!used_channels.insert(ch).second)
        t.Fail(name, fmt::format("task axis '{}' is driven twice", ch));
      c->channels.push_back({task, axis, name});
    }
  }
  if (c->trajectories.empty()) t.Fail("", "expected at least one trajectory");
  Remember(c, t, "");
  t.Finish();
}

void ParseVariables(const YamlMap& root, LiftBoxConfig* c) {
  const auto list = root.MapList("variables");
  if (list.empty()) root.Fail("variables", "expected at least one optimized trajectory");
  for (const YamlMap& v : list) {
    Variable var;
    var.trajectory = v.Get<std::string>("trajectory");
    if (std::find(c->trajectories.begin(), c->trajectories.end(), var.trajectory) ==
        c->trajectories.end())
      v.Fail("trajectory", fmt::format("'{}' is not one of the trajectories", var.trajectory));
    for (const auto& other : c->variables) {
      if (other.trajectory == var.trajectory)
        v.Fail("trajectory", fmt::format("'{}' is listed twice", var.trajectory));
    }
    var.lower = v.GetInRange("lower", -10.0, 10.0);
    var.upper = v.GetInRange("upper", -10.0, 10.0);
    if (!(var.lower < var.upper)) v.Fail("upper", "expected upper > lower");
    v.Finish();
    c->variables.push_back(var);
  }
}

void ParseSets(const YamlMap& s, LiftBoxConfig* c) {
  c->single_demo_sets = s.Get<bool>("single_demos");
  const YamlMap combined = s.Map("combined");
  for (const std::string& name : combined.Keys()) {
    auto groups = combined.GetList<std::string>(name);
    if (groups.empty()) combined.Fail(name, "expected at least one manifest group");
    for (const auto& g : groups) {
      if (g.empty()) combined.Fail(name, "expected manifest group names");
    }
    c->combined_sets.emplace_back(name, std::move(groups));
  }
  Remember(c, s, "combined");
  combined.Finish();
  s.Finish();
}

}  // namespace

ErrorContext LiftBoxConfig::Where(const std::string& key) const {
  auto it = where.find(key);
  if (it != where.end()) return it->second;
  return {file.string(), 0, key};
}

LiftBoxConfig ParseLiftBoxConfig(const YamlMap& root) {
  LiftBoxConfig c;
  c.file = root.file();
  c.robot = root.GetInputPath("robot", YamlMap::PathKind::kFileOrDirectory);
  Remember(&c, root, "robot");

  const YamlMap demos = root.Map("demonstrations");
  c.manifest = demos.GetInputPath("manifest", YamlMap::PathKind::kFile);
  Remember(&c, demos, "manifest");
  if (demos.Has("retargeting")) {
    const YamlMap r = demos.Map("retargeting");
    c.retargeting.samples = r.Get<int>("samples", c.retargeting.samples);
    if (c.retargeting.samples < 2 || c.retargeting.samples > 100000)
      r.Fail("samples", "expected an integer in [2, 100000]");
    const std::string hands = r.Get<std::string>("hands_relative_to", "pelvis");
    if (hands != "pelvis" && hands != "floor")
      r.Fail("hands_relative_to", "expected pelvis or floor");
    c.retargeting.hands_frame =
        hands == "pelvis" ? retarget::HandsFrame::kPelvis : retarget::HandsFrame::kFloor;
    if (r.Has("chains")) {
      const YamlMap chains = r.Map("chains");
      c.retargeting.quantity_chains.clear();
      for (const std::string& q : chains.Keys()) {
        c.retargeting.quantity_chains[q] = chains.GetList<std::string>(q);
        if (c.retargeting.quantity_chains[q].empty()) chains.Fail(q, "expected chain names");
      }
      chains.Finish();
    }
    r.Finish();
  }
  demos.Finish();

  const YamlMap p = root.Map("promp");
  c.promp.n_bf = p.Get<int>("n_basis");
  if (c.promp.n_bf < 1 || c.promp.n_bf > promp::Basis::kMaxSize)
    p.Fail("n_basis", fmt::format("expected an integer in [1, {}]", promp::Basis::kMaxSize));
  c.promp.width = p.GetInRange("width", 0.0, 10.0);
  c.promp.ridge_lambda = p.GetInRange("ridge", 0.0, 1e3);
  c.promp.prior_variance = p.GetInRange("prior_variance", 1e-12, 1e3);
  p.Finish();

  ParseTrajectories(root.Map("trajectories"), &c);
  ParseVariables(root, &c);
  ParseSets(root.Map("sets"), &c);

  const YamlMap controller = root.Map("controller");
  c.controller = control::LoadControllerConfig(controller);
  Remember(&c, root, "controller");

  ParseRollout(root.Map("rollout"), &c);
  // The control tick is the controller's period: a whole number of physics steps.
  c.rollout.control_period = c.controller.control_period;
  const double ratio = c.rollout.control_period / c.physics_dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
    controller.Fail("control_period",
                    fmt::format("{} s is not a whole multiple of rollout.physics_dt = {} s",
                                c.rollout.control_period, c.physics_dt));
  for (const auto& ch : c.channels) {
    const auto it = std::find_if(c.controller.tasks.begin(), c.controller.tasks.end(),
                                 [&](const control::TaskConfig& t) { return t.name == ch.task; });
    const bool com = it != c.controller.tasks.end() && it->type == control::TaskType::kCom;
    const bool frame = it != c.controller.tasks.end() && it->type == control::TaskType::kFrame;
    if ((!com && !frame) || !it->axes[static_cast<std::size_t>(ch.axis)])
      Fail(c.Where("trajectories"),
           "{} drives {}.{}, but the controller has no {} task controlling axis {}", ch.trajectory,
           ch.task, "xyz"[ch.axis], ch.task, "xyz"[ch.axis]);
  }
  ParseThresholds(root.Map("thresholds"), &c);
  const YamlMap payload = root.Map("payload");
  c.rollout.payload_mass = payload.GetInRange("mass", 0.0, 100.0);
  c.rollout.payload_in_com = payload.Get<bool>("in_com", true);
  payload.Finish();
  ParseCost(root.Map("cost"), &c);

  c.optimization = root.Has("optimization") ? root.Node("optimization") : YAML::Node();
  root.Finish();
  return c;
}

namespace {

// Applies a variant's `overrides:` (dotted key path -> YAML value) to the base's root node.
// The parent of every key must exist in the base; the key itself may be new (an optional key).
void ApplyOverrides(const YamlMap& variant, YAML::Node root) {
  const YamlMap overrides = variant.Map("overrides");
  for (const std::string& key : overrides.Keys()) {
    std::vector<std::string> parts;
    for (std::size_t at = 0; at <= key.size();) {
      const std::size_t dot = std::min(key.find('.', at), key.size());
      parts.push_back(key.substr(at, dot - at));
      at = dot + 1;
    }
    YAML::Node node = root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (parts[i].empty() || !node.IsMap() || !node[parts[i]])
        overrides.Fail(key, fmt::format("the base has no key '{}'", parts[i]));
      node.reset(node[parts[i]]);
    }
    if (!node.IsMap() || parts.back().empty())
      overrides.Fail(key, "expected a dotted path to a key of the base, e.g. payload.in_com");
    node[parts.back()] = YAML::Clone(overrides.Node(key));
  }
  overrides.Finish();
}

}  // namespace

LiftBoxConfig LoadLiftBoxConfig(const std::filesystem::path& file) {
  const YamlMap root = YamlMap::LoadFile(file);
  if (!root.Has("base")) return ParseLiftBoxConfig(root);
  // A variant: the experiment of `base` with its own campaign section (configs/quick.yaml)
  // and, for ablations, `overrides:` of named keys (configs/ablation/). Nothing else may be
  // changed, so what a variant changes is always written in it.
  const std::filesystem::path base = root.GetInputPath("base", YamlMap::PathKind::kFile);
  const YamlMap base_map = root.LoadReferenced("base");
  if (base_map.Has("base"))
    root.Fail("base", "the base config must be a whole experiment, not another variant");
  LiftBoxConfig c;
  if (root.Has("overrides")) {
    YAML::Node node = YAML::LoadFile(base.string());
    ApplyOverrides(root, node);
    c = ParseLiftBoxConfig(YamlMap(node, base, ""));
    YAML::Emitter emitter;
    emitter << root.Node("overrides");
    c.overrides = emitter.c_str();
  } else {
    c = ParseLiftBoxConfig(base_map);
  }
  c.optimization = root.Node("optimization");
  root.Finish();  // any other key: "unknown key"
  return c;
}

// ---- Cost -------------------------------------------------------------------------------------

Vec JointWeights(const LiftBoxConfig& config, const robot::RobotModel& model) {
  const auto& joints = model.joints();
  Vec v = Vec::Constant(static_cast<Eigen::Index>(joints.size()), config.default_weight);
  std::vector<std::string> set_by(joints.size());
  for (const auto& [group, weight] : config.group_weights) {
    std::vector<int> members;
    try {
      members = model.GroupJoints(group);
    } catch (const Error& e) {
      Fail(config.Where("cost.weights"), "{}: {}", group, e.what());
    }
    for (int i : members) {
      const auto ui = static_cast<std::size_t>(i);
      if (!set_by[ui].empty() && v[i] != weight)
        Fail(config.Where("cost.weights"),
             "joint {} is in groups {} (v = {}) and {} (v = {}): its weight is ambiguous",
             joints[ui].name, set_by[ui], v[i], group, weight);
      v[i] = weight;
      set_by[ui] = group;
    }
  }
  return v;
}

double EffortCost(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                  bool count_limit_torques) {
  const Eigen::Index nj = log.tau_max.size();
  if (v.size() != nj || log.tau.cols() != nj || log.steps > log.tau.rows() || nj == 0 ||
      (count_limit_torques && (log.tau_limit.cols() != nj || log.tau_limit.rows() < log.steps)))
    throw Error(fmt::format("EffortCost: sizes disagree (v {}, tau_max {}, tau {} x {})", v.size(),
                            nj, log.tau.rows(), log.tau.cols()));
  const Eigen::ArrayXd scale = v.array() / log.tau_max.array();
  double f = 0.0;
  for (int k = 0; k < log.steps; ++k) {
    Eigen::ArrayXd tau = log.tau.row(k).transpose().array();
    if (count_limit_torques) tau += log.tau_limit.row(k).transpose().array();
    f += (tau * scale).square().sum() / static_cast<double>(nj);
  }
  const int missing = std::max(0, log.planned_steps - log.steps);
  f += missing * v.squaredNorm() / static_cast<double>(nj);
  return f;
}

// ---- Margins ------------------------------------------------------------------------------------

MarginOptions MarginOptionsOf(const LiftBoxConfig& config) {
  MarginOptions o;
  o.grasp = config.rollout.grasp;
  o.return_z_min = config.return_z_min;
  o.fall_penalty = config.fall_penalty;
  o.directional = config.directional_margins;
  o.min_waist_height = config.rollout.fall.min_waist_height;
  o.max_foot_air_time = config.rollout.fall.max_foot_air_time;
  o.max_waist_tilt = config.rollout.fall.max_waist_tilt;
  return o;
}

std::vector<std::string> MarginNames(const MarginOptions& options) {
  std::vector<std::string> names;
  if (options.directional) {
    names = {"front", "back", "left", "right", "height", "contact"};
    if (options.max_waist_tilt > 0.0) names.emplace_back("posture");
  } else {
    names = {"stand"};
  }
  for (const char* n : {"grasp", "return", "qp"}) names.emplace_back(n);
  return names;
}

namespace {

// The standing margins of MarginNames' first entries (header comment), without fall penalty.
// Returns them and the index of the margin a fall of `cause` is charged to.
std::vector<double> StandingMargins(const sim::RolloutLog& log, const MarginOptions& o,
                                    int* fall_margin) {
  const int n = log.steps;
  constexpr double kLostPolygon = 1.0;  // m: a lost support polygon counts 1 m outside
  if (!o.directional) {
    double stand = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) stand = std::max(stand, std::min(log.com_outside[k], kLostPolygon));
    *fall_margin = 0;
    return {stand};
  }
  std::vector<double> g(o.max_waist_tilt > 0.0 ? 7 : 6, -std::numeric_limits<double>::infinity());
  double low = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    for (int side = 0; side < 4; ++side)
      g[static_cast<std::size_t>(side)] = std::max(g[static_cast<std::size_t>(side)],
                                                   std::min(log.overshoot(k, side), kLostPolygon));
    low = std::min(low, log.p_waist(k, 2));
    g[5] = std::max(g[5], log.air_time[k] - o.max_foot_air_time);
    if (g.size() > 6) g[6] = std::max(g[6], log.waist_tilt[k] - o.max_waist_tilt);
  }
  g[4] = o.min_waist_height - low;
  switch (log.fall_cause) {
    case sim::FallCause::kHeight:
      *fall_margin = 4;
      break;
    case sim::FallCause::kContact:
      *fall_margin = 5;
      break;
    case sim::FallCause::kPosture:
      *fall_margin = g.size() > 6 ? 6 : 5;
      break;
    default:  // the support polygon: the worst side
      *fall_margin = static_cast<int>(std::max_element(g.begin(), g.begin() + 4) - g.begin());
  }
  return g;
}

}  // namespace

Vec ComputeMargins(const sim::RolloutLog& log, const MarginOptions& options) {
  const std::size_t n_stand = MarginNames(options).size() - 3;
  Vec g(static_cast<Eigen::Index>(n_stand + 3));
  const int n = log.steps;
  const double planned = std::max(1, log.planned_steps);
  const double lost = std::max(0, log.planned_steps - n) / planned;
  const bool aborted =
      log.outcome == sim::Outcome::kQpFailed || log.outcome == sim::Outcome::kSimUnstable;
  const auto ns = static_cast<Eigen::Index>(n_stand);
  if (n == 0) {
    g.head(ns).setConstant(options.fall_penalty);
    g.tail<3>() << 1.0, 1.0, aborted ? 1.0 : -1.0;
    return g;
  }

  int fall_margin = 0;
  const std::vector<double> stand = StandingMargins(log, options, &fall_margin);
  for (std::size_t i = 0; i < n_stand; ++i) g[static_cast<Eigen::Index>(i)] = stand[i];
  if (log.outcome == sim::Outcome::kFell)
    g[fall_margin] = std::max(g[fall_margin], 0.0) + options.fall_penalty * lost;

  // Grasp (Eqs. 15-16): the best tick.
  double grasp = std::numeric_limits<double>::infinity();
  int best = 0, first = -1;
  for (int k = 0; k < n; ++k) {
    const double c = sim::GraspViolation(options.grasp, log.p_lhand.row(k).transpose(),
                                         log.p_rhand.row(k).transpose());
    if (c < grasp) {
      grasp = c;
      best = k;
    }
    if (first < 0 && c < 0.0) first = k;
  }

  // Return (Eq. 17): the highest lower hand after the grasp tick.
  const int from = first >= 0 ? first : best;
  double high = -std::numeric_limits<double>::infinity();
  for (int k = from; k < n; ++k)
    high = std::max(high, std::min(log.p_lhand(k, 2), log.p_rhand(k, 2)));

  g.tail<3>() << grasp, options.return_z_min - high, aborted ? lost : -1.0;
  return g;
}

// ---- Evaluation
// -----------------------------------------------------------------------------------

double Evaluation::margin(std::string_view name) const {
  for (std::size_t i = 0; i < margin_names.size(); ++i) {
    if (margin_names[i] == name) return margins[static_cast<Eigen::Index>(i)];
  }
  throw Error(fmt::format("unknown margin '{}'", name));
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

Evaluation Summarize(const sim::RolloutLog& log, const Eigen::Ref<const Vec>& v,
                     const MarginOptions& options, bool count_limit_torques) {
  Evaluation e;
  e.cost = EffortCost(log, v, count_limit_torques);
  e.margins = ComputeMargins(log, options);
  e.margin_names = MarginNames(options);
  e.feasible = (e.margins.array() <= 0.0).all() && std::isfinite(e.cost);
  e.outcome = log.outcome;
  e.steps = log.steps;
  e.planned_steps = log.planned_steps;
  e.grasp_step = log.grasp_step;
  e.sim_seconds = log.sim_seconds;
  e.wall_seconds = log.wall_seconds;
  if (e.feasible) return e;

  // The reason: the roll-out's own (fall, QP, instability) first, then every failed margin.
  std::string reason = log.outcome == sim::Outcome::kCompleted ? "" : log.reason;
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

// ---- LiftBoxTask
// ----------------------------------------------------------------------------------

struct LiftBoxTask::Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<LiftBoxWorker>> idle;
};

std::shared_ptr<const LiftBoxTask> LiftBoxTask::Load(const std::filesystem::path& config_file) {
  LiftBoxConfig config = LoadLiftBoxConfig(config_file);
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::Load(config.robot));
  std::vector<InitialSet> sets = BuildInitialSets(config, LoadDemonstrations(config, *model));
  return std::make_shared<const LiftBoxTask>(std::move(config), std::move(model), std::move(sets));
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
                                 sim::RolloutLog* log) const {
  std::unique_ptr<LiftBoxWorker> worker;
  {
    std::lock_guard<std::mutex> lock(pool_->mutex);
    if (!pool_->idle.empty()) {
      worker = std::move(pool_->idle.back());
      pool_->idle.pop_back();
    }
  }
  if (!worker) worker = std::make_unique<LiftBoxWorker>(this);
  Evaluation e = worker->Evaluate(set, x);
  if (log) *log = worker->log();
  std::lock_guard<std::mutex> lock(pool_->mutex);
  pool_->idle.push_back(std::move(worker));
  return e;
}

// ---- LiftBoxWorker
// --------------------------------------------------------------------------------

LiftBoxWorker::LiftBoxWorker(std::shared_ptr<const LiftBoxTask> task) : LiftBoxWorker(task.get()) {
  keep_ = std::move(task);
}

LiftBoxWorker::LiftBoxWorker(const LiftBoxTask* task) : task_(task) {
  const LiftBoxConfig& c = task_->config();
  rollout_ =
      std::make_unique<sim::Rollout>(task_->model(), c.controller, c.rollout, task_->channels());
}

LiftBoxWorker::~LiftBoxWorker() = default;

Evaluation LiftBoxWorker::Evaluate(const std::string& set, const Eigen::Ref<const Vec>& x) {
  return Evaluate(task_->Set(set), x);
}

Evaluation LiftBoxWorker::Evaluate(const InitialSet& set, const Eigen::Ref<const Vec>& x) {
  task_->FullWeights(set, x, &w_);
  rollout_->Run(&set.promp, w_, &log_);
  return Summarize(log_, task_->joint_weights(), task_->margin_options(),
                   task_->config().count_limit_torques);
}

}  // namespace wbmo::task
