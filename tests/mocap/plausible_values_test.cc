// Issue #12: numbers read from a recording are finite AND plausible, the structure agrees with
// itself, and a deep skeleton is an error, not a stack overflow. Each case mutates
// tests/data/mocap/tiny.{bvh,mvnx} in one place and expects one wbmo::Error naming the file and
// the line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"

#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/lift.h"
#include "wbmo/mocap/reader.h"

namespace wbmo::mocap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path ScratchFile(const std::string& name) {
  static int counter = 0;
  const fs::path dir =
      fs::path(::testing::TempDir()) /
      ("wbmo_plausible_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
  fs::create_directories(dir);
  return dir / name;
}

// tiny.<ext> with the first `from` replaced by `to`, written to a scratch file.
fs::path Mutated(const std::string& ext, const std::string& from, const std::string& to) {
  std::ifstream in(test::MocapData("tiny." + ext));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path file = ScratchFile("mutated." + ext);
  std::ofstream(file) << text;
  return file;
}

std::string ErrorOf(const fs::path& file, const BvhOptions& options = {}) {
  return wbmo::ErrorOf([&] { ReadRecording(file, options); });
}

TEST(BvhPlausible, FrameTimeOutsideOneMillisecondToOneSecond) {
  for (const char* dt : {"1e308", "33.3333", "1e-320", "1.5"}) {
    EXPECT_THAT(ErrorOf(Mutated("bvh", "Frame Time: 0.5", std::string("Frame Time: ") + dt)),
                AllOf(HasSubstr("mutated.bvh:18: Frame Time: expected a positive number of "
                                "seconds in [0.001, 1]"),
                      HasSubstr(dt)))
        << dt;
  }
  EXPECT_EQ(ErrorOf(Mutated("bvh", "Frame Time: 0.5", "Frame Time: 0.001")), "no error");
}

TEST(BvhPlausible, PositionsFurtherThan100MetresFromTheOrigin) {
  // Root X of frame 2 (line 20), root Y of frame 3 (line 21); tiny.bvh is in metres.
  EXPECT_THAT(ErrorOf(Mutated("bvh", "1 2 3 90", "1e308 2 3 90")),
              AllOf(HasSubstr("mutated.bvh:20: frame 2: joint 'Base'"),
                    HasSubstr("from the origin (at most 100 m")));
  EXPECT_THAT(ErrorOf(Mutated("bvh", "-1 0.5 2", "-1 150 2")),
              HasSubstr("mutated.bvh:21: frame 3: joint 'Base'"));
  // An OFFSET of 1e308 puts the joint (not the root) out of range from frame 1 on.
  EXPECT_THAT(ErrorOf(Mutated("bvh", "OFFSET 1 0 0", "OFFSET 1e308 0 0")),
              HasSubstr("mutated.bvh:19: frame 1: joint 'Arm'"));
}

TEST(BvhPlausible, TheDroppedFirstFrameIsCheckedToo) {
  BvhOptions drop;
  drop.drop_first_frame = BvhOptions::DropFirst::kYes;
  EXPECT_THAT(ErrorOf(Mutated("bvh", "0 0 0 0 0 0 0 0 0", "0 0 -1e308 0 0 0 0 0 0"), drop),
              HasSubstr("mutated.bvh:19: frame 1: joint 'Base'"));
}

TEST(MocapPlausible, EmptyOrNonXmlFilesNameLineOne) {
  const fs::path empty = ScratchFile("empty.bvh");
  std::ofstream(empty).close();
  EXPECT_THAT(ErrorOf(empty), HasSubstr("empty.bvh:1: empty file: expected HIERARCHY"));
  const fs::path text = ScratchFile("text.mvnx");
  std::ofstream(text) << "HIERARCHY\nROOT Hips\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("text.mvnx:1: no XML element (not an MVNX file?)"));
}

TEST(BvhPlausible, RotationsBeyondTenTurns) {
  EXPECT_THAT(ErrorOf(Mutated("bvh", "1 2 3 90", "1 2 3 1e308")),
              HasSubstr("mutated.bvh:20: frame 2: value 4 (Base Xrotation) is 1e+308 degrees"));
  EXPECT_EQ(ErrorOf(Mutated("bvh", "1 2 3 90", "1 2 3 -3600")), "no error");
}

TEST(BvhPlausible, FrameCountHasAnUpperBound) {
  EXPECT_THAT(ErrorOf(Mutated("bvh", "Frames: 3", "Frames: 99999999999")),
              HasSubstr("mutated.bvh:17: Frames: expected a positive integer up to 10000000"));
}

TEST(BvhPlausible, DeepNestingIsAnErrorNotAStackOverflow) {
  const fs::path file = ScratchFile("deep.bvh");
  {
    std::ofstream out(file);
    out << "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
           "Zrotation Yrotation Xrotation\n";
    for (int i = 0; i < 20000; ++i) out << "JOINT J" << i << "\n{\nOFFSET 0 0 1\nCHANNELS 0\n";
    for (int i = 0; i <= 20000; ++i) out << "}\n";
    out << "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0 0 0\n";
  }
  // JOINT J255 is the 257th level (ROOT is the first) and starts at line 6 + 4 * 255.
  EXPECT_THAT(ErrorOf(file), HasSubstr("deep.bvh:1026: joint 'J255': nested deeper than 256 "
                                       "levels"));
}

// The "inf-inf s" window of issue #12 reached ResampleOnPhase, which indexed frames with NaN.
TEST(ResampleOnPhase, NonFiniteTimesOrNoFramesAreAnErrorNotACrash) {
  const Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Random(3, 10);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ResampleOnPhase(x, 60.0, inf, inf, 100), Error);
  EXPECT_THROW(ResampleOnPhase(x, 60.0, 0.0, std::nan(""), 100), Error);
  EXPECT_THROW(ResampleOnPhase(x, 0.0, 0.0, 0.1, 100), Error);
  EXPECT_THROW(ResampleOnPhase(Eigen::Matrix3Xd(3, 0), 60.0, 0.0, 0.1, 100), Error);
  EXPECT_TRUE(ResampleOnPhase(x, 60.0, 0.0, 9.0 / 60.0, 10).isApprox(x, 1e-12));
}

