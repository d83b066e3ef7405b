#include "wbmo/sim/export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include "wbmo/common/error.h"
#include "wbmo/robot/mjcf.h"

namespace wbmo::sim {
namespace {

namespace fs = std::filesystem;
using Meta = std::vector<std::pair<std::string, std::string>>;

// Largest difference between a key's qpos as MuJoCo reads it back and the sample's: MuJoCo
// normalizes the base quaternion of a key, which moves a unit quaternion by a few ulp.
constexpr double kKeyTolerance = 1e-12;

std::string Num(double v) { return fmt::format("{:.17g}", v); }

template <typename Row>
std::string Numbers(const Row& row) {
  std::string out;
  for (Eigen::Index i = 0; i < row.size(); ++i) {
    if (i > 0) out += ' ';
    out += Num(row[i]);
  }
  return out;
}

// What every file says about the samples, after the caller's `meta`.
Meta Facts(const ExportedMotion& m, const Meta& meta) {
  Meta out = meta;
  out.emplace_back("samples", std::to_string(m.ticks.size()));
  out.emplace_back("rate_hz", fmt::format("{:g}", m.rate));
  out.emplace_back("control_ticks_per_sample", std::to_string(m.stride));
  out.emplace_back("t_end_s", fmt::format("{:g}", m.time[m.time.size() - 1]));
  out.emplace_back("clamped_positions", std::to_string(m.clamped));
  if (m.clamped > 0) {
    out.emplace_back("largest_clamp_rad", fmt::format("{:.6g}", m.max_clamp));
    out.emplace_back("largest_clamp_joint", m.max_clamp_joint);
    out.emplace_back("largest_clamp_t_s", fmt::format("{:g}", m.max_clamp_time));
  }
  return out;
}

// Throws for a non-finite logged value: an unstable roll-out cannot be exported.
void CheckFinite(double v, const char* what, const std::string& joint, double t) {
  if (std::isfinite(v)) return;
  Fail({}, "the roll-out's {}{} at t = {:g} s is {}: a diverged roll-out cannot be exported", what,
       joint.empty() ? std::string() : " of joint " + joint, t, v);
}

std::ofstream OpenForWriting(const fs::path& file) {
  std::ofstream out(file);
  if (!out) Fail({file.string(), 0, ""}, "cannot write file");
  return out;
}

void EmitDuration(YAML::Emitter& out, double t) {
  const auto [sec, nanosec] = SecNanosec(t);
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "sec" << YAML::Value << sec << YAML::Key
      << "nanosec" << YAML::Value << nanosec << YAML::EndMap;
}

template <typename Row>
void EmitNumbers(YAML::Emitter& out, const Row& row) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < row.size(); ++i) out << row[i];
  out << YAML::EndSeq;
}

// The XML comment: no "--" inside a comment.
std::string CommentText(const std::string& text) {
  std::string out = text;
  for (std::size_t p; (p = out.find("--")) != std::string::npos;) out.replace(p, 2, "- -");
  return out;
}

// Removes the model's own keys (<keyframe> sections and size/@nkey): the file's keys are the
// motion's.
void RemoveKeys(tinyxml2::XMLElement* root) {
  for (tinyxml2::XMLElement* e = root->FirstChildElement("keyframe"); e != nullptr;) {
    tinyxml2::XMLElement* next = e->NextSiblingElement("keyframe");
    root->DeleteChild(e);
    e = next;
  }
  for (tinyxml2::XMLElement* e = root->FirstChildElement("size"); e != nullptr;
       e = e->NextSiblingElement("size"))
    e->DeleteAttribute("nkey");
}

// Loads the written file with MuJoCo and compares its keys with the samples.
void CheckKeyframes(const fs::path& file, const ExportedMotion& m) {
  const robot::MjModelPtr loaded = robot::LoadMjcfFile(file);
  const auto n = static_cast<int>(m.ticks.size());
  if (loaded->nkey != n)
    Fail({file.string(), 0, "keyframe"}, "MuJoCo reads {} keys, {} were written", loaded->nkey, n);
  if (loaded->nq != m.qpos.cols())
    Fail({file.string(), 0, ""}, "MuJoCo reads nq = {}, the motion has {}", loaded->nq,
         m.qpos.cols());
  for (int k = 0; k < n; ++k) {
    double worst = std::abs(loaded->key_time[k] - m.time[k]);
    for (Eigen::Index i = 0; i < m.qpos.cols(); ++i)
      worst = std::max(worst, std::abs(loaded->key_qpos[k * loaded->nq + i] - m.qpos(k, i)));
    if (!(worst <= kKeyTolerance))
      Fail({file.string(), 0, fmt::format("key {}", k)},
           "MuJoCo reads this key {} away from the sample written", worst);
  }
}

}  // namespace

