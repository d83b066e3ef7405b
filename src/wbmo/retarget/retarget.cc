#include "wbmo/retarget/retarget.h"

#include <filesystem>

#include "wbmo/common/data_dir.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/body_model.h"
#include "wbmo/mocap/floor_frame.h"
#include "wbmo/retarget/body_points.h"
#include "wbmo/robot/robot_data.h"

namespace wbmo::retarget {
namespace {

using mocap::PointPosition;

double Distance(const mocap::Recording& rec, const mocap::SkeletonRoles& roles,
                const std::string& a, const std::string& b, int frame) {
  return (PointPosition(rec, roles.at(a), frame) - PointPosition(rec, roles.at(b), frame)).norm();
}

// Path relative to the data folder (common/data_dir.h) when the file lies inside it, so a
// shipped recording has the same name wherever wbmo is installed.
std::string SourceName(const std::filesystem::path& file) {
  const auto data = FindDataDir();
  if (!data) return file.string();
  std::error_code ec;
  const auto abs = std::filesystem::weakly_canonical(file, ec);
  const auto root = std::filesystem::weakly_canonical(*data, ec);
  const auto rel = abs.lexically_relative(root);
  if (!ec && !rel.empty() && rel.native()[0] != '.') return rel.generic_string();
  return file.string();
}

}  // namespace

std::map<std::string, double> HumanChainLengths(const mocap::Recording& rec,
                                                const mocap::SkeletonRoles& roles, int frame) {
  const double floor = mocap::LowestFootPoint(rec, roles, frame);
  double leg = 0.0, arm = 0.0;
  for (const std::string s : {"left_", "right_"}) {
    leg += 0.5 * (Distance(rec, roles, s + "hip", s + "knee", frame) +
                  Distance(rec, roles, s + "knee", s + "ankle", frame) +
                  (PointPosition(rec, roles.at(s + "ankle"), frame).z() - floor));
    arm += 0.5 * (Distance(rec, roles, s + "shoulder", s + "elbow", frame) +
                  Distance(rec, roles, s + "elbow", s + "wrist", frame) +
                  Distance(rec, roles, s + "wrist", s + "hand", frame));
  }
  const Vec3 shoulders = 0.5 * (PointPosition(rec, roles.at("left_shoulder"), frame) +
                                PointPosition(rec, roles.at("right_shoulder"), frame));
  const double trunk = (PointPosition(rec, roles.at("pelvis"), frame) - shoulders).norm();
  return {{"leg", leg}, {"arm", arm}, {"trunk", trunk}};
}

Demonstration Retarget(const mocap::Recording& input, const mocap::SkeletonRoles& roles,
                       const mocap::LiftWindow& window, const RobotTargets& robot,
                       const RetargetOptions& options) {
  const std::string file = input.source.string();
  if (window.begin < 0 || window.end >= input.frames() || window.end <= window.begin)
    Fail({file, 0, "window"}, "empty or invalid window (frames {}..{} of {})", window.begin,
         window.end, input.frames());
  if (window.picking_hand != "left" && window.picking_hand != "right")
    Fail({file, 0, "window"}, "window has no picking hand");

  // Human side in the floor frame of the window's first frame.
  mocap::Recording rec = input;
  const bool computed = mocap::EnsureCom(&rec, roles);
  mocap::ExpressInFloorFrame(&rec, mocap::ComputeFloorFrame(rec, roles, window.begin));
  const auto human_len = HumanChainLengths(rec, roles, window.begin);

  Demonstration d;
  d.source = SourceName(input.source);
  d.id = input.source.stem().string();
  d.robot = robot.name;
  d.picking_hand = window.picking_hand;
  d.com_source = computed ? "de Leva 1996" : "file";
  d.t0 = window.t0;
  d.t1 = window.t1;
  d.duration = window.t1 - window.t0;

  // Ratios per chain and per quantity.
  for (const auto& [chain, length] : robot.chain_length) {
    if (!human_len.count(chain))
      Fail({file, 0, "chains." + chain},
           "robot chain '{}' has no human counterpart (known: leg, arm, trunk)", chain);
    if (!(length > 0)) Fail({robot.name, 0, "chains." + chain}, "robot chain length must be > 0");
    d.robot_length[chain] = length;
    d.human_length[chain] = human_len.at(chain);
    d.ratio[chain] = length / human_len.at(chain);
  }
  for (const auto& [quantity, chains] : options.quantity_chains) {
    double r = 0.0, h = 0.0;
    std::string names;
    for (const auto& c : chains) {
      if (!robot.chain_length.count(c))
        Fail({robot.name, 0, "chains"},
             "retargeting {} needs the robot chain '{}' (robot.yaml chains: leg, arm, trunk)",
             quantity, c);
      if (!human_len.count(c)) Fail({file, 0, quantity}, "unknown human chain '{}'", c);
      r += robot.chain_length.at(c);
      h += human_len.at(c);
      names += (names.empty() ? "" : "+") + c;
    }
    if (!(h > 0)) Fail({file, 0, quantity}, "human chain length of {} is zero", quantity);
    d.ratio[quantity] = r / h;
    d.chains[quantity] = names;
  }
  for (const std::string& q : Quantities())
    if (!robot.home_position.count(q))
      Fail({robot.name, 0, q}, "robot home position of '{}' is missing", q);
  for (const char* q : {"waist", "com", "hands"})
    if (!d.ratio.count(q)) Fail({robot.name, 0, q}, "no retargeting chains for '{}'", q);

  // Human trajectories on the phase.
  const int N = options.samples;
  auto resample = [&](const Eigen::Matrix3Xd& x) {
    return mocap::ResampleOnPhase(x, rec.frame_rate, window.t0, window.t1, N);
  };
  auto human = [&](const char* point) {
    const char* role = FindBodyPoint(point).human_role;
    return resample(role ? mocap::PointTrajectory(rec, roles.at(role)) : rec.com);
  };
  const Eigen::Matrix3Xd h_waist = human("waist");
  const Eigen::Matrix3Xd h_com = human("com");
  const Eigen::Matrix3Xd h_lhand = human("lhand");
  const Eigen::Matrix3Xd h_rhand = human("rhand");

  // Eq. 10.
  auto eq10 = [&](const Eigen::Matrix3Xd& y_h, double k, const Vec3& y_r0) {
    return ((k * (y_h.colwise() - y_h.col(0))).colwise() + y_r0).eval();
  };
  const Eigen::Matrix3Xd r_waist = eq10(h_waist, d.ratio["waist"], robot.home_position.at("waist"));
  const Eigen::Matrix3Xd r_com = eq10(h_com, d.ratio["com"], robot.home_position.at("com"));
  // Hands: both follow the picking hand in X and Z, Y stays at home (Eqs. 11-12).
  const Eigen::Matrix3Xd& pick = window.picking_hand == "left" ? h_lhand : h_rhand;
  Eigen::Matrix3Xd D;
  if (options.hands_frame == HandsFrame::kPelvis) {
    const Eigen::Matrix3Xd rel = pick - h_waist;
    D = d.ratio["hands"] * (rel.colwise() - rel.col(0)) +
        d.ratio["waist"] * (h_waist.colwise() - h_waist.col(0));
  } else {
    D = d.ratio["hands"] * (pick.colwise() - pick.col(0));
  }
  D.row(1).setZero();
  const Eigen::Matrix3Xd r_lhand = D.colwise() + robot.home_position.at("lhand");
  const Eigen::Matrix3Xd r_rhand = D.colwise() + robot.home_position.at("rhand");

  d.phase.resize(N);
  for (int k = 0; k < N; ++k) d.phase[k] = static_cast<double>(k) / (N - 1);
  d.robot_position = {{"waist", r_waist}, {"com", r_com}, {"lhand", r_lhand}, {"rhand", r_rhand}};
  d.human_position = {{"waist", h_waist}, {"com", h_com}, {"lhand", h_lhand}, {"rhand", h_rhand}};
  return d;
}

retarget::RobotTargets RobotTargetsOf(const robot::RobotModel& model) {
  retarget::RobotTargets t;
  t.name = model.name();
  for (const auto& [chain, points] : model.chains())
    t.chain_length[chain] = model.ChainLength(chain);
  robot::RobotData data(model);
  robot::ForwardKinematics(model, &data, model.home_qpos());
  for (const retarget::BodyPoint& p : retarget::BodyPoints()) {
    if (!p.retargeted) continue;
    t.home_position[p.name] =
        p.robot_frame ? robot::FramePose(model, data, model.FrameId(p.robot_frame)).translation()
                      : robot::CenterOfMass(model, data);
  }
  return t;
}

}  // namespace wbmo::retarget
