#include "wbmo/mocap/mvnx.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "error_of.h"
#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/bvh.h"

namespace wbmo::mocap {
namespace {

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("wbmo_mocap_test_" + name);
}

void ExpectSameRecording(const Recording& a, const Recording& b, double tol) {
  ASSERT_EQ(a.frames(), b.frames());
  ASSERT_EQ(a.segments.size(), b.segments.size());
  EXPECT_EQ(a.frame_rate, b.frame_rate);
  EXPECT_EQ(a.has_com(), b.has_com());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_EQ(a.segments[s].name, b.segments[s].name);
    EXPECT_EQ(a.segments[s].parent, b.segments[s].parent);
    ASSERT_EQ(a.segments[s].points.size(), b.segments[s].points.size());
    for (std::size_t k = 0; k < a.segments[s].points.size(); ++k) {
      EXPECT_EQ(a.segments[s].points[k].name, b.segments[s].points[k].name);
      EXPECT_LE((a.segments[s].points[k].offset - b.segments[s].points[k].offset).norm(), tol);
    }
    EXPECT_LE((a.position[s] - b.position[s]).cwiseAbs().maxCoeff(), tol);
    EXPECT_LE((a.orientation[s] - b.orientation[s]).cwiseAbs().maxCoeff(), tol);
  }
  if (a.has_com()) {
    EXPECT_LE((a.com - b.com).cwiseAbs().maxCoeff(), tol);
  }
}

