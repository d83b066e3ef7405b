#include "wbmo/mocap/bvh.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/skeleton.h"

namespace wbmo::mocap {
namespace {

using test::CmuClip;

// Frames: line of each shipped clip; the first (T-pose) frame is dropped.
const std::map<std::string, int> kClipFrames = {
    {"13_29", 1149}, {"26_10", 175}, {"26_11", 138}, {"64_26", 141}, {"64_27", 143},
    {"64_28", 130},  {"74_07", 78},  {"74_08", 43},  {"75_19", 193}, {"77_08", 253}};

TEST(Bvh, EveryShippedCmuClipParsesWithItsExactFrameCount) {
  for (const auto& [id, frames] : kClipFrames) {
    SCOPED_TRACE(id);
    const Recording rec = ReadBvh(CmuClip(id));
    EXPECT_EQ(rec.frames(), frames - 1);
    EXPECT_EQ(rec.skeleton, "cmu31");
    EXPECT_EQ(rec.segments.size(), 31u);
    EXPECT_NEAR(rec.frame_rate, 1.0 / 0.0333332, 1e-9);
    EXPECT_FALSE(rec.has_com());
    const Recording all = ReadBvh(CmuClip(id), {.drop_first_frame = BvhOptions::DropFirst::kNo});
    EXPECT_EQ(all.frames(), frames);
  }
}

// Frames: line of subject 115's nine box lifts (60 fps, T-pose first).
const std::map<int, int> k115Frames = {{1, 470}, {2, 401}, {3, 453}, {4, 382}, {5, 586},
                                       {6, 358}, {7, 417}, {8, 487}, {9, 400}};

TEST(Bvh, Subject115ClipsParseAt60Fps) {
  for (const auto& [trial, frames] : k115Frames) {
    SCOPED_TRACE(trial);
    const Recording rec = ReadBvh(test::Cmu115Clip(trial));
    EXPECT_EQ(rec.frames(), frames - 1);
    EXPECT_EQ(rec.skeleton, "cmu31");
    EXPECT_NEAR(rec.frame_rate, 1.0 / 0.0166667, 1e-9);
    EXPECT_EQ(rec.file_frame_rate, rec.frame_rate);
    EXPECT_FALSE(rec.frame_rate_overridden());
  }
}

std::string ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Bvh, ReadsTheMixedLineEndingsOfSubject115) {
  // The shipped file as published: CRLF everywhere but four LF lines (ROOT, Frames:,
  // Frame Time:, first motion line). If git ever normalizes it, this fails first.
  const std::string raw = ReadBytes(test::Cmu115Clip(6));
  std::size_t crlf = 0, lf = 0;
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (raw[i] == '\n') (i > 0 && raw[i - 1] == '\r' ? crlf : lf)++;
  EXPECT_EQ(crlf, 541u);
  EXPECT_EQ(lf, 4u);
  // The same text with LF only and with CRLF only reads to the same recording.
  std::string lf_only, crlf_only;
  for (char c : raw)
    if (c != '\r') lf_only += c;
  for (char c : lf_only) crlf_only += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto dir = std::filesystem::temp_directory_path() / "wbmo_bvh_line_endings";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "lf.bvh", std::ios::binary) << lf_only;
  std::ofstream(dir / "crlf.bvh", std::ios::binary) << crlf_only;
  const Recording mixed = ReadBvh(test::Cmu115Clip(6));
  ASSERT_EQ(mixed.frames(), 357);
  for (const char* name : {"lf.bvh", "crlf.bvh"}) {
    SCOPED_TRACE(name);
    const Recording other = ReadBvh(dir / name);
    ASSERT_EQ(other.frames(), mixed.frames());
    EXPECT_EQ(other.frame_rate, mixed.frame_rate);
    ASSERT_EQ(other.segments.size(), mixed.segments.size());
    for (std::size_t s = 0; s < mixed.segments.size(); ++s) {
      EXPECT_EQ(other.segments[s].name, mixed.segments[s].name);
      EXPECT_EQ(other.position[s], mixed.position[s]);
      EXPECT_EQ(other.orientation[s], mixed.orientation[s]);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Bvh, BoneLengthsAreConstantOverAllFrames) {
  for (const std::string id : {"13_29", "26_10", "74_08"}) {
    SCOPED_TRACE(id);
    const Recording rec = ReadBvh(CmuClip(id));
    for (std::size_t s = 0; s < rec.segments.size(); ++s) {
      const int p = rec.segments[s].parent;
      if (p < 0) continue;
      const double l0 = (rec.position[s].col(0) - rec.position[p].col(0)).norm();
      for (int f = 1; f < rec.frames(); ++f)
        ASSERT_NEAR((rec.position[s].col(f) - rec.position[p].col(f)).norm(), l0, 1e-9)
            << rec.segments[s].name << " frame " << f;
    }
  }
}

TEST(Bvh, CmuUnitsAndUpAxisGiveAnAdultStandingZUp) {
  const Recording rec = ReadBvh(CmuClip("26_11"));
  const SkeletonRoles roles = DefaultRoles(rec);
  const double head = PointPosition(rec, roles.at("head"), 0).z();
  const double toe = PointPosition(rec, roles.at("left_toe"), 0).z();
  // Standing: the top of the head is 1.5-1.9 m above the toes.
  EXPECT_GT(head - toe, 1.45);
  EXPECT_LT(head - toe, 1.95);
  // Thigh length (hip -> knee) of an adult: 0.35-0.5 m.
  const double thigh =
      (PointPosition(rec, roles.at("left_knee"), 0) - PointPosition(rec, roles.at("left_hip"), 0))
          .norm();
  EXPECT_GT(thigh, 0.35);
  EXPECT_LT(thigh, 0.5);
  // Scale option: 2x the scale doubles every bone.
  const Recording big = ReadBvh(CmuClip("26_11"), {.scale = 2 * kCmuUnit});
  EXPECT_NEAR((big.position[3].col(5) - big.position[2].col(5)).norm(),
              2 * (rec.position[3].col(5) - rec.position[2].col(5)).norm(), 1e-12);
}

TEST(Bvh, ZUpOptionKeepsTheFileAxes) {
  const Recording y = ReadBvh(CmuClip("26_11"));
  const Recording z = ReadBvh(CmuClip("26_11"), {.up_axis = "Z"});
  // Y up maps (x, y, z)_file to (z, x, y).
  const Vec3 py = y.position[0].col(3), pz = z.position[0].col(3);
  EXPECT_NEAR(py.x(), pz.z(), 1e-12);
  EXPECT_NEAR(py.y(), pz.x(), 1e-12);
  EXPECT_NEAR(py.z(), pz.y(), 1e-12);
}

TEST(Bvh, ForwardKinematicsFollowsTheChannelOrderOfEachJoint) {
  // tiny.bvh: root channels X/Y/Z position then X, Y, Z rotation; Arm: Y, X, Z rotation;
  // Arm's End Site 2 units along its local Z. Read without unit or axis changes.
  const Recording rec =
      ReadBvh(test::MocapData("tiny.bvh"),
              {.scale = 1.0, .up_axis = "Z", .drop_first_frame = BvhOptions::DropFirst::kNo});
  ASSERT_EQ(rec.frames(), 3);
  EXPECT_EQ(rec.frame_rate, 2.0);
  EXPECT_EQ(rec.skeleton, "");
  const PointRef end = ResolvePoint(rec, "Arm/end", {});
  auto R = [](const Vec3& axis, double deg) {
    return Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, axis).toRotationMatrix();
  };
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  const double values[3][9] = {{0, 0, 0, 0, 0, 0, 0, 0, 0},
                               {1, 2, 3, 90, 0, 0, 0, 90, 90},
                               {-1, 0.5, 2, 10, 20, 30, 40, 50, 60}};
  for (int f = 0; f < 3; ++f) {
    const double* v = values[f];
    const Mat3 Rroot = R(X, v[3]) * R(Y, v[4]) * R(Z, v[5]);
    const Vec3 proot(v[0], v[1], v[2]);
    const Mat3 Rarm = Rroot * R(Y, v[6]) * R(X, v[7]) * R(Z, v[8]);
    const Vec3 parm = proot + Rroot * Vec3(1, 0, 0);
    EXPECT_LT((rec.position[0].col(f) - proot).norm(), 1e-12) << f;
    EXPECT_LT((rec.position[1].col(f) - parm).norm(), 1e-12) << f;
    EXPECT_LT((PointPosition(rec, end, f) - (parm + Rarm * Vec3(0, 0, 2))).norm(), 1e-12) << f;
    EXPECT_LT((SegmentOrientation(rec, 1, f).toRotationMatrix() - Rarm).norm(), 1e-12) << f;
  }
  // Frame 1 by hand: root at (1,2,3) turned 90 deg about X; Arm at (2,2,3);
  // Rarm = Rx(90) Rx(90) Rz(90) -> the End Site (0,0,2) maps to (0,0,-2): (2,2,1).
  EXPECT_LT((PointPosition(rec, end, 1) - Vec3(2, 2, 1)).norm(), 1e-12);
}

}  // namespace
}  // namespace wbmo::mocap
