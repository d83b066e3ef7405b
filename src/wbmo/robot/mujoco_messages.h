// MuJoCo's error and warning output, routed into wbmo (installed once per process).
//
// Without handlers MuJoCo prints to stdout, appends every message to MUJOCO_LOG.TXT in the
// current folder and, on an error, exits the process. InstallMujocoHandlers() sets
//   mju_user_error   -> throws wbmo::Error("MuJoCo error: <message>");
//   mju_user_warning -> counts the warning and keeps its text (MujocoWarnings()); prints nothing
//                       and writes no file.
// A simulation warning (e.g. "Nan, Inf or huge value in QACC", after which MuJoCo resets the
// state) is also counted in mjData.warning; the simulations (robot::SimulateStanding,
// sim::Rollout) compare those counters before and after each step and turn a new warning into
// a failed verdict with the warning as its reason. RobotModel::Load installs the handlers, so
// every process that loads a robot has them. Code that swaps mju_user_error for a while (the
// renderer) restores these afterwards.
#pragma once

#include <cstdint>
#include <string>

#include <mujoco/mujoco.h>

namespace wbmo::robot {

// Idempotent and thread-safe.
void InstallMujocoHandlers();

struct MujocoWarnings {
  std::uint64_t count = 0;  // warnings since the handlers were installed
  std::string last;         // the text of the last one
};
MujocoWarnings MujocoWarningsSoFar();

// "Nan, Inf or huge value in QACC" etc.: the meaning of mjData.warning[i] (mjtWarning).
const char* MujocoWarningName(int i);

}  // namespace wbmo::robot