std::pair<long long, long long> SecNanosec(double t) {
  long long sec = static_cast<long long>(std::floor(t));
  long long nanosec = std::llround((t - static_cast<double>(sec)) * 1e9);
  if (nanosec >= 1000000000LL) {
    sec += 1;
    nanosec -= 1000000000LL;
  }
  return {sec, nanosec};
}

std::vector<int> ExportTicks(const RolloutLog& log, double rate) {
  if (log.steps <= 0) Fail({}, "the roll-out recorded no control tick: nothing to export");
  if (!std::isfinite(log.control_period) || !(log.control_period > 0.0))
    Fail({}, "the roll-out log has no control period");
  if (!std::isfinite(rate) || !(rate > 0.0))
    Fail({}, "expected an export rate > 0 Hz, got {}", rate);
  const double per_sample =
      std::clamp(1.0 / (rate * log.control_period), 1.0, static_cast<double>(log.steps));
  const int stride = std::max(1, static_cast<int>(std::lround(per_sample)));
  std::vector<int> ticks;
  for (int k = 0; k < log.steps; k += stride) ticks.push_back(k);
  if (ticks.back() != log.steps - 1) ticks.push_back(log.steps - 1);
  return ticks;
}

ExportedMotion ExtractMotion(const robot::RobotModel& model, const RolloutLog& log,
                             const std::vector<int>& ticks, const std::vector<MocapTrack>& mocap) {
  const mjModel* mj = model.mj();
  const auto& joints = model.joints();
  const auto nj = static_cast<Eigen::Index>(joints.size());
  std::vector<std::string> names;
  for (const auto& j : joints) names.push_back(j.name);
  if (log.joint_names != names || log.nq != mj->nq || log.nv != mj->nv ||
      log.qpos.cols() != mj->nq || log.qvel.cols() != mj->nv || log.tau.cols() != nj ||
      log.tau_limit.cols() != nj || log.q_target.cols() != nj)
    Fail({model.yaml_file().string(), 0, ""}, "the roll-out log is not of this robot's model");
  if (ticks.empty()) Fail({}, "no sample to export");
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (ticks[i] < 0 || ticks[i] >= log.steps)
      Fail({}, "sample tick {} outside the {} recorded ticks", ticks[i], log.steps);
    if (i > 0 && !(log.time[ticks[i]] > log.time[ticks[i - 1]]))
      Fail({}, "sample times do not increase at tick {}", ticks[i]);
  }
  for (const MocapTrack& t : mocap) {
    if (t.mocap_id < 0 || t.mocap_id >= mj->nmocap || t.positions == nullptr ||
        t.positions->cols() != 3 || t.positions->rows() < log.steps)
      Fail({}, "mocap track {}: not a mocap body of the model with a position per tick",
           t.mocap_id);
  }
  if (mj->njnt == 0 || mj->jnt_type[0] != mjJNT_FREE)
    Fail({model.model_file().string(), 0, ""}, "the model's first joint is not a free joint");

  ExportedMotion m;
  m.joint_names = names;
  const char* base = mj_id2name(mj, mjOBJ_BODY, mj->jnt_bodyid[0]);
  m.base_body = base ? base : "base";
  m.ticks = ticks;
  m.stride = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  m.rate = 1.0 / (m.stride * log.control_period);
  const auto n = static_cast<Eigen::Index>(ticks.size());
  m.time.resize(n);
  m.base.resize(n, 7);
  m.q.resize(n, nj);
  m.dq.resize(n, nj);
  m.tau.resize(n, nj);
  m.tau_limit.resize(n, nj);
  m.qpos.resize(n, mj->nq);
  m.qvel.resize(n, mj->nv);
  m.ctrl = MatRM::Zero(n, mj->nu);
  m.mocap_pos.resize(n, 3 * mj->nmocap);
  m.mocap_quat.resize(n, 4 * mj->nmocap);

  // The mocap bodies' model poses, for the bodies without a track.
  Vec pos0(3 * mj->nmocap), quat0(4 * mj->nmocap);
  for (int b = 0; b < mj->nbody; ++b) {
    const int id = mj->body_mocapid[b];
    if (id < 0) continue;
    for (int i = 0; i < 3; ++i) pos0[3 * id + i] = mj->body_pos[3 * b + i];
    for (int i = 0; i < 4; ++i) quat0[4 * id + i] = mj->body_quat[4 * b + i];
  }

  for (Eigen::Index s = 0; s < n; ++s) {
    const int k = ticks[static_cast<std::size_t>(s)];
    const double t = log.time[k];
    CheckFinite(t, "time", "", t);
    m.time[s] = t;
    for (Eigen::Index i = 0; i < mj->nq; ++i) CheckFinite(log.qpos(k, i), "qpos", "", t);
    for (Eigen::Index i = 0; i < mj->nv; ++i) CheckFinite(log.qvel(k, i), "qvel", "", t);
    m.qpos.row(s) = log.qpos.row(k);
    m.qvel.row(s) = log.qvel.row(k);
    m.base.row(s) = log.qpos.row(k).head(7);
    for (Eigen::Index j = 0; j < nj; ++j) {
      const robot::Joint& jt = joints[static_cast<std::size_t>(j)];
      CheckFinite(log.tau(k, j), "actuator torque", jt.name, t);
      CheckFinite(log.tau_limit(k, j), "joint-limit torque", jt.name, t);
      CheckFinite(log.q_target(k, j), "servo target", jt.name, t);
      // The measured angle, clamped into the joint's range.
      const double measured = log.qpos(k, jt.qpos_adr);
      const double angle = std::clamp(measured, jt.lower, jt.upper);
      if (angle != measured) {
        ++m.clamped;
        if (std::abs(angle - measured) > m.max_clamp) {
          m.max_clamp = std::abs(angle - measured);
          m.max_clamp_joint = jt.name;
          m.max_clamp_time = t;
        }
      }
      m.q(s, j) = angle;
      m.qpos(s, jt.qpos_adr) = angle;
      m.dq(s, j) = log.qvel(k, jt.dof_adr);
      m.tau(s, j) = log.tau(k, j);
      m.tau_limit(s, j) = log.tau_limit(k, j);
      if (jt.actuator_id >= 0 && jt.actuator_id < mj->nu)
        m.ctrl(s, jt.actuator_id) = log.q_target(k, j);
    }
    m.mocap_pos.row(s) = pos0.transpose();
    m.mocap_quat.row(s) = quat0.transpose();
    for (const MocapTrack& track : mocap) {
      for (int i = 0; i < 3; ++i) {
        const double p = (*track.positions)(k, i);
        CheckFinite(p, "mocap position", "", t);
        m.mocap_pos(s, 3 * track.mocap_id + i) = p;
      }
    }
  }
  return m;
}

