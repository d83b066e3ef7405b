#include "wbmo/robot/robot_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"
#include "wbmo/robot/mjcf.h"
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

// Heaviest plausible body of a robot, kg.
constexpr double kMaxBodyMass = 1e4;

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

// ---------------------------------------------------------------------------------------------
// The steps of RobotModel::Load, in order. Each throws wbmo::Error naming the file, line and
// key of the first problem it finds.
// ---------------------------------------------------------------------------------------------

// The files of a robot as the error messages name them.
struct SourceFiles {
  std::string yaml;        // robot.yaml
  std::string model;       // the MJCF or URDF file
  std::string model_name;  // its file name, in "not ... of <model_name>" messages
};

// Step 1: the robot.yaml of a folder, or the file itself; it must exist.
fs::path FindRobotYaml(const fs::path& robot_yaml_or_folder) {
  fs::path yaml_file = robot_yaml_or_folder;
  std::error_code ec;
  if (fs::is_directory(yaml_file, ec)) yaml_file /= "robot.yaml";
  if (!fs::exists(yaml_file, ec))
    Fail({yaml_file.string(), 0, ""},
         "no such robot description (expected a robot folder or its "
         "robot.yaml)");
  return yaml_file;
}

// Step 2: per-joint limits from robot.yaml (needed before loading a URDF).
std::map<std::string, LimitSpec> ReadLimits(const YamlMap& y) {
  std::map<std::string, LimitSpec> limits;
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
  return limits;
}

