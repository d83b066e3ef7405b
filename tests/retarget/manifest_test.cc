#include "wbmo/retarget/manifest.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "retarget/test_robot.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/reader.h"

namespace wbmo::retarget {
namespace {

using ::testing::HasSubstr;

// Eqs. 15-16: the hands must get below this height (m) to grasp the box.
constexpr double kHandZMax = 0.30;

// The earlier set (CMU subjects 13 and 26), kept next to the shipped manifest.
std::filesystem::path CmuMixedPath() {
  return DefaultManifestPath().parent_path() / "cmu_mixed.yaml";
}

TEST(Manifest, ShippedSetIsTableIFromOnePerson) {
  // The paper's Table I: r1-r4 back straight, s1-s5 back bent, all CMU subject 115, every
  // window detected automatically at the files' frame rate with the default step limit.
  const Manifest m = LoadManifest(DefaultManifestPath());
  ASSERT_EQ(m.entries.size(), 9u);
  const char* kIds[] = {"r1", "r2", "r3", "r4", "s1", "s2", "s3", "s4", "s5"};
  const char* kClips[] = {"115_06", "115_07", "115_08", "115_09", "115_01",
                          "115_02", "115_03", "115_04", "115_05"};
  for (std::size_t i = 0; i < m.entries.size(); ++i) {
    const ManifestEntry& e = m.entries[i];
    SCOPED_TRACE(e.id);
    EXPECT_EQ(e.id, kIds[i]);
    EXPECT_EQ(e.group, i < 4 ? "straight" : "bent");
    EXPECT_EQ(e.file.filename().string(), std::string(kClips[i]) + ".bvh");
    EXPECT_EQ(e.file.parent_path().filename().string(), "115");
    EXPECT_EQ(e.window, "auto");
    EXPECT_EQ(e.frame_rate, 0.0);
    EXPECT_EQ(e.lift.max_foot_motion, mocap::LiftOptions{}.max_foot_motion);
  }
}

TEST(Manifest, EveryEntryGivesAWellFormedDemonstration) {
  // Windows and picking hands as measured (data/demos/README.md).
  const Manifest m = LoadManifest(DefaultManifestPath());
  const RobotTargets robot = test::IcubLikeTargets();
  const struct {
    const char* id;
    double t0, t1;
    const char* hand;
  } kExpected[] = {
      {"r1", 0.83, 2.93, "right"}, {"r2", 1.08, 3.63, "right"}, {"r3", 1.30, 4.02, "right"},
      {"r4", 1.05, 3.35, "right"}, {"s1", 1.27, 3.50, "left"},  {"s2", 0.65, 3.33, "left"},
      {"s3", 1.10, 3.82, "left"},  {"s4", 0.83, 3.22, "right"}, {"s5", 1.83, 4.22, "right"}};
  for (const auto& ex : kExpected) {
    SCOPED_TRACE(ex.id);
    const Demonstration d = MakeDemonstration(m.at(ex.id), robot);
    EXPECT_EQ(d.id, ex.id);
    EXPECT_NEAR(d.t0, ex.t0, 0.05);
    EXPECT_NEAR(d.t1, ex.t1, 0.05);
    EXPECT_EQ(d.picking_hand, ex.hand);
    EXPECT_NEAR(d.frame_rate, 60.0, 1e-3);
    EXPECT_EQ(d.file_frame_rate, d.frame_rate);
    EXPECT_TRUE(d.AllFinite());
    // The robot hands go down towards the paper's grasp region (Eqs. 15-16: X > 0.15,
    // Z < 0.30) without going through the floor, and end above the return height (Eq. 17:
    // Z > 0.40).
    for (const char* hand : {"lhand", "rhand"}) {
      const Vec x = d.Column(std::string(hand) + "_x"), z = d.Column(std::string(hand) + "_z");
      EXPECT_GT(z.minCoeff(), 0.0) << hand;
      EXPECT_LT(z.minCoeff(), kHandZMax) << hand;
      EXPECT_GT(x.maxCoeff(), 0.15) << hand;
      EXPECT_GT(z(z.size() - 1), 0.40) << hand;
    }
    // The robot CoM stays above the feet (within 0.15 m of the origin in X).
    EXPECT_LT(d.Column("com_x").cwiseAbs().maxCoeff(), 0.15);
  }
}

TEST(Manifest, FrameRateOverrideRetimesTheDemonstration) {
  const Manifest m = LoadManifest(DefaultManifestPath());
  const RobotTargets robot = test::IcubLikeTargets();
  const Demonstration at60 = MakeDemonstration(m.at("r1"), robot);
  ManifestEntry e = m.at("r1");
  e.frame_rate = 120.0;  // as the older conversions labelled it
  const Demonstration at120 = MakeDemonstration(e, robot);
  EXPECT_DOUBLE_EQ(at120.frame_rate, 120.0);
  EXPECT_NEAR(at120.file_frame_rate, 60.0, 1e-3);
  // Half the time for the same frames. The detection's rest speeds are in m/s, so at twice the
  // speed the window ends are found a few frames further from the lowest point: 0.59, not 0.5.
  EXPECT_GT(at120.duration, 0.5 * at60.duration);
  EXPECT_LT(at120.duration, 0.65 * at60.duration);
  EXPECT_NEAR(at120.t0, 0.5 * at60.t0, 0.1);
  // The rates travel with the CSV.
  const auto file = std::filesystem::temp_directory_path() / "wbmo_manifest_test_r1_120.csv";
  SaveDemonstration(file, at120);
  const Demonstration back = LoadDemonstration(file);
  EXPECT_EQ(back.frame_rate, at120.frame_rate);
  EXPECT_EQ(back.file_frame_rate, at120.file_frame_rate);
  std::filesystem::remove(file);
  // Out of range after loading (set from code): the error names the entry's line and key.
  e.frame_rate = 2000.0;
  try {
    MakeDemonstration(e, robot);
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    EXPECT_THAT(err.what(), HasSubstr("manifest.yaml:"));
    EXPECT_THAT(err.what(), HasSubstr("demonstrations.r1.frame_rate"));
  }
}

TEST(Manifest, EarlierCmuSetStillGivesItsDemonstrations) {
  // cmu_mixed.yaml: 2 straight + 3 bent lifts of subjects 13 and 26 (30 fps).
  const Manifest m = LoadManifest(CmuMixedPath());
  const RobotTargets robot = test::IcubLikeTargets();
  const struct {
    const char* id;
    double t0, t1;
    const char* hand;
  } kExpected[] = {{"r1", 31.6, 34.5, "left"},
                   {"r2", 34.7, 37.6, "left"},
                   {"s1", 0.7, 3.2, "left"},
                   {"s2", 0.8, 3.7, "left"},
                   {"s3", 18.3, 19.9, "left"}};
  ASSERT_EQ(m.entries.size(), 5u);
  for (const auto& ex : kExpected) {
    SCOPED_TRACE(ex.id);
    const Demonstration d = MakeDemonstration(m.at(ex.id), robot);
    EXPECT_NEAR(d.t0, ex.t0, 0.3);
    EXPECT_NEAR(d.t1, ex.t1, 0.3);
    EXPECT_EQ(d.picking_hand, ex.hand);
    EXPECT_NEAR(d.frame_rate, 30.0, 1e-3);
    EXPECT_TRUE(d.AllFinite());
  }
}

TEST(Manifest, SelectsExactlyOneWindowPerEntry) {
  const Manifest m = LoadManifest(CmuMixedPath());
  ManifestEntry e = m.at("r2");
  e.window = "auto";  // 13_29 holds several lifts
  try {
    MakeDemonstration(e, test::IcubLikeTargets());
    FAIL();
  } catch (const Error& err) {
    EXPECT_THAT(err.what(), HasSubstr("cmu_mixed.yaml"));
    EXPECT_THAT(err.what(), HasSubstr("selects 4 lifts in 13_29.bvh; choose one with auto@"));
  }
  e = m.at("r1");
  e.lift.max_foot_motion = 0.05;  // without the documented allowance squat A is rejected
  try {
    MakeDemonstration(e, test::IcubLikeTargets());
    FAIL();
  } catch (const Error& err) {
    EXPECT_THAT(err.what(), HasSubstr("a foot moved"));
  }
}

TEST(Manifest, LeftOutBendOversWouldSendTheRobotHandsThroughTheFloor) {
  // 13_29 bend-overs 1 and 3 start with the picking hand raised overhead (1.3-1.6 m), so
  // Eq. 10 (relative to the start) puts the robot hand below the floor: not used.
  const Manifest m = LoadManifest(CmuMixedPath());
  for (const char* at : {"auto@17.0", "auto@21.0"}) {
    SCOPED_TRACE(at);
    ManifestEntry e = m.at("s3");
    e.window = at;
    const Demonstration d = MakeDemonstration(e, test::IcubLikeTargets());
    const Vec h = d.Column(d.picking_hand == "left" ? "human_lhand_z" : "human_rhand_z");
    EXPECT_GT(h(0), 1.3);
    EXPECT_LT(d.Column("lhand_z").minCoeff(), -0.1);
  }
}

std::filesystem::path WriteManifest(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "wbmo_manifest_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file;
}

TEST(Manifest, BadManifestsAreClearErrors) {
  const std::string clip = test::CmuClip("26_11").string();
  // An entry whose frame_rate (line 5) is `value`.
  const auto Rate = [&](const std::string& value) {
    return "demonstrations:\n  - id: a\n    file: " + clip +
           "\n    group: bent\n    frame_rate: " + value + "\n    note: test\n";
  };
  const struct {
    const char* name;
    std::string text;
    const char* expect;
  } kBad[] = {
      {"group.yaml", "demonstrations:\n  - id: a\n    file: " + clip + "\n    group: curved\n",
       ":4: demonstrations[0].group: expected straight or bent"},
      {"dup.yaml",
       "demonstrations:\n  - {id: a, file: " + clip + ", group: bent}\n  - {id: a, file: " + clip +
           ", group: bent}\n",
       "duplicate or empty id 'a'"},
      {"missing.yaml", "demonstrations:\n  - {id: a, file: nowhere.bvh, group: bent}\n",
       "recording not found"},
      // Issue #12: a folder used to pass as a recording of unknown format ''.
      {"folder.yaml", "demonstrations:\n  - {id: a, file: " + clip + "/.., group: bent}\n",
       "demonstrations[0].file: '"},
      {"folder2.yaml", "demonstrations:\n  - {id: a, file: " + clip + "/.., group: bent}\n",
       "' is a directory, expected a recording (.bvh, .mvnx)"},
      {"window.yaml",
       "demonstrations:\n  - {id: a, file: " + clip + ", group: bent, window: 3-4}\n",
       "window '3-4': expected auto, auto@T or T0:T1"},
      {"key.yaml", "demonstrations:\n  - {id: a, file: " + clip + ", group: bent, colour: red}\n",
       "colour"},
      {"note.yaml",
       "demonstrations:\n  - {id: a, file: " + clip + ", group: bent, max_foot_motion: 0.1}\n",
       "needs a 'note'"},
      {"empty.yaml", "demonstrations: []\n", "lists no demonstration"},
      {"rate_zero.yaml", Rate("0"), ":5: demonstrations[0].frame_rate: expected a finite frame"},
      {"rate_negative.yaml", Rate("-60"), ":5: demonstrations[0].frame_rate: expected a finite"},
      {"rate_high.yaml", Rate("1000.5"), ":5: demonstrations[0].frame_rate: expected a finite"},
      {"rate_nan.yaml", Rate(".nan"), ":5: demonstrations[0].frame_rate: expected a number"},
      {"rate_inf.yaml", Rate(".inf"), ":5: demonstrations[0].frame_rate: expected a number"},
      {"rate_text.yaml", Rate("fast"), ":5: demonstrations[0].frame_rate"},
      {"rate_note.yaml",
       "demonstrations:\n  - id: a\n    file: " + clip + "\n    group: bent\n    frame_rate: 120\n",
       ":5: demonstrations[0].frame_rate: a frame-rate override needs a 'note'"},
  };
  for (const auto& b : kBad) {
    SCOPED_TRACE(b.name);
    try {
      LoadManifest(WriteManifest(b.name, b.text));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(b.name));
      EXPECT_THAT(e.what(), HasSubstr(b.expect));
    }
  }
}

TEST(Manifest, ShippedClipsMatchTheirChecksums) {
  // The SHA256SUMS next to every clip either manifest uses lists it (sha256sum -c checks them).
  for (const auto& path : {DefaultManifestPath(), CmuMixedPath()}) {
    const Manifest m = LoadManifest(path);
    for (const auto& e : m.entries) {
      std::ifstream sums(e.file.parent_path() / "SHA256SUMS");
      const std::string text((std::istreambuf_iterator<char>(sums)), {});
      EXPECT_THAT(text, HasSubstr("  " + e.file.filename().string())) << path << " " << e.id;
    }
  }
}

}  // namespace
}  // namespace wbmo::retarget
