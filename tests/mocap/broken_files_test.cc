// Every broken file in tests/data/mocap gives one clear wbmo::Error naming the file, the
// line (or XML element) and what was expected; none crashes.
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/reader.h"
#include "wbmo/mocap/skeleton.h"

namespace wbmo::mocap {
namespace {

using ::testing::HasSubstr;

struct Broken {
  const char* file;
  std::vector<const char*> expect;  // substrings of the message
};

const Broken kBroken[] = {
    {"bvh_empty.bvh", {"empty file: expected HIERARCHY"}},
    {"bvh_truncated_hierarchy.bvh", {":9", "file ends inside the HIERARCHY", "truncated"}},
    {"bvh_no_motion.bvh", {":15", "no MOTION section"}},
    {"bvh_truncated_motion.bvh", {":19", "file ends after 1 of the 3 frames announced at line 17"}},
    {"bvh_extra_frames.bvh", {":22", "more frame lines than 'Frames: 3' (line 17)"}},
    {"bvh_wrong_value_count.bvh", {":20", "frame 2: expected 9 values (one per channel), got 8"}},
    {"bvh_nan.bvh", {":20", "frame 2: value 5 is not finite ('nan')"}},
    {"bvh_inf.bvh", {":21", "frame 3: value 2 is not finite ('inf')"}},
    {"bvh_not_a_number.bvh", {":20", "frame 2: value 8 is not a number ('9.0.1')"}},
    {"bvh_no_channels.bvh", {":6", "joint 'Arm' has no CHANNELS line"}},
    {"bvh_unknown_channel.bvh", {":9", "unknown channel 'Wrotation'"}},
    {"bvh_bad_frame_time.bvh", {":18", "Frame Time: expected a positive number of seconds"}},
    {"mvnx_empty.mvnx", {"mvnx_empty.mvnx", "empty file: expected an <mvnx> root element"}},
    {"mvnx_truncated.mvnx",
     {"<position>", "file ends inside <position> opened at line 42", "truncated"}},
    {"mvnx_no_normal_frames.mvnx",
     {":29: <frames>", "no frame of type \"normal\" (found identity x1, tpose x3)"}},
    {"mvnx_wrong_value_count.mvnx",
     {":42: <position>", "expected 6 values in frame index=1, got 5"}},
    {"mvnx_nan.mvnx", {":47: <position>", "value 3 in frame index=2 is not finite ('NaN')"}},
    {"mvnx_inf.mvnx", {":43: <centerOfMass>", "value 2 in frame index=1 is not finite ('inf')"}},
    {"mvnx_mismatched_tag.mvnx",
     {":42: </orientation>", "expected </position> (opened at line 42)"}},
    {"mvnx_not_mvnx.mvnx", {":4: <motion>", "not an MVNX file"}},
    {"mvnx_no_frame_rate.mvnx", {":7: <subject>", "missing attribute 'frameRate'"}},
    {"mvnx_bad_version.mvnx", {":4: <mvnx>", "unsupported MVNX version \"7\""}},
    {"mvnx_bad_quaternion.mvnx",
     {"segment 'Child', frame 0: orientation is not a unit quaternion (norm 0)"}},
    {"mvnx_missing_position.mvnx", {":40: <frame>", "frame index=1 has no <position>"}},
    {"mvnx_com_in_some_frames.mvnx",
     {":45: <frame>", "frame index=2: <centerOfMass> must be in every normal frame or in none"}},
    {"mvnx_bad_attribute.mvnx",
     {":7: <subject>", "attribute 'frameRate': expected a quoted value"}},
    {"mvnx_latin1_declared_utf8.mvnx",
     {":2", "not valid UTF-8 (bytes 0xE9", "must declare it", "encoding=\"ISO-8859-1\""}},
    {"mvnx_entity_declarations.mvnx", {":4: <!DOCTYPE>", "entity declarations are not supported"}},
};

TEST(BrokenFiles, EachGivesOneClearError) {
  for (const Broken& b : kBroken) {
    SCOPED_TRACE(b.file);
    const auto path = test::MocapData(b.file);
    ASSERT_TRUE(std::filesystem::exists(path));
    try {
      ReadRecording(path);
      ADD_FAILURE() << "no error for " << b.file;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(b.file));
      for (const char* s : b.expect) EXPECT_THAT(e.what(), HasSubstr(s));
    }
  }
}

TEST(BrokenFiles, EveryFileInTheFolderIsTested) {
  std::size_t broken = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::MocapData(""))) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bvh_", 0) != 0 && name.rfind("mvnx_", 0) != 0) continue;
    ++broken;
    bool listed = false;
    for (const Broken& b : kBroken) listed = listed || name == b.file;
    EXPECT_TRUE(listed) << name << " is not in kBroken";
  }
  EXPECT_EQ(broken, std::size(kBroken));
}

TEST(BrokenFiles, UnknownExtension) {
  try {
    ReadRecording(test::MocapData("roles_unknown_role.yaml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown recording format '.yaml'"));
  }
}

TEST(BrokenFiles, RoleFiles) {
  const Recording rec = ReadRecording(test::CmuClip("26_11"));
  const struct {
    const char* file;
    const char* expect;
  } kRoles[] = {
      {"roles_unknown_segment.yaml", ":4: roles.left_hand: no segment 'LeftHnd' in 26_11.bvh"},
      {"roles_unknown_point.yaml",
       ":3: roles.head: segment 'Head' has no point 'top' (points: end)"},
      {"roles_unknown_role.yaml", ":3: roles.left_tail: unknown skeleton role"},
      {"roles_missing_role.yaml", "required skeleton role 'neck' is not set"},
      {"roles_unknown_key.yaml", "extra"},
      {"roles_bad_skeleton.yaml", "no default skeleton roles for skeleton 'vicon'"},
  };
  for (const auto& r : kRoles) {
    SCOPED_TRACE(r.file);
    try {
      LoadRoles(rec, test::MocapData(r.file));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(r.file));
      EXPECT_THAT(e.what(), HasSubstr(r.expect));
    }
  }
  // An unknown skeleton has no default roles.
  const Recording tiny = ReadRecording(test::MocapData("tiny.bvh"));
  try {
    DefaultRoles(tiny);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiny.bvh"));
    EXPECT_THAT(e.what(), HasSubstr("unknown skeleton (segments: Base, Arm)"));
  }
}

}  // namespace
}  // namespace wbmo::mocap