// Step 3: the MuJoCo model: MJCF directly; URDF converted (free joint + PD servos from the
// limits, robot.yaml's frame names become sites on the bodies of the same name). The caller
// owns the model. *mjcf: the model written back by MuJoCo under the same lock ("" when it
// cannot be written; the exports say so).
mjModel* LoadMujocoModel(const YamlMap& y, const fs::path& model_file,
                         const std::map<std::string, LimitSpec>& limits, const SourceFiles& files,
                         std::string* mjcf) {
  std::string ext = model_file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool urdf = ext == ".urdf";
  for (const auto& [jname, spec] : limits) {
    if (!urdf && (spec.kp >= 0 || spec.kv >= 0))
      Fail({files.yaml, spec.line, "limits." + jname},
           "kp/kv are only for URDF models; an MJCF model has its servo gains in its actuators");
  }
  mjModel* raw = nullptr;
  if (urdf) {
    std::map<std::string, UrdfServo> servos;
    for (const auto& [jname, spec] : limits) {
      if (spec.torque < 0)
        Fail({files.yaml, spec.line, "limits." + jname},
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
    const std::lock_guard<std::mutex> lock(MujocoXmlMutex());
    raw = LoadUrdfAsMjcf(model_file, servos, site_bodies);
    *mjcf = LastModelAsMjcf(raw, nullptr);
  } else {
    char err[1024] = "";
    const std::lock_guard<std::mutex> lock(MujocoXmlMutex());
    raw = mj_loadXML(model_file.string().c_str(), nullptr, err, sizeof(err));
    if (!raw) Fail({files.model, 0, ""}, "MuJoCo cannot load the model: {}", err);
    *mjcf = LastModelAsMjcf(raw, nullptr);
  }
  return raw;
}

// Step 4: physical plausibility (timestep, gravity, masses, inertias, geom sizes): MuJoCo
// accepts implausible values, then resets the state at every step.
void CheckPhysics(const mjModel* m, const std::string& mfile) {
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
}

// Step 5: the floating base: the first joint must be a free joint on a child of the world
// body. Returns that body (the root of the robot).
int FindRootBody(const mjModel* m, const std::string& mfile) {
  if (m->njnt == 0 || m->jnt_type[0] != mjJNT_FREE)
    Fail({mfile, 0, ""}, "the first joint must be a free joint (floating base)");
  const int root_body = m->jnt_bodyid[0];
  if (m->body_parentid[root_body] != 0)
    Fail({mfile, 0, ""}, "the free joint must be on a child of the world body");
  return root_body;
}

// Step 6: the actuated joints: every joint but the base is a named, limited hinge with exactly
// one PD position servo, and every actuator drives one of them. Limits and groups are left for
// steps 7 and 9.
std::vector<Joint> ReadJoints(const mjModel* m, const std::string& mfile) {
  std::vector<Joint> joints;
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
    joints.push_back(jt);
  }
  for (int a = 0; a < m->nu; ++a) {
    const bool used = std::any_of(joints.begin(), joints.end(),
                                  [a](const Joint& jt) { return jt.actuator_id == a; });
    if (!used) {
      const char* an = mj_id2name(m, mjOBJ_ACTUATOR, a);
      Fail({mfile, 0, an ? an : fmt::format("actuator #{}", a)},
           "actuator does not drive a hinge joint directly");
    }
  }
  return joints;
}

// Step 7: the limits of every actuated joint: a velocity limit from robot.yaml; the torque
// limit from the MJCF force range, which robot.yaml must agree with, or from robot.yaml, which
// then becomes the actuator's force range in `m`.
void ApplyLimits(const YamlMap& y, const std::map<std::string, LimitSpec>& limits,
                 const std::map<std::string, int>& joint_index, const SourceFiles& files,
                 mjModel* m, std::vector<Joint>* joints) {
  for (const auto& [jname, spec] : limits) {
    if (!joint_index.count(jname))
      Fail({files.yaml, spec.line, "limits." + jname},
           "unknown joint (not an actuated hinge joint of {})", files.model_name);
  }
  for (Joint& jt : *joints) {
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
        Fail({files.model, 0, jt.name},
             "actuator force range must be symmetric, [-tau_max, tau_max]");
      if (spec.torque >= 0 && std::abs(spec.torque - fr[1]) > 1e-9)
        Fail({files.yaml, spec.line, "limits." + jt.name + ".torque"},
             "torque limit {} differs from the model's actuator force range {}", spec.torque,
             fr[1]);
      jt.torque_limit = fr[1];
    } else {
      if (spec.torque < 0)
        Fail({files.yaml, spec.line, "limits." + jt.name},
             "no torque limit: the actuator has no forcerange and robot.yaml gives no torque");
      m->actuator_forcelimited[a] = 1;
      fr[0] = -spec.torque;
      fr[1] = spec.torque;
      jt.torque_limit = spec.torque;
    }
  }
}

// Step 8: the frames: each of the six roles names a site of the model.
void ReadFrames(const YamlMap& y, const mjModel* m, const SourceFiles& files,
                std::map<std::string, std::string>* frames, std::map<std::string, int>* frame_ids) {
  const YamlMap fm = y.Map("frames");
  for (const std::string& role : FrameRoles()) {
    const std::string site = fm.Get<std::string>(role);
    const int id = mj_name2id(m, mjOBJ_SITE, site.c_str());
    if (id < 0) fm.Fail(role, fmt::format("no site named '{}' in {}", site, files.model_name));
    (*frames)[role] = site;
    (*frame_ids)[role] = id;
  }
  fm.Finish();
}

