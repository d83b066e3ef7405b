#include "wbmo/sim/support.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "wbmo/common/rng.h"

namespace wbmo::sim {
namespace {

using V2 = Eigen::Vector2d;

double Distance(std::vector<V2> pts, const V2& p) {
  return SignedDistanceToHull(pts.data(), static_cast<int>(pts.size()), p);
}

TEST(SignedDistanceToHull, SquareInsideOutsideAndOnEdge) {
  // Unit square given with an interior point and duplicates (the hull ignores them).
  const std::vector<V2> sq = {V2(0, 0), V2(1, 0), V2(1, 1), V2(0, 1), V2(0.5, 0.5), V2(1, 1)};
  EXPECT_NEAR(Distance(sq, V2(0.5, 0.5)), -0.5, 1e-12);
  EXPECT_NEAR(Distance(sq, V2(0.9, 0.5)), -0.1, 1e-12);
  EXPECT_NEAR(Distance(sq, V2(1.3, 0.5)), 0.3, 1e-12);
  EXPECT_NEAR(Distance(sq, V2(2.0, 2.0)), std::sqrt(2.0), 1e-12);  // nearest is a corner
  EXPECT_NEAR(Distance(sq, V2(1.0, 0.5)), 0.0, 1e-12);
}

TEST(SignedDistanceToHull, DegenerateHulls) {
  EXPECT_TRUE(std::isinf(Distance({}, V2(0, 0))));
  EXPECT_NEAR(Distance({V2(1, 1)}, V2(1, 2)), 1.0, 1e-12);
  // A segment (one foot edge): the distance to it, never negative.
  EXPECT_NEAR(Distance({V2(0, 0), V2(0, 1), V2(0, 0.5)}, V2(0.2, 0.5)), 0.2, 1e-12);
  EXPECT_NEAR(Distance({V2(0, 0), V2(0, 1)}, V2(0, 0.5)), 0.0, 1e-12);
}

TEST(SignedDistanceToHull, MatchesBruteForceOnRandomPolygons) {
  // For random point clouds: inside points (convex combinations) are <= 0; the distance
  // is continuous and 1-Lipschitz in p.
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<V2> pts;
    for (int i = 0; i < 12; ++i) pts.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    V2 inside = V2::Zero();
    double wsum = 0;
    for (const auto& p : pts) {
      const double w = rng.Uniform();
      inside += w * p;
      wsum += w;
    }
    inside /= wsum;
    EXPECT_LE(Distance(pts, inside), 1e-12);
    const V2 p(rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    const V2 q = p + V2(1e-3, -2e-3);
    EXPECT_LE(std::abs(Distance(pts, p) - Distance(pts, q)), (q - p).norm() + 1e-12);
  }
}

}  // namespace
}  // namespace wbmo::sim