TEST(Mvnx, SmallVersion4FileWithCalibrationFramesAndNineValueCoM) {
  const Recording rec = ReadMvnx(test::MocapData("tiny.mvnx"));
  EXPECT_EQ(rec.version, "4");
  EXPECT_EQ(rec.label, "tiny <test>");  // entities decoded
  EXPECT_EQ(rec.frame_rate, 60.0);
  ASSERT_EQ(rec.frames(), 3);  // the "identity" frame is skipped
  ASSERT_EQ(rec.segments.size(), 2u);
  EXPECT_EQ(rec.segments[1].parent, 0);
  ASSERT_EQ(rec.segments[0].points.size(), 1u);
  EXPECT_EQ(rec.segments[0].points[0].offset, Vec3(0, 0, 0.5));
  EXPECT_TRUE(rec.has_com());
  EXPECT_EQ(rec.com.col(0), Vec3(0, 0, 1.2));  // the first 3 of 9 values
  EXPECT_EQ(rec.com.col(2), Vec3(0.2, 0, 1.2));
  EXPECT_EQ(rec.position[1].col(1), Vec3(0.1, 0, 1.5));
  // Child turned 90 deg about Z in frame 0 (scalar first).
  const Quat q = SegmentOrientation(rec, 1, 0);
  EXPECT_NEAR((q * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_EQ(PointPosition(rec, ResolvePoint(rec, "Root/pTop", {}), 0), Vec3(0, 0, 1.5));
}

TEST(Mvnx, DeclaredLatin1EncodingIsDecodedToUtf8) {
  // tiny_latin1.mvnx is tiny.mvnx declared encoding="ISO-8859-1" with Latin-1 bytes in a
  // comment, the subject label, a segment label (also in a joint connector) and a point.
  const Recording latin = ReadMvnx(test::MocapData("tiny_latin1.mvnx"));
  const Recording tiny = ReadMvnx(test::MocapData("tiny.mvnx"));
  EXPECT_EQ(latin.label, "tiny <test> caf\xC3\xA9");  // UTF-8 of "café"
  ASSERT_EQ(latin.segments.size(), 2u);
  EXPECT_EQ(latin.segments[1].name, "Ch\xC3\xAFld");
  EXPECT_EQ(latin.segments[1].parent, 0);  // the connector names the decoded segment
  ASSERT_EQ(latin.segments[0].points.size(), 1u);
  EXPECT_EQ(latin.segments[0].points[0].name, "pT\xC3\xB6p");
  EXPECT_EQ(latin.segments[0].points[0].offset, tiny.segments[0].points[0].offset);
  ASSERT_EQ(latin.frames(), tiny.frames());
  for (std::size_t s = 0; s < tiny.segments.size(); ++s) {
    EXPECT_EQ(latin.position[s], tiny.position[s]);
    EXPECT_EQ(latin.orientation[s], tiny.orientation[s]);
  }
  EXPECT_EQ(latin.com, tiny.com);
}

TEST(Mvnx, ErrorLinesBeyond65535AreExact) {
  // libxml2 keeps element lines in 16 bits; the reader takes longer ones from the text nodes.
  std::string text;
  {
    std::ifstream in(test::MocapData("tiny.mvnx"));
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::size_t frame = text.find("\t\t\t<frame time=\"33\"");
  ASSERT_NE(frame, std::string::npos);
  const int blank_lines = 70000;
  text.insert(frame, std::string(blank_lines, '\n'));
  const std::size_t pos = text.find("<position>0.2 0 1", frame);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 17, "<position>0.2 0 nan");
  const auto file = TempFile("long.mvnx");
  std::ofstream(file) << text;
  // tiny.mvnx has that frame at line 45 and its <position> at 47.
  const std::string err = ErrorOf([&] { ReadMvnx(file); });
  EXPECT_NE(err.find(fmt::format("long.mvnx:{}: <position>", 47 + blank_lines)), std::string::npos)
      << err;
  // The same file with a mismatched end tag there, and cut off inside that <position>.
  std::string mismatched = text;
  mismatched.replace(mismatched.find("</position>", pos), 11, "</positon>");
  std::ofstream(file) << mismatched;
  EXPECT_NE(ErrorOf([&] { ReadMvnx(file); })
                .find(fmt::format(":{}: </positon>: expected </position> (opened at line {})",
                                  47 + blank_lines, 47 + blank_lines)),
            std::string::npos);
  std::ofstream(file) << text.substr(0, pos + 15);
  EXPECT_NE(ErrorOf([&] { ReadMvnx(file); }).find("file ends inside <position>"),
            std::string::npos);
  std::filesystem::remove(file);
}

TEST(Mvnx, RealXsensRecording) {
  if (!std::filesystem::exists(test::XsensKicking()))
    GTEST_SKIP() << "../shared/data/xsens/kicking-003.mvnx not present (not shipped)";
  const Recording rec = ReadMvnx(test::XsensKicking());
  EXPECT_EQ(rec.format, "mvnx");
  EXPECT_EQ(rec.version, "3");
  EXPECT_EQ(rec.frame_rate, 240.0);
  EXPECT_EQ(rec.frames(), 540);  // 542 frames, of which npose and tpose are skipped
  EXPECT_EQ(rec.segments.size(), 23u);
  EXPECT_EQ(rec.skeleton, "xsens23");
  EXPECT_TRUE(rec.has_com());
  // First normal frame, first values of the file.
  EXPECT_DOUBLE_EQ(rec.position[0](0, 0), 1.113639);
  EXPECT_DOUBLE_EQ(rec.orientation[0](0, 0), -0.209431);
  EXPECT_DOUBLE_EQ(rec.com(2, 0), 0.952957);
  EXPECT_DOUBLE_EQ(rec.com(0, 539), 1.076897);
  // Skeleton from <joints>: Pelvis is the root, L5's parent is Pelvis.
  EXPECT_EQ(rec.segments[0].parent, -1);
  EXPECT_EQ(rec.segments[rec.FindSegment("L5")].parent, 0);
  EXPECT_EQ(rec.segments[rec.FindSegment("LeftToe")].parent, rec.FindSegment("LeftFoot"));
}

TEST(Mvnx, RealRecordingRoundTripIsExact) {
  if (!std::filesystem::exists(test::XsensKicking()))
    GTEST_SKIP() << "../shared/data/xsens/kicking-003.mvnx not present (not shipped)";
  const Recording rec = ReadMvnx(test::XsensKicking());
  const auto out = TempFile("kicking.mvnx");
  WriteMvnx(out, rec);
  const Recording back = ReadMvnx(out);
  ExpectSameRecording(rec, back, 0.0);
  std::filesystem::remove(out);
}

TEST(Mvnx, BvhToMvnxRoundTripIsExact) {
  const Recording rec = ReadBvh(test::CmuClip("26_11"));
  const auto out = TempFile("26_11.mvnx");
  WriteMvnx(out, rec);
  const Recording back = ReadMvnx(out);
  ExpectSameRecording(rec, back, 0.0);
  EXPECT_EQ(back.skeleton, "cmu31");
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace wbmo::mocap
