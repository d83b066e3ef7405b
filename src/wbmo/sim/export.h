// A roll-out's motion as files for a robot or a viewer (`wbmo export`). Robot-generic: it
// reads a RolloutLog and the RobotModel it ran on, nothing of a task.
//
//   trajectory.csv   wbmo CSV (common/table.h, 17 significant digits), one row per sample:
//                    t (s), base_x, base_y, base_z (m), base_qw, base_qx, base_qy, base_qz
//                    (the floating base, qpos[0..6], in W), then for each actuated joint j
//                    q:<j> (rad), dq:<j> (rad/s), tau:<j> (N m, the actuator's torque),
//                    tau_limit:<j> (N m, the joint stop's constraint torque); `meta` and the
//                    export's own facts as "# key: value" lines.
//   trajectory.yaml  shaped as a ROS trajectory_msgs/JointTrajectory:
//                      header: {stamp: {sec: 0, nanosec: 0}, frame_id: world}
//                      joint_names: [...]
//                      points: [{positions, velocities, accelerations: [], effort,
//                                time_from_start: {sec, nanosec}}, ...]
//                    effort = tau (actuator). JointTrajectory has no base, so the key
//                    base_pose holds it: {frame_id: world, child_frame_id: <base body>,
//                    poses: [{time_from_start, position: {x, y, z},
//                    orientation: {x, y, z, w}}, ...]} (geometry_msgs/Pose, one per point);
//                    the key wbmo holds `meta` and the export's facts. Numbers with 17
//                    significant digits; times to the nanosecond.
//   keyframes.xml    the robot's MuJoCo model as the roll-out used it (RobotModel::mjcf(): the
//                    MJCF robot.yaml names, with its scene: floor, lights, props) and one
//                    <key time qpos qvel ctrl mpos mquat> per sample, replacing the model's own
//                    keys; ctrl = the servo targets of the joints' actuators, mpos = the mocap
//                    tracks (e.g. the box) or the bodies' model positions. The keys are
//                    added with tinyxml2 to MuJoCo's text of the model (17 significant digits
//                    for the keys; the model's own numbers are MuJoCo's 6-digit copies, so its
//                    joint ranges may differ from the roll-out's by up to 5e-6 rad and a key on a
//                    joint's limit may sit that far beyond the file's), then the file is loaded
//                    again with mj_loadXML and checked: nkey and every key's time and qpos
//                    equal the samples' (qpos to 1e-12: MuJoCo normalizes a key's
//                    quaternion). Asset files (meshes, textures) are referenced as the
//                    model names them: relative paths resolve against the output folder, and a
//                    model that needs them fails that check. View: `mujoco-simulate
//                    keyframes.xml`, pause, pick the key (Simulation > Key), Load key.
//
// Samples: the recorded ticks 0, s, 2s, ... at stride s = max(1, round(1 / (rate control_period)))
// and always the last recorded tick, so times increase strictly from 0 to the end of the
// roll-out. Positions: the measured joint angles, clamped into the joint's range
// [lower, upper] (MuJoCo's joint limits are soft constraints: a joint loaded onto its stop
// passes it by a few mrad, which a robot cannot be commanded to); the clamped qpos is the keys'
// too. The result reports how many samples were clamped and the largest correction.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "wbmo/common/table.h"
#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"

namespace wbmo::sim {

// A mocap body moved during the roll-out (a prop such as a box): its position per log row.
struct MocapTrack {
  int mocap_id = -1;                 // index into the model's mocap bodies
  const MatRM* positions = nullptr;  // log rows x 3, W, m
};

struct ExportOptions {
  double rate = 50.0;  // Hz, samples per second (at most the control rate: every tick)
  std::vector<MocapTrack> mocap;
  // What produced the motion (robot, set, weights, F, ...): CSV metadata lines, the YAML's
  // wbmo key, the XML's comment. Keys are identifiers; values one line each.
  std::vector<std::pair<std::string, std::string>> meta;
};

// The exported samples, one row per sample (plain data).
struct ExportedMotion {
  std::vector<std::string> joint_names;  // actuated joints, RobotModel::joints() order
  std::string base_body;                 // body of the floating base (the first joint)
  std::vector<int> ticks;                // log rows of the samples
  int stride = 1;                        // control ticks between samples (the last may be closer)
  double rate = 0.0;                     // Hz, 1 / (stride control_period)
  Vec time;                              // s, the log's t_k
  MatRM base;                            // x, y, z, qw, qx, qy, qz: qpos[0..6]
  MatRM q, dq, tau, tau_limit;           // per joint: rad, rad/s, N m, N m
  MatRM qpos;                            // full MuJoCo qpos with the clamped joint angles
  MatRM qvel;                            // full MuJoCo qvel
  MatRM ctrl;                            // nu: the joints' servo targets, 0 elsewhere
  MatRM mocap_pos, mocap_quat;           // 3 nmocap, 4 nmocap

  // Joint angles moved into their range: how many (sample, joint) values, and the largest.
  int clamped = 0;
  double max_clamp = 0.0;  // rad
  std::string max_clamp_joint;
  double max_clamp_time = 0.0;  // s
};

// The ticks kept at `rate` Hz (see above). Throws wbmo::Error for a log without rows, a rate
// that is not positive and finite, or a log without a control period.
std::vector<int> ExportTicks(const RolloutLog& log, double rate);

// The samples of `log` (run on `model`) at `ticks`. Throws wbmo::Error when the log is not
// this model's (joint names, nq, nv), a track is out of range, or a value is not finite
// (naming the quantity, joint and time).
ExportedMotion ExtractMotion(const robot::RobotModel& model, const RolloutLog& log,
                             const std::vector<int>& ticks,
                             const std::vector<MocapTrack>& mocap = {});

// trajectory.csv's table (columns above).
Table MotionTable(const ExportedMotion& motion,
                  const std::vector<std::pair<std::string, std::string>>& meta = {});

// Each writer throws wbmo::Error naming the file when it cannot be written.
void WriteMotionCsv(const std::filesystem::path& file, const ExportedMotion& motion,
                    const std::vector<std::pair<std::string, std::string>>& meta = {});
void WriteJointTrajectoryYaml(const std::filesystem::path& file, const ExportedMotion& motion,
                              const std::vector<std::pair<std::string, std::string>>& meta = {});
// Writes keyframes.xml and checks it by loading it again (above); throws wbmo::Error naming
// the file when MuJoCo cannot load it or its keys differ from the samples.
void WriteKeyframesXml(const std::filesystem::path& file, const robot::RobotModel& model,
                       const ExportedMotion& motion,
                       const std::vector<std::pair<std::string, std::string>>& meta = {});

// {sec, nanosec} of a time >= 0 (ROS builtin_interfaces/Duration), rounded to the nanosecond.
std::pair<long long, long long> SecNanosec(double t);

// Creates `folder` (and its parents) for the files; throws wbmo::Error naming it when it cannot.
void MakeExportFolder(const std::filesystem::path& folder);

struct ExportResult {
  ExportedMotion motion;
  std::filesystem::path csv, yaml, keyframes;
};

// The three files in `folder` (created if needed): trajectory.csv, trajectory.yaml,
// keyframes.xml. Throws wbmo::Error naming the folder or file on any failure.
ExportResult ExportMotion(const robot::RobotModel& model, const RolloutLog& log,
                          const std::filesystem::path& folder, const ExportOptions& options);

}  // namespace wbmo::sim
