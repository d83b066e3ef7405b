// Frame rates of the shipped clips, settled from the motion, and the rate override.
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/body_model.h"
#include "wbmo/mocap/bvh.h"
#include "wbmo/mocap/floor_frame.h"
#include "wbmo/mocap/lift.h"

namespace wbmo::mocap {
namespace {

using ::testing::HasSubstr;
constexpr double kG = 9.81;

// Centred moving average over `width` frames (edges repeated).
Eigen::VectorXd Smooth(const Eigen::VectorXd& x, int width) {
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = i - width / 2; k < i - width / 2 + width; ++k) s += x(std::clamp(k, 0, n - 1));
    out(i) = s / width;
  }
  return out;
}

// d/dt by central differences (one-sided at the ends).
Eigen::VectorXd Rate(const Eigen::VectorXd& x, double hz) {
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd v(n);
  for (int i = 1; i + 1 < n; ++i) v(i) = 0.5 * (x(i + 1) - x(i - 1)) * hz;
  v(0) = (x(1) - x(0)) * hz;
  v(n - 1) = (x(n - 1) - x(n - 2)) * hz;
  return v;
}

// Vertical acceleration of a height signal (m/s^2): position and velocity each smoothed over
// 0.1 s (as the lift detection smooths), then differentiated.
Eigen::VectorXd VerticalAcceleration(const Eigen::VectorXd& z, double hz) {
  const int w = std::max(1, static_cast<int>(std::lround(0.1 * hz)));
  return Rate(Smooth(Rate(Smooth(z, w), hz), w), hz);
}

struct Peaks {
  double pelvis_down = 0.0, com_down = 0.0, com_up = 0.0;  // m/s^2, positive
};

// Peak vertical accelerations of the pelvis point and of the de Leva CoM in frames [b, e].
Peaks PeakAccelerations(const Recording& rec, const SkeletonRoles& roles, int b, int e) {
  const Eigen::VectorXd p = VerticalAcceleration(
      PointTrajectory(rec, roles.at("pelvis")).row(2).transpose(), rec.frame_rate);
  const Eigen::VectorXd c =
      VerticalAcceleration(ComputeCom(rec, roles).row(2).transpose(), rec.frame_rate);
  Peaks k;
  for (int f = b; f <= e; ++f) {
    k.pelvis_down = std::max(k.pelvis_down, -p(f));
    k.com_down = std::max(k.com_down, -c(f));
    k.com_up = std::max(k.com_up, c(f));
  }
  return k;
}

Peaks LiftPeaks(const Recording& rec) {
  const SkeletonRoles roles = DefaultRoles(rec);
  const auto lifts = DetectLifts(rec, roles);
  EXPECT_EQ(lifts.size(), 1u);
  return PeakAccelerations(rec, roles, lifts.at(0).begin, lifts.at(0).end);
}

Recording At(const std::filesystem::path& file, double hz) {
  Recording rec = ReadBvh(file);
  OverrideFrameRate(&rec, hz, {file.string(), 0, "frame_rate"});
  return rec;
}

TEST(FrameRate, OverrideRetimesTheFramesAndKeepsThePoses) {
  const Recording file = ReadBvh(test::Cmu115Clip(6));
  const Recording fast = At(test::Cmu115Clip(6), 120.0);
  EXPECT_EQ(fast.frames(), file.frames());
  EXPECT_DOUBLE_EQ(fast.frame_rate, 120.0);
  EXPECT_DOUBLE_EQ(fast.file_frame_rate, file.frame_rate);
  EXPECT_TRUE(fast.frame_rate_overridden());
  EXPECT_NEAR(fast.duration(), 0.5 * file.duration(), 1e-3);  // 60 fps -> 120: half as long
  EXPECT_NEAR(At(test::Cmu115Clip(6), 30.0).duration(), 2.0 * file.duration(), 1e-2);
  for (std::size_t s = 0; s < file.segments.size(); ++s)
    EXPECT_EQ(fast.position[s], file.position[s]) << file.segments[s].name;
  // The detected lift is the same movement, in half the time.
  const auto a = DetectLifts(file, DefaultRoles(file));
  const auto b = DetectLifts(fast, DefaultRoles(fast));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].lowest_time, 0.5 * a[0].lowest_time, 0.05);
  EXPECT_NEAR(b[0].duration(), 0.5 * a[0].duration(), 0.25);
  // Overriding with the file's own rate changes nothing.
  EXPECT_FALSE(At(test::Cmu115Clip(6), file.frame_rate).frame_rate_overridden());
}

