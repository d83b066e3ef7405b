// `wbmo mocap info|lifts|convert` and `wbmo retarget` as a user runs them: JSON keys,
// outputs written, plots made, errors on stderr with exit code 1.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using wbmo::test::CliRun;
using wbmo::test::ReadFile;
using wbmo::test::Src;

fs::path Scratch() {
  static const fs::path dir = wbmo::test::ScratchDir("mocap_cli");
  return dir;
}

CliRun Wbmo(const std::string& args) { return wbmo::test::RunWbmo(args); }

TEST(MocapCli, InfoJsonHasTheDocumentedKeys) {
  const CliRun r = Wbmo("mocap info " + Src("data/cmu/26_11.bvh") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"format", "version", "frame_rate", "frames", "duration", "segments", "has_com"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["frames"], 137);
  EXPECT_EQ(j["segments"], 31);
  EXPECT_EQ(j["has_com"], false);
  EXPECT_NEAR(j["frame_rate"].get<double>(), 30.0, 1e-3);
  const CliRun keep =
      Wbmo("mocap info " + Src("data/cmu/26_11.bvh") + " --keep-first-frame --json");
  EXPECT_EQ(nlohmann::json::parse(keep.out)["frames"], 138);
}

TEST(MocapCli, LiftsListsAcceptedAndRejectedWindows) {
  const CliRun r = Wbmo("mocap lifts " + Src("data/cmu/13_29.bvh") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["lifts"].size(), 5u);
  int accepted = 0;
  for (const auto& w : j["lifts"]) accepted += w["accepted"].get<bool>();
  EXPECT_EQ(accepted, 4);
  const CliRun text = Wbmo("mocap lifts " + Src("data/cmu/74_08.bvh"));
  EXPECT_THAT(text.out, HasSubstr("rejected: does not start standing"));
  // A subject 115 clip (CRLF line endings) holds exactly one lift.
  const CliRun one = Wbmo("mocap lifts " + Src("data/cmu/115/115_06.bvh") + " --json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto k = nlohmann::json::parse(one.out);
  ASSERT_EQ(k["lifts"].size(), 1u);
  EXPECT_TRUE(k["lifts"][0]["accepted"].get<bool>());
}

TEST(MocapCli, ConvertWritesMvnxThatReadsBack) {
  const fs::path out = Scratch() / "26_11.mvnx";
  const CliRun r = Wbmo("mocap convert " + Src("data/cmu/26_11.bvh") + " '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CliRun info = Wbmo("mocap info '" + out.string() + "' --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["format"], "mvnx");
  EXPECT_EQ(j["version"], "4");
  EXPECT_EQ(j["frames"], 137);
  EXPECT_EQ(j["skeleton"], "cmu31");
}

TEST(MocapCli, BrokenFileIsOneErrorLineAndExitCode1) {
  const CliRun r = Wbmo("mocap info " + Src("tests/data/mocap/bvh_no_channels.bvh"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("wbmo: error: "));
  EXPECT_THAT(r.err, HasSubstr("bvh_no_channels.bvh:6: joint 'Arm' has no CHANNELS line"));
  EXPECT_TRUE(r.out.empty());
}

TEST(RetargetCli, OneFileWithPlot) {
  const fs::path csv = Scratch() / "s1.csv", png = Scratch() / "s1.png";
  const CliRun r = Wbmo("retarget " + Src("data/cmu/26_11.bvh") + " --robot " + Src("models/icub") +
                        " --out '" + csv.string() + "' --plot '" + png.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["demonstrations"].size(), 1u);
  const auto& d = j["demonstrations"][0];
  EXPECT_EQ(d["picking_hand"], "left");
  for (const char* k : {"leg", "arm", "trunk", "waist", "com", "hands"})
    EXPECT_TRUE(d["ratios"].contains(k)) << k;
  EXPECT_EQ(d["chains"]["hands"], "arm+trunk");
  EXPECT_TRUE(fs::exists(csv));
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 10000u);
  EXPECT_THAT(ReadFile(csv), HasSubstr("# picking_hand: left"));
}

TEST(RetargetCli, ManifestProducesEveryDemonstration) {
  // The shipped set: Table I, r1-r4 and s1-s5 from CMU subject 115, timed at the files' 60 fps
  // (Frame Time 0.0166667 s).
  const fs::path dir = Scratch() / "demos";
  const CliRun r = Wbmo("retarget --manifest " + Src("data/demos/manifest.yaml") + " --robot " +
                        Src("models/icub") + " --out-dir '" + dir.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["demonstrations"].size(), 9u);
  for (const char* id : {"r1", "r2", "r3", "r4", "s1", "s2", "s3", "s4", "s5"}) {
    SCOPED_TRACE(id);
    const fs::path csv = dir / (std::string(id) + ".csv");
    ASSERT_TRUE(fs::exists(csv));
    EXPECT_THAT(ReadFile(csv), HasSubstr("115/115_0"));
    EXPECT_THAT(ReadFile(csv), HasSubstr("# frame_rate: 59.9998"));
  }
  // The earlier set still works from its own manifest.
  const CliRun old =
      Wbmo("retarget --manifest " + Src("data/demos/cmu_mixed.yaml") + " --robot " +
           Src("models/icub") + " --out-dir '" + (Scratch() / "old").string() + "' --json");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(nlohmann::json::parse(old.out)["demonstrations"].size(), 5u);
}

TEST(RetargetCli, RejectedAndEmptyWindowsAreErrors) {
  CliRun r = Wbmo("retarget " + Src("data/cmu/74_07.bvh") + " --robot " + Src("models/icub"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("does not start standing"));
  r = Wbmo("retarget " + Src("data/cmu/13_29.bvh") + " --robot " + Src("models/icub") +
           " --window 5:5.01");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("empty window"));
  r = Wbmo("retarget " + Src("data/cmu/13_29.bvh") + " --robot " + Src("models/icub") +
           " --window auto@33");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("a foot moved"));
  r = Wbmo("retarget " + Src("data/cmu/13_29.bvh") + " --robot " + Src("models/icub") +
           " --window auto@33 --max-foot-motion 0.07 --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