// Step 9: the joint groups: group -> indices into `joints` (sorted); each member joint gets
// the group's name.
std::map<std::string, std::vector<int>> ReadGroups(const YamlMap& y,
                                                   const std::map<std::string, int>& joint_index,
                                                   const SourceFiles& files,
                                                   std::vector<Joint>* joints) {
  std::map<std::string, std::vector<int>> groups;
  const YamlMap gm = y.Map("groups");
  for (const std::string& group : gm.Keys()) {
    if (group.empty() || group == "all")
      gm.Fail(group, "a group needs a name other than 'all' (the controller's every joint)");
    const YAML::Node list = gm.Node(group);
    if (!list.IsSequence()) gm.Fail(group, "expected a list of joint names");
    std::vector<int> members;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = fmt::format("groups.{}[{}]", group, i);
      if (!list[i].IsScalar()) Fail({files.yaml, LineOf(list[i]), key}, "expected a joint name");
      const std::string jname = list[i].as<std::string>();
      auto it = joint_index.find(jname);
      if (it == joint_index.end())
        Fail({files.yaml, LineOf(list[i]), key},
             "unknown joint '{}' (not an actuated hinge joint of {})", jname, files.model_name);
      if (std::find(members.begin(), members.end(), it->second) != members.end())
        Fail({files.yaml, LineOf(list[i]), key}, "joint '{}' is listed twice", jname);
      members.push_back(it->second);
    }
    std::sort(members.begin(), members.end());
    for (int idx : members) (*joints)[idx].groups.push_back(group);
    groups[group] = members;
  }
  return groups;
}

// Step 10: the home posture (nq, the base as in the model's qpos0): listed joints in range;
// the rest 0, which must be in range too.
Eigen::VectorXd ReadHome(const YamlMap& y, const mjModel* m,
                         const std::map<std::string, int>& joint_index,
                         const std::vector<Joint>& joints, const SourceFiles& files) {
  Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  const YamlMap hm = y.Map("home");
  std::set<std::string> listed;
  for (const std::string& jname : hm.Keys()) {
    auto it = joint_index.find(jname);
    if (it == joint_index.end())
      hm.Fail(jname,
              fmt::format("unknown joint (not an actuated hinge joint of {})", files.model_name));
    const Joint& jt = joints[it->second];
    q0[jt.qpos_adr] = hm.GetInRange(jname, jt.lower, jt.upper);
    listed.insert(jname);
  }
  for (const Joint& jt : joints) {
    if (listed.count(jt.name)) continue;
    if (jt.lower > 0.0 || jt.upper < 0.0)
      y.Fail("home", fmt::format("joint '{}' is not listed and its default 0 is outside its "
                                 "range [{:.4f}, {:.4f}] rad",
                                 jt.name, jt.lower, jt.upper));
    q0[jt.qpos_adr] = 0.0;
  }
  return q0;
}

// Step 11: the chains: ordered site or body names (a site wins over a body of the same name).
// Fills chain -> names and returns chain -> points.
std::map<std::string, std::vector<Point>> ReadChains(
    const YamlMap& y, const mjModel* m, const SourceFiles& files,
    std::map<std::string, std::vector<std::string>>* chains) {
  std::map<std::string, std::vector<Point>> chain_points;
  const YamlMap cm = y.Map("chains");
  for (const std::string& chain : cm.Keys()) {
    const YAML::Node list = cm.Node(chain);
    if (!list.IsSequence() || list.size() < 2)
      cm.Fail(chain, "expected a list of at least two body or site names");
    std::vector<std::string> names;
    std::vector<Point> points;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = fmt::format("chains.{}[{}]", chain, i);
      if (!list[i].IsScalar())
        Fail({files.yaml, LineOf(list[i]), key}, "expected a body or site name");
      const std::string pname = list[i].as<std::string>();
      const int site = mj_name2id(m, mjOBJ_SITE, pname.c_str());
      const int body = mj_name2id(m, mjOBJ_BODY, pname.c_str());
      if (site < 0 && body < 0)
        Fail({files.yaml, LineOf(list[i]), key}, "no body or site named '{}' in {}", pname,
             files.model_name);
      names.push_back(pname);
      points.push_back(site >= 0 ? Point{true, site} : Point{false, body});
    }
    (*chains)[chain] = names;
    chain_points[chain] = points;
  }
  return chain_points;
}

