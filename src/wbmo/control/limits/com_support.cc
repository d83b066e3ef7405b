#include "wbmo/control/limits/com_support.h"

#include <algorithm>
#include <array>
#include <limits>

namespace wbmo::control {
namespace {

using P2 = Eigen::Vector2d;

double Cross(const P2& o, const P2& a, const P2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain on a fixed array; hull counter-clockwise, returns its size.
int ConvexHull(std::array<P2, 8>& pts, std::array<P2, 17>& hull) {
  std::sort(pts.begin(), pts.end(), [](const P2& a, const P2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  int k = 0;
  for (int i = 0; i < 8; ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (int i = 6, t = k + 1; i >= 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  return k - 1;
}

}  // namespace

ComSupportLimit::ComSupportLimit(const robot::RobotModel& model, const ComSupportOptions& options)
    : options_(options),
      left_(model.FrameId("left_foot")),
      right_(model.FrameId("right_foot")),
      J3_(3, model.nv()) {
  J3_.setZero();
}

void ComSupportLimit::ComputeRows(const robot::RobotModel& model, robot::RobotData* data, double T,
                                  Eigen::Ref<Mat> G, Eigen::Ref<Vec> h) {
  const mjData* d = data->mj();
  std::array<P2, 8> corners;
  int n = 0;
  for (int site : {left_, right_}) {
    const Eigen::Map<const Vec3> p(d->site_xpos + 3 * site);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * site);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const Vec3 c = p + R.col(0) * (0.5 * sx * options_.sole_length) +
                       R.col(1) * (0.5 * sy * options_.sole_width);
        corners[static_cast<std::size_t>(n++)] = c.head<2>();
      }
  }
  std::array<P2, 17> hull;
  const int m = ConvexHull(corners, hull);
  const Vec3 com = robot::CenterOfMass(model, *data);
  robot::ComJacobian(model, data, J3_);
  G.setZero();
  h.setConstant(std::numeric_limits<double>::infinity());
  for (int i = 0; i < m && i < kMaxRows; ++i) {
    const P2 a = hull[static_cast<std::size_t>(i)], b = hull[static_cast<std::size_t>(i + 1)];
    const P2 edge = b - a;
    const double len = edge.norm();
    if (len <= 0.0) continue;
    const P2 normal(edge.y() / len, -edge.x() / len);  // outward for a counter-clockwise hull
    G.row(i) = T * (normal.x() * J3_.row(0) + normal.y() * J3_.row(1));
    h[i] = normal.dot(a) - options_.margin - normal.dot(com.head<2>());
  }
}

}  // namespace wbmo::control
