#include "wbmo/robot/standing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/robot/mujoco_messages.h"
#include "wbmo/robot/robot_data.h"

namespace wbmo::robot {

StandResult SimulateStanding(const RobotModel& model, double seconds) {
  return SimulateStanding(model, *model.mj(), seconds);
}

StandResult SimulateStanding(const RobotModel& model, const mjModel& physics, double seconds) {
  InstallMujocoHandlers();
  if (!(seconds > 0.0) || seconds > kMaxStandSeconds)
    throw Error(fmt::format("stand: seconds must be in (0, {}] (1 h of simulated time), got {}",
                            kMaxStandSeconds, seconds));
  const mjModel* m = &physics;
  if (m->nq != model.nq() || m->nv != model.nv() || m->nbody != model.mj()->nbody)
    throw Error("stand: the physics model is not a variant of the robot's model");
  const double dt = m->opt.timestep;
  if (!std::isfinite(dt) || !(dt > 0.0))
    throw Error(fmt::format("stand: the model's timestep {} s is not positive", dt));
  const double n_steps = std::round(seconds / dt);
  if (!(n_steps >= 1.0) || n_steps > 1e9)
    throw Error(fmt::format("stand: {} s at a timestep of {} s is {} steps (expected 1 to 1e9)",
                            seconds, dt, n_steps));
  RobotData data(model);
  mjData* d = data.mj();
  int warnings[mjNWARNING];
  for (int i = 0; i < mjNWARNING; ++i) warnings[i] = d->warning[i].number;
  const std::uint64_t handler_warnings = MujocoWarningsSoFar().count;
  const int root = m->jnt_bodyid[0];
  // Bodies allowed to touch the floor: each foot site's body, the bodies it is welded
  // to, and the first body up the tree that has a joint (the foot itself).
  std::vector<char> is_foot(m->nbody, 0);
  for (const char* role : {"left_foot", "right_foot"}) {
    for (int b = m->site_bodyid[model.FrameId(role)]; b > 0; b = m->body_parentid[b]) {
      is_foot[b] = 1;
      if (m->body_jntnum[b] > 0) break;
    }
  }
  const Vec3 p0 = Eigen::Map<const Vec3>(d->qpos);
  const double home_z = p0.z();

  StandResult r;
  r.steps = static_cast<int>(n_steps);
  r.min_base_height = home_z;
  for (int k = 0; k < r.steps; ++k) {
    mj_step(m, d);
    // A MuJoCo warning (it may have reset the state) or a non-finite state ends the check.
    for (int i = 0; i < mjNWARNING && r.reason.empty(); ++i)
      if (d->warning[i].number != warnings[i])
        r.reason = fmt::format("MuJoCo warning at t = {:.4f} s: {} (index {})", (k + 1) * dt,
                               MujocoWarningName(i), d->warning[i].lastinfo);
    if (r.reason.empty() && MujocoWarningsSoFar().count != handler_warnings)
      r.reason = fmt::format("MuJoCo warning at t = {:.4f} s: {}", (k + 1) * dt,
                             MujocoWarningsSoFar().last);
    const Vec3 p = Eigen::Map<const Vec3>(d->qpos);
    if (r.reason.empty() && !p.allFinite())
      r.reason = fmt::format("non-finite base position at t = {:.4f} s", (k + 1) * dt);
    if (!r.reason.empty()) {
      r.steps = k + 1;
      break;
    }
    r.base_drift = std::max(r.base_drift, (p - p0).norm());
    r.base_drift_xy = std::max(r.base_drift_xy, (p - p0).head<2>().norm());
    r.min_base_height = std::min(r.min_base_height, p.z());
    const double zz = std::clamp(d->xmat[9 * root + 8], -1.0, 1.0);
    r.max_tilt = std::max(r.max_tilt, std::acos(zz));
    // Any contact of the floor (world body) with a body other than the feet is a fall.
    for (int c = 0; c < d->ncon; ++c) {
      const int b1 = m->geom_bodyid[d->contact[c].geom1];
      const int b2 = m->geom_bodyid[d->contact[c].geom2];
      const int other = b1 == 0 ? b2 : (b2 == 0 ? b1 : -1);
      if (other > 0 && !is_foot[other]) r.touched_floor = true;
    }
  }
  r.seconds = r.steps * dt;
  if (r.reason.empty()) {
    if (r.touched_floor)
      r.reason = "a body other than the feet touched the floor";
    else if (!(r.min_base_height > 0.8 * home_z))
      r.reason =
          fmt::format("the base went down to {:.3f} m (home {:.3f} m)", r.min_base_height, home_z);
    else if (!(r.max_tilt < 0.5))
      r.reason = fmt::format("the base tilted {:.2f} rad", r.max_tilt);
  }
  r.standing = r.reason.empty();
  return r;
}

}  // namespace wbmo::robot
