#include "wbmo/retarget/demonstration.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap/test_paths.h"
#include "retarget/test_robot.h"
#include "wbmo/common/error.h"
#include "wbmo/retarget/manifest.h"

namespace wbmo::retarget {
namespace {

using ::testing::HasSubstr;

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("wbmo_retarget_test_" + name);
}

TEST(Demonstration, CsvRoundTripIsExact) {
  const Manifest m = LoadManifest(DefaultManifestPath());
  const Demonstration d = MakeDemonstration(m.at("s1"), test::IcubLikeTargets());
  const auto file = Temp("s1.csv");
  SaveDemonstration(file, d);
  const Demonstration e = LoadDemonstration(file);
  EXPECT_EQ(e.id, "s1");
  EXPECT_EQ(e.group, "bent");
  EXPECT_EQ(e.source, d.source);
  EXPECT_EQ(e.picking_hand, d.picking_hand);
  EXPECT_EQ(e.duration, d.duration);
  EXPECT_EQ(e.t0, d.t0);
  EXPECT_EQ(e.t1, d.t1);
  EXPECT_EQ(e.ratio, d.ratio);
  EXPECT_EQ(e.chains, d.chains);
  EXPECT_EQ(e.human_length, d.human_length);
  EXPECT_EQ(e.phase, d.phase);
  EXPECT_EQ(e.robot_position, d.robot_position);
  EXPECT_EQ(e.human_position, d.human_position);
  // What the ProMP stage reads: phase, trajectory columns, duration.
  const Table t = ReadCsv(file);
  EXPECT_EQ(t.columns[0], "phase");
  for (const char* c : {"waist_z", "com_x", "lhand_x", "lhand_z", "rhand_x", "rhand_z"})
    EXPECT_TRUE(t.HasColumn(c)) << c;
  EXPECT_EQ(t.MetaNumber("duration"), d.duration);
  std::filesystem::remove(file);
}

TEST(Demonstration, LoadRejectsBadFiles) {
  const auto file = Temp("bad.csv");
  const auto write = [&](const std::string& text) { std::ofstream(file) << text; };
  const std::string meta = "# id: x\n# duration: 2\n# window: 1:3\n# picking_hand: left\n";
  // Every column of the layout: phase, then 24 positions (robot and human, 4 points, x y z).
  std::string cols;
  for (const auto& c : DemonstrationColumns()) cols += (cols.empty() ? "" : ",") + c;
  cols += "\n";
  const auto row = [](double z) {
    std::string r = std::to_string(z);
    for (int i = 0; i < 24; ++i) r += ",1";
    return r + "\n";
  };
  write(meta + cols + row(0) + row(1));
  EXPECT_NO_THROW(LoadDemonstration(file));
  EXPECT_EQ(LoadDemonstration(file).Trajectory("human_rhand").cols(), 2);
  write("# id: x\n# window: 1:3\n# picking_hand: left\n" + cols + row(0) + row(1));
  EXPECT_THROW(LoadDemonstration(file), Error);  // no duration
  write(meta + "phase,waist_x,waist_y,waist_z\n0,1,1,1\n1,1,1,1\n");
  try {
    LoadDemonstration(file);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing column 'com_x'"));
  }
  write(meta + cols + row(0) + row(0.5));
  EXPECT_THROW(LoadDemonstration(file), Error);  // phase does not reach 1
  write(meta + cols + row(0) + row(0) + row(1));
  EXPECT_THROW(LoadDemonstration(file), Error);  // phase not increasing
  write("# id: x\n# duration: 2\n# window: 1:3\n# picking_hand: both\n" + cols + row(0) +
        row(1));
  EXPECT_THROW(LoadDemonstration(file), Error);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace wbmo::retarget