Table MotionTable(const ExportedMotion& m, const Meta& meta) {
  Table t;
  t.columns = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (const char* prefix : {"q:", "dq:", "tau:", "tau_limit:"})
    for (const auto& j : m.joint_names) t.columns.push_back(prefix + j);
  const Eigen::Index n = m.time.size(), nj = m.q.cols();
  t.data.resize(n, static_cast<Eigen::Index>(t.columns.size()));
  t.data.col(0) = m.time;
  t.data.middleCols(1, 7) = m.base;
  t.data.middleCols(8, nj) = m.q;
  t.data.middleCols(8 + nj, nj) = m.dq;
  t.data.middleCols(8 + 2 * nj, nj) = m.tau;
  t.data.middleCols(8 + 3 * nj, nj) = m.tau_limit;
  t.SetMeta("what", "wbmo export: a roll-out's samples (sim/export.h)");
  for (const auto& [key, value] : Facts(m, meta)) t.SetMeta(key, value);
  return t;
}

void WriteMotionCsv(const fs::path& file, const ExportedMotion& m, const Meta& meta) {
  WriteCsv(file, MotionTable(m, meta));
}

void WriteJointTrajectoryYaml(const fs::path& file, const ExportedMotion& m, const Meta& meta) {
  for (Eigen::Index s = 1; s < m.time.size(); ++s)
    if (!(SecNanosec(m.time[s]) > SecNanosec(m.time[s - 1])))
      Fail({file.string(), 0, "points"}, "sample times closer than a nanosecond at t = {} s",
           m.time[s]);
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "wbmo export: trajectory_msgs/JointTrajectory (effort = actuator torque, N m); "
      "base_pose: the floating base per point (not part of JointTrajectory); sim/export.h");
  out << YAML::BeginMap;
  out << YAML::Key << "header" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "stamp" << YAML::Value;
  EmitDuration(out, 0.0);
  out << YAML::Key << "frame_id" << YAML::Value << "world" << YAML::EndMap;
  out << YAML::Key << "joint_names" << YAML::Value << YAML::Flow << m.joint_names;
  out << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
  for (Eigen::Index s = 0; s < m.time.size(); ++s) {
    out << YAML::BeginMap;
    out << YAML::Key << "positions" << YAML::Value;
    EmitNumbers(out, m.q.row(s));
    out << YAML::Key << "velocities" << YAML::Value;
    EmitNumbers(out, m.dq.row(s));
    out << YAML::Key << "accelerations" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << YAML::EndSeq;
    out << YAML::Key << "effort" << YAML::Value;
    EmitNumbers(out, m.tau.row(s));
    out << YAML::Key << "time_from_start" << YAML::Value;
    EmitDuration(out, m.time[s]);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "base_pose" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "frame_id" << YAML::Value << "world";
  out << YAML::Key << "child_frame_id" << YAML::Value << m.base_body;
  out << YAML::Key << "poses" << YAML::Value << YAML::BeginSeq;
  for (Eigen::Index s = 0; s < m.time.size(); ++s) {
    out << YAML::BeginMap << YAML::Key << "time_from_start" << YAML::Value;
    EmitDuration(out, m.time[s]);
    out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "x" << YAML::Value << m.base(s, 0) << YAML::Key << "y" << YAML::Value
        << m.base(s, 1) << YAML::Key << "z" << YAML::Value << m.base(s, 2) << YAML::EndMap;
    // geometry_msgs/Quaternion order x, y, z, w (MuJoCo's qpos holds w, x, y, z).
    out << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "x" << YAML::Value << m.base(s, 4) << YAML::Key << "y" << YAML::Value
        << m.base(s, 5) << YAML::Key << "z" << YAML::Value << m.base(s, 6) << YAML::Key << "w"
        << YAML::Value << m.base(s, 3) << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  out << YAML::Key << "wbmo" << YAML::Value << YAML::BeginMap;
  for (const auto& [key, value] : Facts(m, meta)) out << YAML::Key << key << YAML::Value << value;
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) Fail({file.string(), 0, ""}, "YAML emitter: {}", out.GetLastError());
  std::ofstream f = OpenForWriting(file);
  f << out.c_str() << "\n";
  if (!f) Fail({file.string(), 0, ""}, "write failed");
}

