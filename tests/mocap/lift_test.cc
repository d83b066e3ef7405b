#include "wbmo/mocap/lift.h"

#include <cmath>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/bvh.h"

namespace wbmo::mocap {
namespace {

using ::testing::HasSubstr;

struct Clip {
  Recording rec;
  SkeletonRoles roles;
  LiftSignals signals;
  std::vector<LiftWindow> lifts;
};

const Clip& Load(const std::string& id) {
  static std::map<std::string, Clip> cache;
  auto it = cache.find(id);
  if (it != cache.end()) return it->second;
  Clip c;
  c.rec = ReadBvh(test::CmuClip(id));
  c.roles = DefaultRoles(c.rec);
  c.signals = ComputeLiftSignals(c.rec, c.roles);
  c.lifts = DetectLifts(c.rec, c.roles);
  return cache.emplace(id, std::move(c)).first->second;
}

// The candidate whose window overlaps [t0, t1] most.
const LiftWindow* Near(const std::vector<LiftWindow>& lifts, double t0, double t1) {
  const LiftWindow* best = nullptr;
  double overlap = 0.0;
  for (const auto& w : lifts) {
    const double o = std::min(w.t1, t1) - std::max(w.t0, t0);
    if (o > overlap) {
      overlap = o;
      best = &w;
    }
  }
  return best;
}

// Accepted windows contain the lowest hand point of the window and start and end standing.
void ExpectWellFormed(const Clip& c, const LiftWindow& w) {
  EXPECT_LE(w.begin, w.lowest);
  EXPECT_LE(w.lowest, w.end);
  const Eigen::VectorXd h = c.signals.hand_left.cwiseMin(c.signals.hand_right);
  EXPECT_DOUBLE_EQ(h.segment(w.begin, w.end - w.begin + 1).minCoeff(), h(w.lowest));
  EXPECT_TRUE(c.signals.standing[w.begin]) << w.Describe();
  EXPECT_TRUE(c.signals.standing[w.end]) << w.Describe();
  EXPECT_LT(w.lowest_height, LiftOptions{}.hand_low * c.signals.leg_length);
  EXPECT_LE(w.foot_relocation[0], LiftOptions{}.max_foot_motion);
  EXPECT_LE(w.foot_relocation[1], LiftOptions{}.max_foot_motion);
}

// The lifts of 13_29 as measured in data/cmu/README.md (s, T-pose dropped).
struct Expected {
  const char* name;
  double t0, t1, lowest_at;
  const char* hand;
};
const Expected k1329[] = {{"bend-over 1", 16.2, 18.0, 17.0, "right"},
                          {"bend-over 2", 18.3, 19.9, 19.0, "left"},
                          {"bend-over 3", 20.3, 22.0, 21.0, "right"},
                          {"squat A", 31.6, 34.5, 33.1, "left"},
                          {"squat B", 34.7, 37.6, 36.3, "left"}};

TEST(Lift, FindsTheSquatsAndBendOversOf1329WithinAThirdOfASecond) {
  const Clip& c = Load("13_29");
  ASSERT_EQ(c.lifts.size(), 5u);  // the jumping jacks, twists and knee raises are not lifts
  for (const Expected& e : k1329) {
    SCOPED_TRACE(e.name);
    const LiftWindow* w = Near(c.lifts, e.t0, e.t1);
    ASSERT_NE(w, nullptr);
    EXPECT_NEAR(w->t0, e.t0, 0.3);
    EXPECT_NEAR(w->t1, e.t1, 0.3);
    EXPECT_NEAR(w->lowest / c.rec.frame_rate, e.lowest_at, 0.2);
    EXPECT_EQ(w->picking_hand, e.hand);
  }
}

TEST(Lift, SquatASlidesTheRightFootFiveCentimetres) {
  // The right foot slides ~7 cm at 31.8 s and ends 5.0 cm from its start: just over the
  // 5 cm limit, so squat A needs the manifest's documented allowance.
  const Clip& c = Load("13_29");
  const LiftWindow* a = Near(c.lifts, 31.6, 34.5);
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->accepted);
  EXPECT_THAT(a->reason, HasSubstr("right sole centre"));
  EXPECT_GT(a->foot_excursion[1], 0.06);
  LiftOptions lenient;
  lenient.max_foot_motion = 0.07;
  const auto again = DetectLifts(c.rec, c.roles, lenient);
  const LiftWindow* b = Near(again, 31.6, 34.5);
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(b->accepted) << b->reason;
}

TEST(Lift, AcceptedWindowsAreWellFormed) {
  int accepted = 0;
  for (const std::string id :
       {"13_29", "26_10", "26_11", "64_26", "64_27", "64_28", "74_07", "74_08", "75_19", "77_08"}) {
    SCOPED_TRACE(id);
    const Clip& c = Load(id);
    for (const auto& w : c.lifts) {
      EXPECT_EQ(w.accepted, w.reason.empty());
      if (w.accepted) {
        ExpectWellFormed(c, w);
        ++accepted;
      }
    }
  }
  EXPECT_EQ(accepted, 4 + 1 + 1 + 2);  // 13_29 (A needs 7 cm), 26_10, 26_11, 75_19
}

TEST(Lift, SingleLiftOfEachOtherCompleteClip) {
  for (const std::string id : {"26_10", "26_11"}) {
    SCOPED_TRACE(id);
    const Clip& c = Load(id);
    ASSERT_EQ(c.lifts.size(), 1u);
    EXPECT_TRUE(c.lifts[0].accepted) << c.lifts[0].reason;
  }
  // 26_11: hands lowest at ~2.0 s (README), both hands go down (left slightly lower).
  EXPECT_NEAR(Load("26_11").lifts[0].lowest_time, 2.0, 0.2);
  EXPECT_NEAR(Load("26_10").lifts[0].lowest_time, 2.4, 0.2);
  // 64_26-28: one right-handed pick each, stepping towards the ball: rejected.
  for (const std::string id : {"64_26", "64_27", "64_28"}) {
    SCOPED_TRACE(id);
    const Clip& c = Load(id);
    ASSERT_EQ(c.lifts.size(), 1u);
    EXPECT_EQ(c.lifts[0].picking_hand, "right");
    EXPECT_FALSE(c.lifts[0].accepted);
    EXPECT_THAT(c.lifts[0].reason, HasSubstr("foot moved"));
  }
  // 75_19: two squats onto a low seat, feet still (accepted by the rules; the manifest
  // leaves them out, see data/demos/README.md).
  EXPECT_EQ(Load("75_19").lifts.size(), 2u);
  // 77_08: two crouches with the feet shuffling, one candidate (no standing in between).
  ASSERT_EQ(Load("77_08").lifts.size(), 1u);
  EXPECT_THAT(Load("77_08").lifts[0].reason, HasSubstr("foot moved"));
}

// Subject 115's nine box lifts as measured (data/demos/README.md): one accepted lift per clip,
// both hands down together, and the measured class: squats (06-09: legs bent to less than
// 0.55 of their length, trunk under 35 deg) and stoops (01-05: legs nearly straight, trunk
// 65-80 deg from vertical).
TEST(Lift, Subject115HasOneTwoHandedLiftPerClipOfTheMeasuredKind) {
  const struct {
    int trial;
    double t0, t1, lowest_at;
    bool squat;
  } kExpected[] = {
      {1, 1.27, 3.50, 2.23, false}, {2, 0.65, 3.33, 1.60, false}, {3, 1.10, 3.82, 2.10, false},
      {4, 0.83, 3.22, 1.65, false}, {5, 1.83, 4.22, 2.72, false}, {6, 0.83, 2.93, 1.62, true},
      {7, 1.08, 3.63, 2.02, true},  {8, 1.30, 4.02, 2.15, true},  {9, 1.05, 3.35, 2.10, true}};
  for (const auto& e : kExpected) {
    SCOPED_TRACE(e.trial);
    Clip c;
    c.rec = ReadBvh(test::Cmu115Clip(e.trial));
    c.roles = DefaultRoles(c.rec);
    c.signals = ComputeLiftSignals(c.rec, c.roles);
    c.lifts = DetectLifts(c.rec, c.roles);
    ASSERT_EQ(c.lifts.size(), 1u);
    const LiftWindow& w = c.lifts[0];
    ASSERT_TRUE(w.accepted) << w.reason;
    ExpectWellFormed(c, w);
    EXPECT_NEAR(w.t0, e.t0, 0.05);
    EXPECT_NEAR(w.t1, e.t1, 0.05);
    EXPECT_NEAR(w.lowest_time, e.lowest_at, 0.05);
    EXPECT_LT(std::max(w.foot_relocation[0], w.foot_relocation[1]), 0.03);
    const int m = w.lowest;
    EXPECT_LT(std::abs(c.signals.hand_left(m) - c.signals.hand_right(m)), 0.03);
    if (e.squat) {
      EXPECT_LT(c.signals.leg_extension(m), 0.55);
      EXPECT_LT(c.signals.trunk_deg(m), 35.0);
    } else {
      EXPECT_GT(c.signals.leg_extension(m), 0.9);
      EXPECT_GT(c.signals.trunk_deg(m), 65.0);
      EXPECT_LT(c.signals.trunk_deg(m), 80.0);
    }
  }
}

TEST(Lift, ClipsStartingCrouchedAreRejectedWithAReason) {
  for (const std::string id : {"74_07", "74_08"}) {
    SCOPED_TRACE(id);
    const Clip& c = Load(id);
    ASSERT_EQ(c.lifts.size(), 1u);
    EXPECT_FALSE(c.lifts[0].accepted);
    EXPECT_THAT(c.lifts[0].reason, HasSubstr("does not start standing"));
    EXPECT_THROW(SelectLifts(c.rec, c.roles, ParseWindowSpec("auto", {}), {}, {}), Error);
    try {
      SelectLifts(c.rec, c.roles, ParseWindowSpec("auto", {}), {}, {"manifest.yaml", 3, "window"});
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("manifest.yaml:3"));
      EXPECT_THAT(e.what(), HasSubstr(id + ".bvh"));
      EXPECT_THAT(e.what(), HasSubstr("does not start standing"));
    }
  }
}