TEST(MvnxPlausible, FrameRateOutsideZeroTo1000Hz) {
  for (const char* hz : {"1e308", "2000"})
    EXPECT_THAT(
        ErrorOf(Mutated("mvnx", "frameRate=\"60\"", std::string("frameRate=\"") + hz + "\"")),
        AllOf(HasSubstr("mutated.mvnx:7: <subject>: attribute frameRate=\""),
              HasSubstr("expected a number of Hz in (0, 1000]")))
        << hz;
}

TEST(MvnxPlausible, PositionsAndCentreOfMassWithin100Metres) {
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "<position>0.1 0 1 0.1", "<position>0.1 0 1e308 0.1")),
              HasSubstr("mutated.mvnx:42: <position>: segment 'Root' in frame index=1 is 1e+308 m "
                        "from the origin (at most 100 m"));
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "<centerOfMass>0.2 0 1.2", "<centerOfMass>0.2 0 200")),
              HasSubstr("mutated.mvnx:48: <centerOfMass>: the centre of mass in frame index=2 is"));
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "<pos_s>0 0 0.5", "<pos_s>0 1e308 0.5")),
              HasSubstr("mutated.mvnx:12: <pos_s>: point 'pTop' is 1e+308 m from its segment"));
}

TEST(MvnxPlausible, QuaternionErrorsNameTheLine) {
  EXPECT_THAT(
      ErrorOf(Mutated("mvnx", "<orientation>1 0 0 0 1 0 0 0</orientation>\n\t\t\t\t<position>0.1",
                      "<orientation>1 0 0 0 0 0 0 0</orientation>\n\t\t\t\t<position>0.1")),
      HasSubstr("mutated.mvnx:41: <orientation>: segment 'Child', frame 1: "
                "orientation is not a unit quaternion (norm 0)"));
}

TEST(MvnxPlausible, TimesStrictlyIncrease) {
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "time=\"33\"", "time=\"10\"")),
              HasSubstr("mutated.mvnx:45: <frame>: frame index=2: time 10 ms is not after the "
                        "previous frame's 17 ms"));
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "time=\"33\"", "time=\"17\"")),
              HasSubstr("time 17 ms is not after the previous frame's 17 ms"));
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "time=\"33\"", "time=\"soon\"")),
              HasSubstr("mutated.mvnx:45: <frame>: attribute time=\"soon\": expected a finite"));
}

TEST(MvnxPlausible, SegmentCountAgreesWithTheSegments) {
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "segmentCount=\"2\">\n\t\t<segments>",
                              "segmentCount=\"3\">\n\t\t<segments>")),
              HasSubstr("mutated.mvnx:7: <subject>: segmentCount=\"3\" but <segments> holds 2"));
  EXPECT_THAT(
      ErrorOf(Mutated("mvnx", "<frames segmentCount=\"2\">", "<frames segmentCount=\"1\">")),
      HasSubstr("mutated.mvnx:29: <frames>: segmentCount=\"1\" but <segments> holds 2"));
}

TEST(MvnxPlausible, UndefinedEntitiesAndBadIdsAreRejectedEverywhere) {
  // In the text of an element the reader skips (<comment>).
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "tiny &amp; synthetic", "tiny &synth; data")),
              HasSubstr("mutated.mvnx:6: <comment>: unknown entity '&synth;'"));
  EXPECT_THAT(ErrorOf(Mutated("mvnx", "label=\"Child\" id=\"2\"", "label=\"Child\" id=\"two\"")),
              HasSubstr("mutated.mvnx:16: <segment>: attribute id=\"two\": expected a positive "
                        "integer"));
}

}  // namespace
}  // namespace wbmo::mocap