void WriteKeyframesXml(const fs::path& file, const robot::RobotModel& model,
                       const ExportedMotion& m, const Meta& meta) {
  if (model.mjcf().empty())
    Fail({model.model_file().string(), 0, ""},
         "MuJoCo could not write this model back as MJCF when it was loaded: no keyframes");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(model.mjcf().c_str(), model.mjcf().size()) != tinyxml2::XML_SUCCESS)
    Fail({model.model_file().string(), 0, ""}, "MuJoCo's MJCF of the model does not parse: {}",
         doc.ErrorStr());
  tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "mujoco") != 0)
    Fail({model.model_file().string(), 0, ""}, "MuJoCo's MJCF of the model has no <mujoco> root");
  RemoveKeys(root);

  std::string comment = fmt::format(
      " wbmo export: the model of {} with one key per sample of the roll-out (sim/export.h).\n"
      "     View: mujoco-simulate keyframes.xml, pause, pick the key (Simulation > Key), Load "
      "key.\n",
      model.yaml_file().string());
  for (const auto& [key, value] : Facts(m, meta))
    comment += fmt::format("     {}: {}\n", key, value);
  doc.InsertFirstChild(doc.NewComment(CommentText(comment + "  ").c_str()));

  tinyxml2::XMLElement* keyframe = root->InsertNewChildElement("keyframe");
  for (Eigen::Index s = 0; s < m.time.size(); ++s) {
    tinyxml2::XMLElement* key = keyframe->InsertNewChildElement("key");
    key->SetAttribute("time", Num(m.time[s]).c_str());
    key->SetAttribute("qpos", Numbers(m.qpos.row(s)).c_str());
    key->SetAttribute("qvel", Numbers(m.qvel.row(s)).c_str());
    if (m.ctrl.cols() > 0) key->SetAttribute("ctrl", Numbers(m.ctrl.row(s)).c_str());
    if (m.mocap_pos.cols() > 0) {
      key->SetAttribute("mpos", Numbers(m.mocap_pos.row(s)).c_str());
      key->SetAttribute("mquat", Numbers(m.mocap_quat.row(s)).c_str());
    }
  }
  if (doc.SaveFile(file.string().c_str()) != tinyxml2::XML_SUCCESS)
    Fail({file.string(), 0, ""}, "cannot write file: {}", doc.ErrorStr());
  CheckKeyframes(file, m);
}

void MakeExportFolder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    Fail({folder.string(), 0, ""}, "cannot create the output folder{}",
         ec ? ": " + ec.message() : std::string(" (a file of that name exists)"));
}

ExportResult ExportMotion(const robot::RobotModel& model, const RolloutLog& log,
                          const fs::path& folder, const ExportOptions& options) {
  MakeExportFolder(folder);
  ExportResult r;
  r.motion = ExtractMotion(model, log, ExportTicks(log, options.rate), options.mocap);
  r.csv = folder / "trajectory.csv";
  r.yaml = folder / "trajectory.yaml";
  r.keyframes = folder / "keyframes.xml";
  WriteMotionCsv(r.csv, r.motion, options.meta);
  WriteJointTrajectoryYaml(r.yaml, r.motion, options.meta);
  WriteKeyframesXml(r.keyframes, model, r.motion, options.meta);
  return r;
}

}  // namespace wbmo::sim
