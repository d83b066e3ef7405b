#include "wbmo/sim/log.h"

namespace wbmo::sim {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kFell:
      return "fell";
    case Outcome::kQpFailed:
      return "qp_failed";
    case Outcome::kSimUnstable:
      return "sim_unstable";
    case Outcome::kStopped:
      return "stopped";
  }
  return "unknown";
}

void RolloutLog::Allocate(int n_joints) {
  const int n = planned_steps;
  time.setZero(n);
  qpos.setZero(n, nq);
  qvel.setZero(n, nv);
  q_joint.setZero(n, n_joints);
  q_target.setZero(n, n_joints);
  tau.setZero(n, n_joints);
  tau_limit.setZero(n, n_joints);
  qp_status.setZero(n);
  steps = 0;
  outcome = Outcome::kCompleted;
  reason.clear();
  sim_seconds = 0.0;
  wall_seconds = 0.0;
}

}  // namespace wbmo::sim
