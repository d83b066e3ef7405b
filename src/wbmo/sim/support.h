// Standing: foot contacts and the support polygon, measured from MuJoCo's contacts.
//
// The support polygon is the convex hull of the ground projections of the soles of the feet
// that touch the floor: the 8 corners of each colliding box geom of a foot body (the sole),
// or, for other geom shapes, the foot's contact points. Using the whole sole rather than the
// momentary contact points keeps the measure continuous: a sole rocking onto its heel by a
// fraction of a degree drops MuJoCo's toe contacts, which would move the polygon edge by the
// sole length in one step. The standing measure is the signed distance of the CoM's ground
// projection to that polygon's edge.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "wbmo/common/types.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::sim {

// Foot contact flags (SupportState::feet).
inline constexpr std::uint8_t kLeftFootContact = 1;
inline constexpr std::uint8_t kRightFootContact = 2;

// Signed distance (m) of point p to the convex hull of n points (all in the ground plane):
// > 0 outside (Euclidean distance to the hull), < 0 inside (minus the distance to the
// nearest edge). A hull of 1 or 2 points (a point or a segment, zero area) gives the
// distance to it (>= 0); n = 0 gives +infinity. `points` is reordered (hull computation);
// no heap allocation.
double SignedDistanceToHull(Eigen::Vector2d* points, int n, const Eigen::Vector2d& p);

struct SupportState {
  std::uint8_t feet = 0;     // kLeftFootContact | kRightFootContact
  int other_body = -1;       // a robot body other than the feet touching the floor, or -1
  int n_points = 0;          // foot-floor contact points
  int hull_points = 0;       // points the polygon was built from
  double com_outside = 0.0;  // SignedDistanceToHull of the CoM projection, m (inf if none)
  // Directional overshoot of the CoM projection beyond the polygon, m, in the world axes:
  // front = c_x - max_p p_x, back = min_p p_x - c_x, left = c_y - max_p p_y, right = min_p
  // p_y - c_y over the polygon's points p (> 0: the CoM is beyond the polygon's extent on
  // that side; inside the polygon all four are < 0). +inf when no point supports.
  std::array<double, 4> overshoot = {0.0, 0.0, 0.0, 0.0};  // SupportSide order
};

// The four sides of SupportState::overshoot.
enum SupportSide { kFront = 0, kBack = 1, kLeft = 2, kRight = 3 };

// Reads foot/floor contacts of one mjData. The floor is any geom of the world body; a foot
// is the body carrying the left_foot / right_foot frame site; its soles are its colliding
// box geoms.
class SupportMonitor {
 public:
  static constexpr int kMaxPoints = 256;

  explicit SupportMonitor(const robot::RobotModel& model);

  // After mj_step / mj_forward (contacts current). p_W_com: CoM position, m. The polygon
  // holds the soles of the feet in contact now and of the feet flagged in `also_support`
  // (kLeftFootContact | kRightFootContact; e.g. a foot that left the floor only for a
  // moment). No allocation.
  SupportState Measure(const mjData* d, const Vec3& p_W_com, std::uint8_t also_support = 0) const;

 private:
  const mjModel* m_;
  int foot_body_[2];
  std::vector<int> sole_geoms_[2];  // colliding box geoms of each foot
  mutable std::array<Eigen::Vector2d, kMaxPoints> points_;
  mutable std::array<Eigen::Vector2d, kMaxPoints> contacts_[2];
};

}  // namespace wbmo::sim
