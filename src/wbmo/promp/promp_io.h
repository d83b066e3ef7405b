// ProMP files (JSON), demonstration files (CSV) and via-point specifications.
//
// ProMP JSON (written with the shortest representation that reads back to the same double,
// so a save/load round trip is exact):
//   {
//     "format": "wbmo-promp", "version": 1,
//     "basis": {"n_bf": 5, "width": 0.0124},     Eqs. 7-8 (width = h)
//     "trajectories": ["waist_z", "com_x"],      D names, in weight order
//     "duration": 3.2,                           T in s
//     "n_demos": 9,                              demonstrations fitted (0 = unknown)
//     "mu_w": [...],                             K = D n_bf weights, trajectory-major
//     "sigma_w": [[...], ...],                   K rows of K: symmetric PSD covariance
//     "sigma_y": [...]                           D observation-noise variances (>= 0)
//   }
// Loading rejects a malformed file with one wbmo::Error "file: key: what was expected"
// (syntax, missing or unknown key, wrong type or size, non-finite value, asymmetric or
// non-PSD covariance, a value outside its plausible range: |mu_w| <= kMaxWeight (m),
// |sigma_w|, sigma_y <= kMaxVariance (m^2), duration <= kMaxDuration s, width <= kMaxWidth,
// n_demos <= kMaxDemos).
//
// Demonstration CSV (wbmo::ReadCsv format, written by the retarget step):
//   # duration: 3.2        required, s
//   # id: r1               optional, default: the file's stem
//   # source: ...          optional, ignored
//   phase,waist_z,com_x,lhand_x,...
// Column `phase` (z in [0, 1], non-decreasing) plus one column per trajectory; a `time`
// column, if present, is not a trajectory.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/common/table.h"
#include "wbmo/promp/promp.h"

namespace wbmo::promp {

inline constexpr double kMaxWeight = 1e3;     // m: trajectories are positions
inline constexpr double kMaxVariance = 1e4;   // m^2: a standard deviation of 100 m
inline constexpr double kMaxDuration = 3600;  // s
inline constexpr double kMaxWidth = 10;       // h of Eq. 7, in phase^2 (default ~0.01)
inline constexpr long kMaxDemos = 1000000;

nlohmann::json ToJson(const ProMP& promp);
// `source` names the file in error messages.
ProMP FromJson(const nlohmann::json& j, const std::string& source);
void SaveProMP(const std::filesystem::path& file, const ProMP& promp);
ProMP LoadProMP(const std::filesystem::path& file);

// Trajectory columns of a demonstration table: all but `phase` and `time`.
std::vector<std::string> TrajectoryColumns(const Table& table);
// Trajectories every table has, in the order of the first table.
std::vector<std::string> SharedTrajectories(const std::vector<Table>& tables);
// The columns `names` of a table as a Demonstration; errors name the file and column.
Demonstration ToDemonstration(const Table& table, const std::vector<std::string>& names);

struct DemonstrationSet {
  std::vector<std::string> names;  // trajectories, in column order of the Demonstrations
  std::vector<Demonstration> demos;
};
// Reads demonstration CSVs; `names` empty = every trajectory they share (an error if none).
DemonstrationSet LoadDemonstrations(const std::vector<std::filesystem::path>& files,
                                    const std::vector<std::string>& names = {});

// Via-points from a comma-separated specification, e.g.
//   "z=0.5,lhand_z=0.25,var=1e-6"       position of lhand_z at phase 0.5
//   "z=1,lhand_z.vel=0,com_x=0.02"      velocity (units/s) of lhand_z and position of com_x
// `z` is required, `var` defaults to 1e-6; each trajectory key gives one ViaPoint.
// Errors name the specification and the offending item.
std::vector<ViaPoint> ParseViaPoints(const std::string& spec, const ProMP& promp);

}  // namespace wbmo::promp
