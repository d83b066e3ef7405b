// The constraint margins of the lift-box task (Eqs. 15-17 and standing) and the Evaluation
// of one roll-out: cost, margins, verdict and reason.
//
// Margins (g <= 0 is feasible; graded, never 0/1 flags, because COBYLA builds linear models
// of them and the (1+1)-CMA-ES averages their constraint vectors). Computed from the MEASURED
// state of the roll-out log (log.h), rows k = 0 .. steps-1; N = planned ticks, lost = (N - steps) / N.
// Standing, directional (MarginOptions::directional, the default): one margin per way of
// falling, so that falling forwards and falling backwards are separate constraints:
//   front, back, left, right = max_k of the CoM's overshoot beyond the support polygon's
//             extent on that side (sim::SupportState::overshoot, m; < 0 inside; a lost
//             polygon counts 1 m). Within the polygon's bounding box rather than the polygon:
//             the double-support polygon of parallel soles is nearly that box.
//   height  = min_waist_height - min_k Z_waist (m)
//   contact = max_k (longest time a foot has been off the floor) - max_foot_air_time (s)
//   posture = max_k waist tilt - max_waist_tilt (rad), only with the optional posture limit
// A fall adds fall_penalty * lost to max(margin, 0) of the margin of its cause (support: the
// worst side), so a fall is always infeasible and an earlier fall is worse.
// Standing, combined (the earlier model, for the ablation): one margin
//   stand   = max_k d_k, d_k = signed distance of the CoM projection to the support polygon's
//             edge (> 0 outside); after a fall max(stand, 0) + fall_penalty * lost.
// Then, in both forms:
//   grasp   = min_k c_k, c_k = max over hands of max(x_min - X, Z - z_max) (Eqs. 15-16,
//             GraspViolation, payload.h): < 0 iff both hands were in the box region at some tick.
//   return  = z_min - max_{k >= k*} min(Z_lhand, Z_rhand) (Eq. 17), k* = the tick of the
//             grasp (the first k with c_k < 0, when the payload was attached) or, if the
//             grasp never held, the best grasp tick argmin_k c_k.
//   qp      = lost in (0, 1] when the roll-out was aborted by a QP failure or a simulation
//             instability, -1 otherwise.
// An empty log (fall during the settle period) gives fall_penalty on every standing margin and
// 1 on grasp, return and qp.
// A roll-out stopped because its verdict was decided (sim::Outcome::kStopped, an evaluation
// that needs only the verdict: StandingViolatedAt) gets the margins of the ticks it simulated,
// like a fall but without the fall penalty: the standing margin that stopped it is > 0 as it
// would be in the whole roll-out (a maximum over ticks only grows), grasp and return are those
// of the shorter log (usually > 0: not yet reached), qp is -1.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/sim/log.h"
#include "wbmo/task/lift_box/config.h"
#include "wbmo/task/lift_box/log.h"
#include "wbmo/task/lift_box/payload.h"

namespace wbmo::task {

struct MarginOptions {
  GraspRegion grasp;                // Eqs. 15-16
  double return_z_min = 0.40;       // Eq. 17
  double fall_penalty = 0.1;        // m
  bool directional = true;          // standing margins per side (header comment)
  double min_waist_height = 0.25;   // m (FallCriteria)
  double max_foot_air_time = 0.10;  // s
  double max_waist_tilt = 0.0;      // rad; > 0: a posture margin
};
MarginOptions MarginOptionsOf(const LiftBoxConfig& config);

// The margin names in Evaluation::margins order: directional "front", "back", "left",
// "right", "height", "contact"[, "posture"], or combined "stand"; then "grasp", "return", "qp".
std::vector<std::string> MarginNames(const MarginOptions& options);

// The margins (MarginNames(options) order) of a roll-out log (header comment).
Vec ComputeMargins(const LiftBoxLog& log, const MarginOptions& options);

// True when tick k (recorded) makes a standing margin > 0: then the roll-out is infeasible
// whatever follows, since every standing margin is a maximum over ticks (header comment).
// With the fall criteria of the config only the support margins (front, back, left, right;
// combined: stand) can be > 0 before a fall ends the roll-out: a CoM beyond the support by
// less than max_com_outside.
bool StandingViolatedAt(const LiftBoxLog& log, int k, const MarginOptions& options);

}  // namespace wbmo::task
