#include "wbmo/robot/robot_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"
#include "wbmo/robot/mujoco_messages.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/urdf_import.h"

namespace wbmo::robot {
namespace {

namespace fs = std::filesystem;

struct LimitSpec {
  double torque = -1.0;  // < 0: not given in robot.yaml
  double velocity = 0.0;
  double kp = -1.0;  // URDF only: servo gains (< 0: default)
  double kv = -1.0;
  int line = 0;
};

// One chain point: a site or a body.
struct Point {
  bool is_site = false;
  int id = -1;
};

// mj_loadXML and mj_saveLastXML share MuJoCo's global "last model": one load at a time.
// Heaviest plausible body of a robot, kg.
constexpr double kMaxBodyMass = 1e4;

std::mutex& MjLoadMutex() {
  static std::mutex mutex;
  return mutex;
}

int LineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Top of a geom above the floor, Z (m), from its world pose and size.
double GeomTop(const mjModel* m, const mjData* d, int g) {
  const double* R = d->geom_xmat + 9 * g;  // row-major, R[6..8] = third row
  const double* s = m->geom_size + 3 * g;
  const double z = d->geom_xpos[3 * g + 2];
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      return z + s[0];
    case mjGEOM_CAPSULE:
      return z + std::abs(R[8]) * s[1] + s[0];
    case mjGEOM_CYLINDER:
      return z + std::abs(R[8]) * s[1] + s[0] * std::sqrt(std::max(0.0, 1.0 - R[8] * R[8]));
    case mjGEOM_BOX:
      return z + std::abs(R[6]) * s[0] + std::abs(R[7]) * s[1] + std::abs(R[8]) * s[2];
    case mjGEOM_ELLIPSOID:
      return z + std::sqrt(R[6] * R[6] * s[0] * s[0] + R[7] * R[7] * s[1] * s[1] +
                           R[8] * R[8] * s[2] * s[2]);
    default:
      return z + m->geom_rbound[g];
  }
}

Vec3 PointPosition(const mjData* d, const Point& p) {
  const double* x = p.is_site ? d->site_xpos + 3 * p.id : d->xpos + 3 * p.id;
  return Vec3(x[0], x[1], x[2]);
}

}  // namespace

RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::Load(const fs::path& robot_yaml_or_folder) {
  InstallMujocoHandlers();
  RobotModel r;
  fs::path yaml_file = robot_yaml_or_folder;
  std::error_code ec;
  if (fs::is_directory(yaml_file, ec)) yaml_file /= "robot.yaml";
  if (!fs::exists(yaml_file, ec))
    Fail({yaml_file.string(), 0, ""},
         "no such robot description (expected a robot folder or its "
         "robot.yaml)");
  r.yaml_file_ = yaml_file;
  const YamlMap y = YamlMap::LoadFile(yaml_file);
  const std::string file = yaml_file.string();

  r.name_ = y.Get<std::string>("name", yaml_file.parent_path().filename().string());
  r.model_file_ = y.GetPath("model");
  if (!fs::is_regular_file(r.model_file_, ec))
    y.Fail("model", fmt::format("model file '{}' does not exist", r.model_file_.string()));

  // Per-joint limits from robot.yaml (needed before loading a URDF).
  std::map<std::string, LimitSpec> limits;
  {
    const YamlMap lm = y.Map("limits");
    for (const std::string& jname : lm.Keys()) {
      const YamlMap e = lm.Map(jname);
      LimitSpec spec;
      spec.line = lm.Where(jname).line;
      if (e.Has("torque")) spec.torque = e.GetInRange("torque", 1e-6, 1e6);
      spec.velocity = e.GetInRange("velocity", 1e-6, 1e6);
      if (e.Has("kp")) spec.kp = e.GetInRange("kp", 1e-6, 1e9);
      if (e.Has("kv")) spec.kv = e.GetInRange("kv", 0.0, 1e9);
      e.Finish();
      limits[jname] = spec;
    }
  }

  // The MuJoCo model: MJCF directly; URDF converted (free joint + PD servos added).
  std::string ext = r.model_file_.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool urdf = ext == ".urdf";
  for (const auto& [jname, spec] : limits) {
    if (!urdf && (spec.kp >= 0 || spec.kv >= 0))
      Fail({file, spec.line, "limits." + jname},
           "kp/kv are only for URDF models; an MJCF model has its servo gains in its actuators");
  }
  mjModel* raw = nullptr;
  if (urdf) {
    std::map<std::string, UrdfServo> servos;
    for (const auto& [jname, spec] : limits) {
      if (spec.torque < 0)
        Fail({file, spec.line, "limits." + jname},
             "a URDF robot needs a torque limit for every joint (it becomes the servo's force "
             "limit)");
      const double kp = spec.kp >= 0 ? spec.kp : kDefaultUrdfKpPerTorque * spec.torque;
      const double kv = spec.kv >= 0 ? spec.kv : kDefaultUrdfKvPerKp * kp;
      servos[jname] = UrdfServo{spec.torque, kp, kv};
    }
    // Frame names become sites on the bodies of the same name.
    std::set<std::string> site_bodies;
    const YamlMap fm = y.Map("frames");
    for (const std::string& role : fm.Keys()) {
      const YAML::Node n = fm.Node(role);
      if (n.IsScalar()) site_bodies.insert(n.as<std::string>());
    }
    const std::lock_guard<std::mutex> lock(MjLoadMutex());
    raw = LoadUrdfAsMjcf(r.model_file_, servos, site_bodies);
  } else {
    char err[1024] = "";
    const std::lock_guard<std::mutex> lock(MjLoadMutex());
    raw = mj_loadXML(r.model_file_.string().c_str(), nullptr, err, sizeof(err));
    if (!raw) Fail({r.model_file_.string(), 0, ""}, "MuJoCo cannot load the model: {}", err);
  }
  r.model_.reset(raw);
  mjModel* m = r.model_.get();
  const std::string mfile = r.model_file_.string();

  // Physical plausibility: MuJoCo accepts these, then resets the state at every step.
  if (!std::isfinite(m->opt.timestep) || !(m->opt.timestep > 0.0) || m->opt.timestep > 1.0)
    Fail({mfile, 0, "option.timestep"}, "expected a timestep in (0, 1] s, got {}", m->opt.timestep);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(m->opt.gravity[i]) || std::abs(m->opt.gravity[i]) > 1e3)
      Fail({mfile, 0, "option.gravity"}, "expected finite gravity within 1000 m/s^2, got {} {} {}",
           m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  }
  for (int b = 1; b < m->nbody; ++b) {
    const char* bn = mj_id2name(m, mjOBJ_BODY, b);
    const std::string where = fmt::format("body {}", bn ? bn : fmt::format("#{}", b));
    const double mass = m->body_mass[b];
    if (!std::isfinite(mass) || mass < 0.0 || mass > kMaxBodyMass)
      Fail({mfile, 0, where}, "expected a mass in [0, {}] kg, got {}", kMaxBodyMass, mass);
    for (int k = 0; k < 3; ++k) {
      const double I = m->body_inertia[3 * b + k];
      if (!std::isfinite(I) || I < 0.0 || I > kMaxBodyMass * 1e2)
        Fail({mfile, 0, where}, "expected finite, non-negative principal inertias, got {} {} {}",
             m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(m->geom_size[3 * g + k]) || std::abs(m->geom_size[3 * g + k]) > 1e3)
        Fail({mfile, 0, fmt::format("geom #{}", g)}, "expected finite sizes within 1000 m");
    }
  }

  // Floating base: the first joint must be a free joint.
  if (m->njnt == 0 || m->jnt_type[0] != mjJNT_FREE)
    Fail({mfile, 0, ""}, "the first joint must be a free joint (floating base)");
  const int root_body = m->jnt_bodyid[0];
  if (m->body_parentid[root_body] != 0)
    Fail({mfile, 0, ""}, "the free joint must be on a child of the world body");

  // Actuated joints: every other joint is a hinge with exactly one PD servo.
  for (int j = 1; j < m->njnt; ++j) {
    const char* jn = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string jname = jn ? jn : fmt::format("joint #{}", j);
    if (m->jnt_type[j] != mjJNT_HINGE)
      Fail({mfile, 0, jname}, "only hinge joints are supported besides the free base joint");
    if (!jn) Fail({mfile, 0, jname}, "every hinge joint needs a name");
    if (!m->jnt_limited[j]) Fail({mfile, 0, jname}, "joint has no range (set limited and range)");
    int act = -1;
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) {
        if (act >= 0) Fail({mfile, 0, jname}, "joint is driven by more than one actuator");
        act = a;
      }
    }
    if (act < 0) Fail({mfile, 0, jname}, "joint has no actuator (a PD servo is needed)");
    const double* g = m->actuator_gainprm + mjNGAIN * act;
    const double* b = m->actuator_biasprm + mjNBIAS * act;
    if (m->actuator_gaintype[act] != mjGAIN_FIXED || m->actuator_biastype[act] != mjBIAS_AFFINE ||
        b[0] != 0.0 || std::abs(b[1] + g[0]) > 1e-12 * std::max(1.0, g[0]) || g[0] <= 0.0 ||
        b[2] > 0.0 || m->actuator_gear[6 * act] != 1.0)
      Fail({mfile, 0, jname},
           "actuator is not a PD position servo (expected gainprm=\"kp\" biastype=\"affine\" "
           "biasprm=\"0 -kp -kv\", gear 1)");
    Joint jt;
    jt.name = jname;
    jt.joint_id = j;
    jt.qpos_adr = m->jnt_qposadr[j];
    jt.dof_adr = m->jnt_dofadr[j];
    jt.actuator_id = act;
    jt.lower = m->jnt_range[2 * j];
    jt.upper = m->jnt_range[2 * j + 1];
    jt.kp = g[0];
    jt.kv = -b[2];
    r.joint_index_[jname] = static_cast<int>(r.joints_.size());
    r.joints_.push_back(jt);
  }
  for (int a = 0; a < m->nu; ++a) {
    const bool used = std::any_of(r.joints_.begin(), r.joints_.end(),
                                  [a](const Joint& jt) { return jt.actuator_id == a; });
    if (!used) {
      const char* an = mj_id2name(m, mjOBJ_ACTUATOR, a);
      Fail({mfile, 0, an ? an : fmt::format("actuator #{}", a)},
           "actuator does not drive a hinge joint directly");
    }
  }

  // Limits: every actuated joint needs a velocity limit; torque from the MJCF force range,
  // which robot.yaml must agree with (or supplies when the actuator has none).
  for (const auto& [jname, spec] : limits) {
    if (!r.joint_index_.count(jname))
      Fail({file, spec.line, "limits." + jname},
           "unknown joint (not an actuated hinge joint of {})", r.model_file_.filename().string());
  }
  for (Joint& jt : r.joints_) {
    auto it = limits.find(jt.name);
    if (it == limits.end())
      y.Fail("limits",
             fmt::format("missing entry for joint '{}' (velocity limit needed)", jt.name));
    const LimitSpec& spec = it->second;
    jt.velocity_limit = spec.velocity;
    const int a = jt.actuator_id;
    double* fr = m->actuator_forcerange + 2 * a;
    if (m->actuator_forcelimited[a]) {
      if (std::abs(fr[0] + fr[1]) > 1e-9 || fr[1] <= 0)
        Fail({mfile, 0, jt.name}, "actuator force range must be symmetric, [-tau_max, tau_max]");
      if (spec.torque >= 0 && std::abs(spec.torque - fr[1]) > 1e-9)
        Fail({file, spec.line, "limits." + jt.name + ".torque"},
             "torque limit {} differs from the model's actuator force range {}", spec.torque,
             fr[1]);
      jt.torque_limit = fr[1];
    } else {
      if (spec.torque < 0)
        Fail({file, spec.line, "limits." + jt.name},
             "no torque limit: the actuator has no forcerange and robot.yaml gives no torque");
      m->actuator_forcelimited[a] = 1;
      fr[0] = -spec.torque;
      fr[1] = spec.torque;
      jt.torque_limit = spec.torque;
    }
  }

  // Frames: the six roles, each a site.
  {
    const YamlMap fm = y.Map("frames");
    for (const std::string& role : FrameRoles()) {
      const std::string site = fm.Get<std::string>(role);
      const int id = mj_name2id(m, mjOBJ_SITE, site.c_str());
      if (id < 0)
        fm.Fail(role,
                fmt::format("no site named '{}' in {}", site, r.model_file_.filename().string()));
      r.frames_[role] = site;
      r.frame_ids_[role] = id;
    }
    fm.Finish();
  }

  // Joint groups.
  {
    const YamlMap gm = y.Map("groups");
    for (const std::string& group : gm.Keys()) {
      if (group.empty() || group == "all")
        gm.Fail(group, "a group needs a name other than 'all' (the controller's every joint)");
      const YAML::Node list = gm.Node(group);
      if (!list.IsSequence()) gm.Fail(group, "expected a list of joint names");
      std::vector<int> members;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = fmt::format("groups.{}[{}]", group, i);
        if (!list[i].IsScalar()) Fail({file, LineOf(list[i]), key}, "expected a joint name");
        const std::string jname = list[i].as<std::string>();
        auto it = r.joint_index_.find(jname);
        if (it == r.joint_index_.end())
          Fail({file, LineOf(list[i]), key},
               "unknown joint '{}' (not an actuated hinge joint of {})", jname,
               r.model_file_.filename().string());
        if (std::find(members.begin(), members.end(), it->second) != members.end())
          Fail({file, LineOf(list[i]), key}, "joint '{}' is listed twice", jname);
        members.push_back(it->second);
      }
      std::sort(members.begin(), members.end());
      for (int idx : members) r.joints_[idx].groups.push_back(group);
      r.groups_[group] = members;
    }
  }

  // Home posture: listed joints in range; the rest 0, which must be in range too.
  Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  {
    const YamlMap hm = y.Map("home");
    std::set<std::string> listed;
    for (const std::string& jname : hm.Keys()) {
      auto it = r.joint_index_.find(jname);
      if (it == r.joint_index_.end())
        hm.Fail(jname, fmt::format("unknown joint (not an actuated hinge joint of {})",
                                   r.model_file_.filename().string()));
      const Joint& jt = r.joints_[it->second];
      q0[jt.qpos_adr] = hm.GetInRange(jname, jt.lower, jt.upper);
      listed.insert(jname);
    }
    for (const Joint& jt : r.joints_) {
      if (listed.count(jt.name)) continue;
      if (jt.lower > 0.0 || jt.upper < 0.0)
        y.Fail("home", fmt::format("joint '{}' is not listed and its default 0 is outside its "
                                   "range [{:.4f}, {:.4f}] rad",
                                   jt.name, jt.lower, jt.upper));
      q0[jt.qpos_adr] = 0.0;
    }
  }

  // Chains: ordered site or body names (a site wins over a body of the same name).
  std::map<std::string, std::vector<Point>> chain_points;
  {
    const YamlMap cm = y.Map("chains");
    for (const std::string& chain : cm.Keys()) {
      const YAML::Node list = cm.Node(chain);
      if (!list.IsSequence() || list.size() < 2)
        cm.Fail(chain, "expected a list of at least two body or site names");
      std::vector<std::string> names;
      std::vector<Point> points;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = fmt::format("chains.{}[{}]", chain, i);
        if (!list[i].IsScalar()) Fail({file, LineOf(list[i]), key}, "expected a body or site name");
        const std::string pname = list[i].as<std::string>();
        const int site = mj_name2id(m, mjOBJ_SITE, pname.c_str());
        const int body = mj_name2id(m, mjOBJ_BODY, pname.c_str());
        if (site < 0 && body < 0)
          Fail({file, LineOf(list[i]), key}, "no body or site named '{}' in {}", pname,
               r.model_file_.filename().string());
        names.push_back(pname);
        points.push_back(site >= 0 ? Point{true, site} : Point{false, body});
      }
      r.chains_[chain] = names;
      chain_points[chain] = points;
    }
  }
  y.Finish();

  // Place the base: soles on the floor, sole-centre midpoint at the origin.
  mjData* d = mj_makeData(m);
  const int lf = r.frame_ids_.at("left_foot");
  const int rf = r.frame_ids_.at("right_foot");
  for (int pass = 0; pass < 2; ++pass) {
    mju_copy(d->qpos, q0.data(), m->nq);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const double* pl = d->site_xpos + 3 * lf;
    const double* pr = d->site_xpos + 3 * rf;
    q0[0] -= 0.5 * (pl[0] + pr[0]);
    q0[1] -= 0.5 * (pl[1] + pr[1]);
    q0[2] -= std::min(pl[2], pr[2]);
  }
  mju_copy(d->qpos, q0.data(), m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  r.home_qpos_ = q0;

  r.mass_ = m->body_subtreemass[root_body];
  r.home_com_ = Vec3(d->subtree_com[3 * root_body], d->subtree_com[3 * root_body + 1],
                     d->subtree_com[3 * root_body + 2]);
  r.com_height_ = r.home_com_.z();
  r.height_ = 0.0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != root_body) continue;
    r.height_ = std::max(r.height_, GeomTop(m, d, g));
  }
  for (const auto& [chain, points] : chain_points) {
    double len = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i)
      len += (PointPosition(d, points[i]) - PointPosition(d, points[i - 1])).norm();
    r.chain_lengths_[chain] = len;
  }
  mj_deleteData(d);

  return r;
}

int RobotModel::JointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end())
    throw Error({yaml_file_.string(), 0, name}, "unknown actuated joint");
  return it->second;
}

int RobotModel::FrameId(const std::string& role) const {
  auto it = frame_ids_.find(role);
  if (it == frame_ids_.end())
    throw Error({yaml_file_.string(), 0, role},
                fmt::format("unknown frame role (expected one of {})", JoinNames(FrameRoles())));
  return it->second;
}

std::vector<int> RobotModel::GroupJoints(const std::string& group) const {
  auto it = groups_.find(group);
  if (it == groups_.end())
    throw Error({yaml_file_.string(), 0, "groups"},
                fmt::format("unknown joint group '{}' (the robot's groups: {})", group,
                            JoinNames(GroupNames())));
  return it->second;
}

std::vector<std::string> RobotModel::GroupNames() const {
  std::vector<std::string> names;
  for (const auto& [name, members] : groups_) names.push_back(name);
  return names;
}

double RobotModel::ChainLength(const std::string& chain) const {
  auto it = chain_lengths_.find(chain);
  if (it == chain_lengths_.end()) throw Error({yaml_file_.string(), 0, chain}, "unknown chain");
  return it->second;
}

}  // namespace wbmo::robot
