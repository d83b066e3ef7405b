// A retargeted demonstration: named 1-D Cartesian trajectories over the phase z.
//
// CSV layout (wbmo::WriteCsv, common/table.h), one row per phase sample:
//   # id: r1                         # source: data/cmu/13_29.bvh
//   # duration: 2.767                (s, of the window in the recording)
//   # window: 31.633:34.400          (s)   # picking_hand: left
//   # frame_rate: 60, file_frame_rate: 60   (Hz; differ when the manifest overrides the rate)
//   # ratio.leg: 0.43 ... ratio.waist, ratio.com, ratio.hands, chains.hands: arm+trunk,
//   # human_length.leg, robot_length.leg, ..., robot, group, com_source, samples
//   phase,waist_x,waist_y,waist_z,com_x,...,rhand_z,human_waist_x,...,human_rhand_z
// Robot trajectories (Eq. 10) are waist_*, com_*, lhand_*, rhand_* in the robot's
// world frame (m); human_* are the human's in the demonstration's floor frame (m),
// unscaled, both hands as recorded. The ProMP stage reads `phase`, the trajectory
// columns and `# duration:`.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "wbmo/common/table.h"
#include "wbmo/common/types.h"

namespace wbmo::retarget {

// The quantities and their column names: <quantity>_<x|y|z>, human_<quantity>_<x|y|z>.
const std::vector<std::string>& Quantities();     // the retargeted body points (body_points.h)
std::vector<std::string> DemonstrationColumns();  // phase + robot + human columns

struct Demonstration {
  std::string id;
  std::string source;         // recording file (relative to the source tree when inside it)
  std::string robot;          // robot name
  std::string group;          // "straight", "bent" or "" (not from a manifest)
  std::string picking_hand;   // "left" or "right"
  std::string com_source;     // "file" or "de Leva 1996"
  double duration = 0.0;      // s
  double t0 = 0.0, t1 = 0.0;  // window in the recording, s
  // Frame rate the recording was timed at and the rate its file states (Hz; they differ
  // when a manifest entry overrides it); 0 when not known (CSV without the keys).
  double frame_rate = 0.0, file_frame_rate = 0.0;
  std::map<std::string, double> human_length;  // chain -> m
  std::map<std::string, double> robot_length;  // chain -> m
  std::map<std::string, double> ratio;         // chain and quantity (waist, com, hands) -> k
  std::map<std::string, std::string> chains;   // quantity -> "arm+trunk"
  // The trajectories on the phase: N samples z_k, and per retargeted body point (Quantities())
  // its 3 x N positions, the robot's (Eq. 10, world frame) and the human's (floor frame,
  // unscaled), in m.
  Vec phase;
  std::map<std::string, Eigen::Matrix3Xd> robot_position;
  std::map<std::string, Eigen::Matrix3Xd> human_position;

  int samples() const { return static_cast<int>(phase.size()); }
  // A column of the CSV layout (header comment): "phase", "waist_z", "human_lhand_x", ...
  bool HasColumn(const std::string& name) const;
  // Column by name; throws wbmo::Error naming the demonstration when absent.
  Vec Column(const std::string& name) const;
  // 3 x N trajectory of "waist", "human_lhand", ...; throws when absent.
  const Eigen::Matrix3Xd& Trajectory(const std::string& quantity) const;
  bool AllFinite() const;
};

// The CSV layout (file boundary only: the pipeline passes Demonstration itself).
Table ToTable(const Demonstration& demo);
// Throws wbmo::Error naming the file: missing metadata (id, duration, window,
// picking_hand), a missing column of DemonstrationColumns(), a phase not going 0 -> 1
// strictly increasing.
Demonstration FromTable(const Table& table);

void SaveDemonstration(const std::filesystem::path& file, const Demonstration& demo);
Demonstration LoadDemonstration(const std::filesystem::path& file);

}  // namespace wbmo::retarget