TEST(Lift, NoLiftIsAClearError) {
  const Clip& c = Load("13_29");
  const Recording jumping = SliceRecording(c.rec, 0, 300);  // jumping jacks, 0-10 s
  EXPECT_TRUE(DetectLifts(jumping, c.roles).empty());
  try {
    SelectLifts(jumping, c.roles, ParseWindowSpec("auto", {}), {}, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no lift found"));
  }
}

TEST(Lift, WindowSpecs) {
  const Clip& c = Load("13_29");
  const auto at = SelectLifts(c.rec, c.roles, ParseWindowSpec("auto@36.3", {}), {}, {});
  ASSERT_EQ(at.size(), 1u);
  EXPECT_NEAR(at[0].t0, 34.7, 0.3);
  EXPECT_EQ(SelectLifts(c.rec, c.roles, ParseWindowSpec("auto", {}), {}, {}).size(), 4u);
  EXPECT_THROW(SelectLifts(c.rec, c.roles, ParseWindowSpec("auto@5", {}), {}, {}), Error);
  EXPECT_THROW(SelectLifts(c.rec, c.roles, ParseWindowSpec("auto@33", {}), {}, {}), Error);

  // A given window gets the same checks.
  const auto manual = SelectLifts(c.rec, c.roles, ParseWindowSpec("34.7:37.6", {}), {}, {});
  ASSERT_EQ(manual.size(), 1u);
  EXPECT_TRUE(manual[0].manual);
  EXPECT_EQ(manual[0].picking_hand, "left");
  const LiftWindow crouched = CheckWindow(Load("74_08").rec, Load("74_08").roles, 0.0, 1.0, {}, {});
  EXPECT_FALSE(crouched.accepted);
  EXPECT_THAT(crouched.reason, HasSubstr("does not start standing"));

  for (const std::string bad : {"", "autox", "3", "a:b", "5:5", "6:2", "auto@x", "1:2:3"})
    EXPECT_THROW(ParseWindowSpec(bad, {"m.yaml", 7, "window"}), Error) << bad;
  try {
    ParseWindowSpec("5:5", {"m.yaml", 7, "window"});
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("m.yaml:7: window: empty window"));
  }
  EXPECT_THROW(CheckWindow(c.rec, c.roles, 3.0, 3.01, {}, {}), Error);   // < 2 frames
  EXPECT_THROW(CheckWindow(c.rec, c.roles, 30.0, 60.0, {}, {}), Error);  // outside
  EXPECT_THROW(CheckWindow(c.rec, c.roles, 4.0, 2.0, {}, {}), Error);    // reversed
}

TEST(Lift, ResampleOnPhaseInterpolatesLinearly) {
  const int F = 11;
  Eigen::Matrix3Xd x(3, F);
  for (int f = 0; f < F; ++f) x.col(f) << f, 2.0 * f, -f * 0.5;
  const double rate = 10.0;  // frame f at t = f / 10
  const Eigen::Matrix3Xd y = ResampleOnPhase(x, rate, 0.2, 0.7, 6);
  ASSERT_EQ(y.cols(), 6);
  for (int k = 0; k < 6; ++k) {
    const double t = 0.2 + 0.1 * k;  // z_k = k / 5
    EXPECT_NEAR(y(0, k), t * rate, 1e-12);
    EXPECT_NEAR(y(1, k), 2 * t * rate, 1e-12);
    EXPECT_NEAR(y(2, k), -0.5 * t * rate, 1e-12);
  }
  EXPECT_THROW(ResampleOnPhase(x, rate, 0.2, 0.7, 1), Error);
}

}  // namespace
}  // namespace wbmo::mocap
