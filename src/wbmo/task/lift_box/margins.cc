#include "wbmo/task/lift_box/margins.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::task {

MarginOptions MarginOptionsOf(const LiftBoxConfig& config) {
  MarginOptions o;
  o.grasp = config.scene.grasp;
  o.return_z_min = config.return_z_min;
  o.fall_penalty = config.fall_penalty;
  o.directional = config.directional_margins;
  o.min_waist_height = config.scene.fall.min_waist_height;
  o.max_foot_air_time = config.scene.fall.max_foot_air_time;
  o.max_waist_tilt = config.scene.fall.max_waist_tilt;
  return o;
}

std::vector<std::string> MarginNames(const MarginOptions& options) {
  std::vector<std::string> names;
  if (options.directional) {
    names = {"front", "back", "left", "right", "height", "contact"};
    if (options.max_waist_tilt > 0.0) names.emplace_back("posture");
  } else {
    names = {"stand"};
  }
  for (const char* n : {"grasp", "return", "qp"}) names.emplace_back(n);
  return names;
}

namespace {

// The standing margins of MarginNames' first entries (header comment), without fall penalty.
// Returns them and the index of the margin a fall of `cause` is charged to.
std::vector<double> StandingMargins(const LiftBoxLog& log, const MarginOptions& o,
                                    int* fall_margin) {
  const int n = log.rollout.steps;
  constexpr double kLostPolygon = 1.0;  // m: a lost support polygon counts 1 m outside
  if (!o.directional) {
    double stand = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) stand = std::max(stand, std::min(log.com_outside[k], kLostPolygon));
    *fall_margin = 0;
    return {stand};
  }
  std::vector<double> g(o.max_waist_tilt > 0.0 ? 7 : 6, -std::numeric_limits<double>::infinity());
  double low = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    for (int side = 0; side < 4; ++side)
      g[static_cast<std::size_t>(side)] = std::max(g[static_cast<std::size_t>(side)],
                                                   std::min(log.overshoot(k, side), kLostPolygon));
    low = std::min(low, log.p_waist(k, 2));
    g[5] = std::max(g[5], log.air_time[k] - o.max_foot_air_time);
    if (g.size() > 6) g[6] = std::max(g[6], log.waist_tilt[k] - o.max_waist_tilt);
  }
  g[4] = o.min_waist_height - low;
  switch (log.fall_cause) {
    case FallCause::kHeight:
      *fall_margin = 4;
      break;
    case FallCause::kContact:
      *fall_margin = 5;
      break;
    case FallCause::kPosture:
      *fall_margin = g.size() > 6 ? 6 : 5;
      break;
    default:  // the support polygon: the worst side
      *fall_margin = static_cast<int>(std::max_element(g.begin(), g.begin() + 4) - g.begin());
  }
  return g;
}

}  // namespace

Vec ComputeMargins(const LiftBoxLog& log, const MarginOptions& options) {
  const std::size_t n_stand = MarginNames(options).size() - 3;
  Vec g(static_cast<Eigen::Index>(n_stand + 3));
  const int n = log.rollout.steps;
  const double planned = std::max(1, log.rollout.planned_steps);
  const double lost = std::max(0, log.rollout.planned_steps - n) / planned;
  const bool aborted =
      log.rollout.outcome == sim::Outcome::kQpFailed || log.rollout.outcome == sim::Outcome::kSimUnstable;
  const auto ns = static_cast<Eigen::Index>(n_stand);
  if (n == 0) {
    g.head(ns).setConstant(options.fall_penalty);
    g.tail<3>() << 1.0, 1.0, aborted ? 1.0 : -1.0;
    return g;
  }

  int fall_margin = 0;
  const std::vector<double> stand = StandingMargins(log, options, &fall_margin);
  for (std::size_t i = 0; i < n_stand; ++i) g[static_cast<Eigen::Index>(i)] = stand[i];
  if (log.rollout.outcome == sim::Outcome::kFell)
    g[fall_margin] = std::max(g[fall_margin], 0.0) + options.fall_penalty * lost;

  // Grasp (Eqs. 15-16): the best tick.
  double grasp = std::numeric_limits<double>::infinity();
  int best = 0, first = -1;
  for (int k = 0; k < n; ++k) {
    const double c = GraspViolation(options.grasp, log.p_lhand.row(k).transpose(),
                                         log.p_rhand.row(k).transpose());
    if (c < grasp) {
      grasp = c;
      best = k;
    }
    if (first < 0 && c < 0.0) first = k;
  }

  // Return (Eq. 17): the highest lower hand after the grasp tick.
  const int from = first >= 0 ? first : best;
  double high = -std::numeric_limits<double>::infinity();
  for (int k = from; k < n; ++k)
    high = std::max(high, std::min(log.p_lhand(k, 2), log.p_rhand(k, 2)));

  g.tail<3>() << grasp, options.return_z_min - high, aborted ? lost : -1.0;
  return g;
}

bool StandingViolatedAt(const LiftBoxLog& log, int k, const MarginOptions& o) {
  if (!o.directional) return log.com_outside[k] > 0.0;
  for (int side = 0; side < 4; ++side)
    if (log.overshoot(k, side) > 0.0) return true;
  return o.min_waist_height - log.p_waist(k, 2) > 0.0 ||
         log.air_time[k] - o.max_foot_air_time > 0.0 ||
         (o.max_waist_tilt > 0.0 && log.waist_tilt[k] - o.max_waist_tilt > 0.0);
}

}  // namespace wbmo::task
