#include "wbmo/sim/support.h"

#include <algorithm>
#include <cmath>
#include <limits>


namespace wbmo::sim {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (a + s * ab - p).norm();
}

}  // namespace

double SignedDistanceToHull(Eigen::Vector2d* points, int n, const Eigen::Vector2d& p) {
  if (n <= 0) return std::numeric_limits<double>::infinity();
  // Andrew's monotone chain: sort the points, then build the counter-clockwise hull in a
  // stack buffer.
  std::sort(points, points + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::array<Eigen::Vector2d, 2 * SupportMonitor::kMaxPoints + 1> hull;
  const int n_used = std::min(n, SupportMonitor::kMaxPoints);
  int k = 0;
  for (int i = 0; i < n_used; ++i) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (int i = n_used - 2, t = k + 1; i >= 0; --i) {  // upper hull
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  const int h = std::max(1, k - 1);  // the last point repeats the first

  if (h == 1) return (hull[0] - p).norm();
  if (h == 2) return SegmentDistance(hull[0], hull[1], p);
  // Counter-clockwise polygon: inside iff p is left of (or on) every edge.
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < h; ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % h];
    if (Cross(a, b, p) < 0.0) inside = false;
    nearest = std::min(nearest, SegmentDistance(a, b, p));
  }
  return inside ? -nearest : nearest;
}

SupportMonitor::SupportMonitor(const robot::RobotModel& model)
    : m_(model.mj()),
      foot_body_{m_->site_bodyid[model.FrameId("left_foot")],
                 m_->site_bodyid[model.FrameId("right_foot")]} {
  for (int f = 0; f < 2; ++f) {
    for (int g = 0; g < m_->ngeom; ++g) {
      if (m_->geom_bodyid[g] == foot_body_[f] && m_->geom_type[g] == mjGEOM_BOX &&
          (m_->geom_contype[g] != 0 || m_->geom_conaffinity[g] != 0))
        sole_geoms_[f].push_back(g);
    }
  }
}

SupportState SupportMonitor::Measure(const mjData* d, const Vec3& p_W_com,
                                     std::uint8_t also_support) const {
  SupportState s;
  int n_contacts[2] = {0, 0};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1];
    const int b2 = m_->geom_bodyid[c.geom2];
    // Only contacts with the floor (a geom of the world body) count.
    if ((b1 == 0) == (b2 == 0)) continue;
    const int body = b1 == 0 ? b2 : b1;
    if (body == foot_body_[0] || body == foot_body_[1]) {
      const int f = body == foot_body_[0] ? 0 : 1;
      s.feet |= f == 0 ? kLeftFootContact : kRightFootContact;
      if (n_contacts[f] < kMaxPoints)
        contacts_[f][n_contacts[f]++] = Eigen::Vector2d(c.pos[0], c.pos[1]);
      ++s.n_points;
    } else if (s.other_body < 0 && m_->body_mocapid[body] < 0) {
      s.other_body = body;
    }
  }
  // The polygon: every sole corner of the feet in contact (contact points for a foot without
  // box soles).
  int n = 0;
  for (int f = 0; f < 2; ++f) {
    const bool flagged = also_support & (f == 0 ? kLeftFootContact : kRightFootContact);
    if (n_contacts[f] == 0 && !(flagged && !sole_geoms_[f].empty())) continue;
    if (sole_geoms_[f].empty()) {
      for (int i = 0; i < n_contacts[f] && n < kMaxPoints; ++i) points_[n++] = contacts_[f][i];
      continue;
    }
    for (int g : sole_geoms_[f]) {
      const double* size = m_->geom_size + 3 * g;
      const double* R = d->geom_xmat + 9 * g;  // row-major, columns = geom axes in W
      const double* p = d->geom_xpos + 3 * g;
      for (int corner = 0; corner < 8 && n < kMaxPoints; ++corner) {
        const double a = (corner & 1 ? 1 : -1) * size[0];
        const double b = (corner & 2 ? 1 : -1) * size[1];
        const double c = (corner & 4 ? 1 : -1) * size[2];
        points_[n++] = Eigen::Vector2d(p[0] + R[0] * a + R[1] * b + R[2] * c,
                                       p[1] + R[3] * a + R[4] * b + R[5] * c);
      }
    }
  }
  s.hull_points = n;
  if (n == 0) {
    s.overshoot.fill(std::numeric_limits<double>::infinity());
  } else {
    double x_max = points_[0].x(), x_min = x_max, y_max = points_[0].y(), y_min = y_max;
    for (int i = 1; i < n; ++i) {
      x_max = std::max(x_max, points_[i].x());
      x_min = std::min(x_min, points_[i].x());
      y_max = std::max(y_max, points_[i].y());
      y_min = std::min(y_min, points_[i].y());
    }
    s.overshoot = {p_W_com.x() - x_max, x_min - p_W_com.x(), p_W_com.y() - y_max,
                   y_min - p_W_com.y()};
  }
  s.com_outside = SignedDistanceToHull(points_.data(), n, p_W_com.head<2>());
  return s;
}

}  // namespace wbmo::sim
