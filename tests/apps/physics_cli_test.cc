// `wbmo physics profile|compare` as a user runs them: the per-stage table with sane counts,
// a comparison of the reference physics with itself (no deviation, PASS), bad input.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace {

using ::testing::HasSubstr;
using wbmo::test::CliRun;
using wbmo::test::RunWbmo;
using wbmo::test::Src;

TEST(PhysicsCli, ProfileTableHasTheStagesAndSaneCounts) {
  const CliRun r = RunWbmo("physics profile --config " + Src("configs/lift_box.yaml") +
                           " --set all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* stage : {"position", "velocity", "actuation", "acceleration", "constraint",
                            "pos_kinematics", "pos_collision", "pos_make", "pos_project"})
    EXPECT_THAT(r.out, HasSubstr(stage)) << r.out;
  EXPECT_THAT(r.out, HasSubstr("contacts per step"));
  EXPECT_THAT(r.out, HasSubstr("solver iterations"));

  const CliRun j = RunWbmo("physics profile --config " + Src("configs/lift_box.yaml") +
                           " --set all --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json p = nlohmann::json::parse(j.out);
  // settle 0.3 s + 5 s at 1 ms (the set 'all' stands to the end).
  EXPECT_EQ(p["steps"].get<long>(), 5300);
  EXPECT_EQ(p["outcome"], "completed");
  bool constraint = false;
  for (const auto& s : p["stages"]) {
    EXPECT_GT(s["calls"].get<int>(), 0);
    EXPECT_GE(s["ms"].get<double>(), 0.0);
    if (s["stage"] == "constraint") {
      constraint = true;
      EXPECT_NEAR(s["calls"].get<int>(), 5300, 2);
    }
  }
  EXPECT_TRUE(constraint);
  // Two soles on the floor: contacts and rows, a converging solver.
  EXPECT_GE(p["ncon"]["mean"].get<double>(), 2.0);
  EXPECT_LE(p["ncon"]["max"].get<int>(), 100);
  EXPECT_GE(p["nefc"]["mean"].get<double>(), p["ncon"]["mean"].get<double>());
  EXPECT_GE(p["solver_iter"]["mean"].get<double>(), 1.0);
  EXPECT_EQ(p["solver_iter"]["at_limit"].get<int>(), 0);
}

TEST(PhysicsCli, TheReferenceComparedWithItselfHasNoDeviation) {
  const CliRun r = RunWbmo("physics compare --config " + Src("configs/reference_physics.yaml") +
                           " --reference " + Src("configs/reference_physics.yaml") +
                           " --random 2 --seed 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(r.out);
  ASSERT_EQ(c["cases"].size(), 12u + 2u);  // the initial sets and the random vectors
  EXPECT_EQ(c["cases"][12]["case"], "all#0");
  EXPECT_EQ(c["max_deviation_mm"].get<double>(), 0.0);
  EXPECT_EQ(c["max_cost_pct"].get<double>(), 0.0);
  EXPECT_EQ(c["verdict_changes"].get<int>(), 0);
  EXPECT_TRUE(c["passes"].get<bool>());
  EXPECT_GT(c["wall_ratio"].get<double>(), 0.0);
}

TEST(PhysicsCli, BadInputIsOneClearError) {
  const CliRun r = RunWbmo("physics compare --config " + Src("configs/lift_box.yaml") +
                           " --random-set nosuch --random 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("unknown initial set 'nosuch'"));
  const CliRun negative = RunWbmo("physics compare --random -1");
  EXPECT_EQ(negative.exit_code, 1);
  EXPECT_THAT(negative.err, HasSubstr("--random: expected an integer in [0, 100000]"));
  const CliRun bad_set = RunWbmo("physics profile --config " + Src("configs/lift_box.yaml") +
                                     " --set nosuch");
  EXPECT_EQ(bad_set.exit_code, 1);
  EXPECT_THAT(bad_set.err, HasSubstr("unknown initial set 'nosuch'"));
}

}  // namespace