TEST(FrameRate, OverrideRejectsRatesThatAreNotFiniteOrOutOfRange) {
  Recording rec = ReadBvh(test::Cmu115Clip(6));
  for (double bad : {0.0, -60.0, 1000.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(bad);
    try {
      OverrideFrameRate(&rec, bad, {"demos.yaml", 7, "frame_rate"});
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("demos.yaml:7"));
      EXPECT_THAT(e.what(), HasSubstr("frame_rate"));
      EXPECT_THAT(e.what(), HasSubstr("(0, 1000]"));
    }
    EXPECT_DOUBLE_EQ(rec.frame_rate, 1.0 / 0.0166667);  // unchanged
  }
  EXPECT_NO_THROW(OverrideFrameRate(&rec, 1000.0, {"demos.yaml", 7, "frame_rate"}));
}

// Subject 115 at the files' 60 fps lifts like a person: the pelvis and the centre of mass
// accelerate downwards at a fraction of g. At 120 fps (the rate the older conversions gave)
// the squats' pelvis would drop at 0.75-0.95 g, close to free fall while crouching.
TEST(FrameRate, Subject115MovesPlausiblyAt60FpsAndNotAt120) {
  for (int trial = 1; trial <= 9; ++trial) {
    SCOPED_TRACE(trial);
    const Peaks k60 = LiftPeaks(ReadBvh(test::Cmu115Clip(trial)));
    EXPECT_LT(k60.pelvis_down, 0.35 * kG);
    EXPECT_LT(k60.com_down, 0.30 * kG);
    EXPECT_LT(k60.com_up, 0.35 * kG);
    const Peaks k120 = LiftPeaks(At(test::Cmu115Clip(trial), 120.0));
    if (trial >= 6) {  // the squats
      EXPECT_GT(k120.pelvis_down, 0.7 * kG);
    }
    EXPECT_GT(k120.com_down, 2.5 * k60.com_down);
  }
}

// 13_29 starts with jumping jacks. While both feet are in the air the body is ballistic and
// its CoM must accelerate at -g: it does at the file's 30 fps (it would be -g/4 at 15 fps).
TEST(FrameRate, Cmu1329JumpingJacksFallAtGAt30Fps) {
  const Recording rec = ReadBvh(test::CmuClip("13_29"));
  const SkeletonRoles roles = DefaultRoles(rec);
  const Eigen::Matrix3Xd com = ComputeCom(rec, roles);
  double sum = 0.0;
  int airborne = 0;
  const double hz = rec.frame_rate;
  for (int f = 1; rec.time(f) < 4.0; ++f) {
    if (LowestFootPoint(rec, roles, f) < 0.08) continue;  // standing: ~0.03 m
    sum += (com(2, f + 1) - 2.0 * com(2, f) + com(2, f - 1)) * hz * hz;
    ++airborne;
  }
  ASSERT_GE(airborne, 10);
  EXPECT_NEAR(sum / airborne, -kG, 0.15 * kG);
}

// 74_07, 74_08 and 75_19 at the files' 30 fps: the CoM accelerates at 0.8-1.5 g while the
// person stands up, sits down or crouches (ground reaction force near zero or above twice
// the body weight). At 15 fps (captured at half the labelled rate) they stay below 0.5 g.
// None of them is a shipped demonstration; a manifest entry using one says
// `frame_rate: 15`.
TEST(FrameRate, Cmu74And75ClipsAreTooFastAt30FpsAndPlausibleAt15) {
  for (const char* id : {"74_07", "74_08", "75_19"}) {
    SCOPED_TRACE(id);
    const auto whole = [](const Recording& rec) {
      return PeakAccelerations(rec, DefaultRoles(rec), 0, rec.frames() - 1);
    };
    const Peaks k30 = whole(ReadBvh(test::CmuClip(id)));
    const Peaks k15 = whole(At(test::CmuClip(id), 15.0));
    EXPECT_GT(std::max(k30.com_down, k30.com_up), 0.8 * kG);
    EXPECT_LT(std::max(k15.com_down, k15.com_up), 0.5 * kG);
  }
}

}  // namespace
}  // namespace wbmo::mocap