// Step 12: places the base in q0: soles on the floor, sole-centre midpoint at the origin (two
// passes of moving the base by the feet's offset); leaves d's kinematics at the final q0.
void PlaceBase(const mjModel* m, int left_foot_site, int right_foot_site, Eigen::VectorXd* q,
               mjData* d) {
  Eigen::VectorXd& q0 = *q;
  for (int pass = 0; pass < 2; ++pass) {
    mju_copy(d->qpos, q0.data(), m->nq);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const double* pl = d->site_xpos + 3 * left_foot_site;
    const double* pr = d->site_xpos + 3 * right_foot_site;
    q0[0] -= 0.5 * (pl[0] + pr[0]);
    q0[1] -= 0.5 * (pl[1] + pr[1]);
    q0[2] -= std::min(pl[2], pr[2]);
  }
  mju_copy(d->qpos, q0.data(), m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

// Sum of the distances between consecutive chain points in d's kinematics, m.
double ChainPointsLength(const mjData* d, const std::vector<Point>& points) {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i)
    len += (PointPosition(d, points[i]) - PointPosition(d, points[i - 1])).norm();
  return len;
}

// Height at home: the top of the highest geom of the robot (the root body's tree) above the
// floor, from d's kinematics, m.
double RobotHeight(const mjModel* m, const mjData* d, int root_body) {
  double height = 0.0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != root_body) continue;
    height = std::max(height, GeomTop(m, d, g));
  }
  return height;
}

}  // namespace

RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::Load(const fs::path& robot_yaml_or_folder,
                            const std::function<void(mjModel*)>& edit) {
  InstallMujocoHandlers();
  RobotModel r;
  // robot.yaml, the robot's name and its model file.
  const fs::path yaml_file = FindRobotYaml(robot_yaml_or_folder);
  r.yaml_file_ = yaml_file;
  const YamlMap y = YamlMap::LoadFile(yaml_file);
  r.name_ = y.Get<std::string>("name", yaml_file.parent_path().filename().string());
  r.model_file_ = y.GetPath("model");
  std::error_code ec;
  if (!fs::is_regular_file(r.model_file_, ec))
    y.Fail("model", fmt::format("model file '{}' does not exist", r.model_file_.string()));
  const SourceFiles files{yaml_file.string(), r.model_file_.string(),
                          r.model_file_.filename().string()};

  // The MuJoCo model and its checks.
  const std::map<std::string, LimitSpec> limits = ReadLimits(y);
  r.model_.reset(LoadMujocoModel(y, r.model_file_, limits, files, &r.mjcf_));
  mjModel* m = r.model_.get();
  if (edit) edit(m);
  CheckPhysics(m, files.model);
  const int root_body = FindRootBody(m, files.model);

  // Joints and limits.
  r.joints_ = ReadJoints(m, files.model);
  for (std::size_t i = 0; i < r.joints_.size(); ++i)
    r.joint_index_[r.joints_[i].name] = static_cast<int>(i);
  ApplyLimits(y, limits, r.joint_index_, files, m, &r.joints_);

  // Frames, groups, home posture, chains; no other key.
  ReadFrames(y, m, files, &r.frames_, &r.frame_ids_);
  r.groups_ = ReadGroups(y, r.joint_index_, files, &r.joints_);
  Eigen::VectorXd q0 = ReadHome(y, m, r.joint_index_, r.joints_, files);
  const std::map<std::string, std::vector<Point>> chain_points =
      ReadChains(y, m, files, &r.chains_);
  y.Finish();

  // Home: the base placed, mass, CoM, height, chain lengths.
  mjData* d = mj_makeData(m);
  PlaceBase(m, r.frame_ids_.at("left_foot"), r.frame_ids_.at("right_foot"), &q0, d);
  r.home_qpos_ = q0;
  r.mass_ = m->body_subtreemass[root_body];
  r.home_com_ = Vec3(d->subtree_com[3 * root_body], d->subtree_com[3 * root_body + 1],
                     d->subtree_com[3 * root_body + 2]);
  r.com_height_ = r.home_com_.z();
  r.height_ = RobotHeight(m, d, root_body);
  for (const auto& [chain, points] : chain_points)
    r.chain_lengths_[chain] = ChainPointsLength(d, points);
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
