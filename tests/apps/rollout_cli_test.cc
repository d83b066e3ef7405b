// `wbmo rollout` as a user runs it: the JSON contract, the verdict table of every initial
// set, weights files, log and plot, and errors on stderr with exit code 1.
#include <sys/wait.h>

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

using ::testing::HasSubstr;

using wbmo::test::CliRun;
using wbmo::test::ReadFile;

std::string Temp(const std::string& name) {
  static const wbmo::test::fs::path dir = wbmo::test::ScratchDir("rollout_cli");
  return (dir / name).string();
}

// Runs `wbmo rollout --config configs/lift_box.yaml <args>`, capturing stdout and stderr.
CliRun Rollout(const std::string& args) {
  return wbmo::test::RunWbmo("rollout --config " + wbmo::test::Src("configs/lift_box.yaml") + " " +
                             args);
}

TEST(RolloutCli, JsonHasTheDocumentedKeys) {
  const CliRun r = Rollout("--set all --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"set", "cost", "feasible", "margins", "reason", "steps", "sim_seconds", "wall_seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["set"], "all");
  for (const char* m :
       {"front", "back", "left", "right", "height", "contact", "grasp", "return", "qp"})
    EXPECT_TRUE(j["margins"].contains(m)) << m;
  EXPECT_TRUE(j.contains("max_limit_torque"));
  EXPECT_GT(j["cost"].get<double>(), 0.0);
  EXPECT_GT(j["steps"].get<int>(), 0);
  // Feasible iff every margin <= 0, and an infeasible result says why.
  bool all_ok = true;
  for (const auto& [name, g] : j["margins"].items()) all_ok = all_ok && g.get<double>() <= 0.0;
  EXPECT_EQ(j["feasible"].get<bool>(), all_ok);
  EXPECT_EQ(j["reason"].get<std::string>().empty(), all_ok);
}

TEST(RolloutCli, AllSetsPrintsAVerdictPerInitialSet) {
  const CliRun r = Rollout("--set all-sets --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["sets"].is_array());
  std::vector<std::string> names;
  for (const auto& s : j["sets"]) {
    names.push_back(s["set"]);
    if (!s["feasible"].get<bool>()) {
      EXPECT_FALSE(s["reason"].get<std::string>().empty());
    }
  }
  for (const char* n : {"r_all", "s_all", "all"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const CliRun text = Rollout("--set all-sets");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("verdict"));
  EXPECT_THAT(text.out, HasSubstr("r_all"));
}

TEST(RolloutCli, WeightsFileGivesTheSameResultAsTheSetsOwnWeights) {
  const CliRun base = Rollout("--set s_all --json");
  ASSERT_EQ(base.exit_code, 0) << base.err;
  const nlohmann::json b = nlohmann::json::parse(base.out);
  ASSERT_EQ(b["weights"].size(), 10u);
  const std::string file = Temp("weights.json");
  std::ofstream(file) << b["weights"].dump();
  const CliRun again = Rollout("--set s_all --json --weights '" + file + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json a = nlohmann::json::parse(again.out);
  EXPECT_EQ(a["cost"].get<double>(), b["cost"].get<double>());
  EXPECT_EQ(a["margins"], b["margins"]);

  const std::string bad = Temp("bad.json");
  std::ofstream(bad) << "[0.5, 0.5]";
  const CliRun r = Rollout("--set s_all --weights '" + bad + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("expected an array of 10 numbers"));
  EXPECT_THAT(r.err, HasSubstr(bad));
}

// Issue #12: unknown keys in a weights file were ignored, weights outside the bounds were
// evaluated without a word.
TEST(RolloutCli, WeightsFileRejectsUnknownKeysAndFlagsWeightsOutsideTheBounds) {
  const CliRun base = Rollout("--set r1 --json");
  ASSERT_EQ(base.exit_code, 0) << base.err;
  const nlohmann::json weights = nlohmann::json::parse(base.out)["weights"];
  EXPECT_EQ(nlohmann::json::parse(base.out)["weights_outside_bounds"], nlohmann::json::array());
  for (const char* key : {"colour", "waist_z[5]"}) {
    nlohmann::json w = weights;
    w[key] = 0.5;
    const std::string file = Temp(std::string("unknown_") + key + ".json");
    std::ofstream(file) << w.dump();
    const CliRun r = Rollout("--set r1 --weights '" + file + "'");
    EXPECT_EQ(r.exit_code, 1) << key;
    EXPECT_THAT(r.err, HasSubstr(file + ": " + key + ": unknown key (the variables are waist_z[0]"));
  }
  nlohmann::json w = weights;
  w["waist_z[0]"] = 1.5;  // bounds [0, 1]
  const std::string file = Temp("outside.json");
  std::ofstream(file) << w.dump();
  const CliRun r = Rollout("--set r1 --json --weights '" + file + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wbmo: warning: " + file +
                               ": waist_z[0]: 1.5 is outside its bounds [0, 1] (evaluated as "
                               "given)"));
  EXPECT_EQ(nlohmann::json::parse(r.out)["weights_outside_bounds"],
            nlohmann::json::array({"waist_z[0]"}));
}

TEST(RolloutCli, LogHasReferencesAndTorques) {
  const std::string log = Temp("s_all.csv");
  const CliRun r = Rollout("--set s_all --log '" + log + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = ReadFile(log);
  for (const char* col : {"ref:Waist.z", "Waist.z", "ref:CoM.x", "ref:LeftHand.x",
                          "tau:l_hip_pitch", "tau:torso_pitch", "payload", "com_outside"})
    EXPECT_THAT(text, HasSubstr(col));
  EXPECT_THAT(text, HasSubstr("# set: s_all"));
  EXPECT_THAT(text, HasSubstr("# margin_grasp:"));
}

TEST(RolloutCli, PlotIsWritten) {
  const std::string png = Temp("plot.png");
  const CliRun r = Rollout("--set all --plot '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

TEST(RolloutCli, ErrorsGoToStderrWithExitCodeOne) {
  const CliRun r = Rollout("--set nope");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("wbmo: error: unknown initial set 'nope'"));
  EXPECT_THAT(r.err, HasSubstr("r_all"));  // the known sets are listed
  const CliRun r2 = Rollout("--set all-sets --plot x.png");
  EXPECT_EQ(r2.exit_code, 1);
  EXPECT_THAT(r2.err, HasSubstr("all-sets takes no"));
}

}  // namespace
