#include "wbmo/task/lift_box/config.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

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

// An integer key in [lo, hi].
int GetIntInRange(const YamlMap& map, const std::string& key, int lo, int hi) {
  const double v = map.GetInRange(key, lo, hi);
  if (v != std::floor(v)) map.Fail(key, fmt::format("expected an integer in [{}, {}]", lo, hi));
  return static_cast<int>(v);
}

// A name key mapped by `by_name` (sim/physics.h); `names` lists the accepted ones.
template <typename ByName>
auto GetNamed(const YamlMap& map, const std::string& key, ByName by_name, const char* names) {
  const std::string name = map.Get<std::string>(key);
  const auto value = by_name(name);
  if (!value) map.Fail(key, fmt::format("unknown '{}': expected {}", name, names));
  return *value;
}

// rollout.physics (sim::PhysicsOptions): only the keys given override the model file.
void ParsePhysics(const YamlMap& p, sim::PhysicsOptions* o) {
  if (p.Has("solver")) o->solver = GetNamed(p, "solver", sim::SolverByName, sim::SolverNames());
  if (p.Has("iterations")) o->iterations = GetIntInRange(p, "iterations", 1, 100000);
  if (p.Has("tolerance")) o->tolerance = p.GetInRange("tolerance", 0.0, 1.0);
  if (p.Has("noslip_iterations"))
    o->noslip_iterations = GetIntInRange(p, "noslip_iterations", 0, 100000);
  if (p.Has("cone")) o->cone = GetNamed(p, "cone", sim::ConeByName, sim::ConeNames());
  if (p.Has("jacobian"))
    o->jacobian = GetNamed(p, "jacobian", sim::JacobianByName, sim::JacobianNames());
  if (p.Has("warmstart")) o->warmstart = p.Get<bool>("warmstart");
  if (p.Has("integrator"))
    o->integrator = GetNamed(p, "integrator", sim::IntegratorByName, sim::IntegratorNames());
  if (p.Has("timestep")) o->timestep = p.GetInRange("timestep", 1e-5, 0.01);
  p.Finish();
}

void ParseRollout(const YamlMap& r, LiftBoxConfig* c) {
  c->physics_dt = r.GetInRange("physics_dt", 1e-5, 0.01);
  Remember(c, r, "physics_dt");
  sim::RolloutOptions& o = c->rollout;
  o.settle_time = r.GetInRange("settle_time", 0.0, 10.0);
  o.duration = r.GetInRange("duration", 0.1, 120.0);
  c->scene.blend_time = r.GetInRange("blend_time", 0.0, o.duration);
  o.hold_time = r.GetInRange("hold_time", 0.0, 60.0);
  o.max_joint_speed = r.Get<double>("max_joint_speed", o.max_joint_speed);
  if (!(o.max_joint_speed > 0)) r.Fail("max_joint_speed", "expected a positive number");
  if (r.Has("physics")) ParsePhysics(r.Map("physics"), &c->physics);
  r.Finish();
}

void ParseThresholds(const YamlMap& t, LiftBoxConfig* c) {
  const YamlMap grasp = t.Map("grasp");
  c->scene.grasp.x_min = grasp.GetInRange("x_min", -2.0, 2.0);
  c->scene.grasp.z_max = grasp.GetInRange("z_max", 0.0, 3.0);
  grasp.Finish();
  const YamlMap ret = t.Map("return");
  c->return_z_min = ret.GetInRange("z_min", 0.0, 3.0);
  ret.Finish();
  const YamlMap s = t.Map("standing");
  FallCriteria& f = c->scene.fall;
  f.min_waist_height = s.GetInRange("min_waist_height", 0.0, 3.0);
  // Optional posture limit (not a fall criterion; FallCriteria): absent = none.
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

namespace {

// The experiment's canonical text: the mapping without its campaign section, with the
// controller as read (a referenced controller file's content in place of its name).
std::string ExperimentText(const YAML::Node& root, const YAML::Node& controller) {
  YAML::Node copy = YAML::Clone(root);
  copy.remove("optimization");
  copy["controller"] = YAML::Clone(controller);
  YAML::Emitter emitter;
  emitter << copy;
  return emitter.c_str();
}

}  // namespace

LiftBoxConfig ParseLiftBoxConfig(const YamlMap& root, const CampaignSectionReader& campaign) {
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

  // The controller: its own file (a path, e.g. controller_s1.yaml) or an embedded mapping.
  const YamlMap controller = root.Has("controller") && root.Node("controller").IsScalar()
                                 ? root.LoadReferenced("controller")
                                 : root.Map("controller");
  c.experiment = ExperimentText(root.node(), controller.node());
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
  c.scene.payload_mass = payload.GetInRange("mass", 0.0, 100.0);
  c.scene.payload_in_com = payload.Get<bool>("in_com", true);
  c.scene.payload_body = payload.Get<std::string>("body", std::string());
  if (payload.Has("body")) Remember(&c, payload, "body");
  payload.Finish();
  ParseCost(root.Map("cost"), &c);

  if (root.Has("optimization")) {
    if (campaign) campaign(root.Map("optimization"));
    (void)root.Node("optimization");
  }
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

LiftBoxConfig LoadLiftBoxConfig(const std::filesystem::path& file,
                                const CampaignSectionReader& campaign) {
  const YamlMap root = YamlMap::LoadFile(file);
  if (!root.Has("base")) return ParseLiftBoxConfig(root, campaign);
  // A variant: the experiment of `base` with its own campaign section (configs/quick.yaml)
  // and, for ablations, `overrides:` of named keys (configs/ablation/). Nothing else may be
  // changed, so what a variant changes is always written in it.
  (void)root.GetInputPath("base", YamlMap::PathKind::kFile);  // names a missing base at its key
  const YamlMap base_map = root.LoadReferenced("base");
  if (base_map.Has("base"))
    root.Fail("base", "the base config must be a whole experiment, not another variant");
  LiftBoxConfig c;
  if (root.Has("overrides")) {
    YAML::Node node = YAML::Clone(base_map.node());
    // Overrides may reach into the controller: a referenced controller file is inlined first.
    if (base_map.Has("controller") && base_map.Node("controller").IsScalar())
      node["controller"] = YAML::Clone(base_map.LoadReferenced("controller").node());
    ApplyOverrides(root, node);
    c = ParseLiftBoxConfig(YamlMap(node, base_map.file(), ""));
    YAML::Emitter emitter;
    emitter << root.Node("overrides");
    c.overrides = emitter.c_str();
  } else {
    c = ParseLiftBoxConfig(base_map);
  }
  const YamlMap optimization = root.Map("optimization");
  if (campaign) campaign(optimization);
  root.Finish();  // any other key: "unknown key"
  return c;
}

}  // namespace wbmo::task
