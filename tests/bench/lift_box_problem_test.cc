// The lift-box roll-out as an optim::Problem (10 variables of Eq. 14, bounds, the four named
// margins) and the tiny campaign on the real task: outputs, Table II markers, Figs. 8-9 data.
#include "wbmo/bench/lift_box_problem.h"

#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/test_campaign.h"
#include "wbmo/bench/config.h"
#include "wbmo/bench/store.h"
#include "wbmo/common/error.h"
#include "wbmo/common/table.h"
#include "wbmo/optim/run.h"

namespace wbmo::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kConfig = fs::path(WBMO_SOURCE_DIR) / "configs/lift_box.yaml";

// The task is loaded once (retargeting and ProMP fits) and shared by the tests.
std::shared_ptr<const task::LiftBoxTask> Task() {
  static std::shared_ptr<const task::LiftBoxTask> task = task::LiftBoxTask::Load(kConfig);
  return task;
}

TEST(LiftBoxProblem, TenVariablesBoundsAndNamedMargins) {
  LiftBoxProblem p(Task(), "r_all");
  EXPECT_EQ(p.name(), "lift_box");
  ASSERT_EQ(p.dimension(), 10);
  EXPECT_EQ(p.variable_names().front(), "waist_z[0]");
  EXPECT_EQ(p.variable_names().back(), "com_x[4]");
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(p.lower()[i], 0.0);
    EXPECT_EQ(p.upper()[i], 1.0);
    EXPECT_EQ(p.lower()[5 + i], -0.5);
    EXPECT_EQ(p.upper()[5 + i], 0.5);
  }
  EXPECT_EQ(p.constraint_names(), Task()->margin_names());
  EXPECT_EQ(p.constraint_names().size(), 9u);
  EXPECT_THROW(LiftBoxProblem(Task(), "no_such_set"), Error);
}

TEST(LiftBoxProblem, EvaluateIsTheTasksRollOutAndDeterministic) {
  LiftBoxProblem p(Task(), "r_all");
  const Vec x0 = LiftBoxStartPoint(*Task(), "r_all");
  const optim::Evaluation a = p.Evaluate(x0);
  const task::Evaluation t = Task()->Evaluate("r_all", x0);
  EXPECT_EQ(a.f, t.cost);
  ASSERT_EQ(a.g.size(), static_cast<Eigen::Index>(Task()->margin_names().size()));
  ASSERT_EQ(a.g.size(), t.margins.size());
  for (Eigen::Index j = 0; j < a.g.size(); ++j) EXPECT_EQ(a.g[j], t.margins[j]) << j;
  EXPECT_EQ(optim::IsFeasible(a), t.feasible);
  EXPECT_GT(a.f, 0.0);
  // The same x again, after another x: bit-identical (work memory is reset per roll-out).
  Vec other = x0;
  other[5] = 0.3;
  (void)p.Evaluate(other);
  const optim::Evaluation b = p.Evaluate(x0);
  EXPECT_EQ(b.f, a.f);
  EXPECT_EQ(b.g, a.g);
}

TEST(LiftBoxSource, SetsStartPointsAndFingerprint) {
  CampaignSpec spec;
  auto loaded = LoadLiftBoxSource(kConfig, &spec);
  EXPECT_FALSE(spec.algorithms.empty());  // the campaign section, read with the experiment
  const auto& source = dynamic_cast<const LiftBoxSource&>(*loaded);
  EXPECT_EQ(source.SetNames(), Task()->SetNames());
  for (const auto& set : source.SetNames()) {
    const Vec x0 = source.StartPoint(set);
    ASSERT_EQ(x0.size(), 10);
    EXPECT_TRUE((x0.array() >= Task()->lower().array()).all()) << set;
    EXPECT_TRUE((x0.array() <= Task()->upper().array()).all()) << set;
  }
  const std::string fp = source.Fingerprint();
  EXPECT_THAT(fp, ::testing::HasSubstr("robot icub.xml"));
  EXPECT_THAT(fp, ::testing::HasSubstr("manifest "));
  EXPECT_THAT(fp, ::testing::HasSubstr("demo ../cmu/115/115_06.bvh"));
  EXPECT_THAT(fp, ::testing::Not(::testing::HasSubstr("optimization")));
  EXPECT_EQ(fp, source.Fingerprint());
  EXPECT_TRUE(source.Versions().contains("mujoco"));
}

TEST(LiftBoxSource, EveryShippedVariantLoadsAndDiffersFromTheBaseOnlyAsItSays) {
  // configs/ablation/ and configs/step/: each file loads (its overrides name keys of the base)
  // and carries a campaign section; an ablation with overrides has its own fingerprint.
  const task::LiftBoxConfig base =
      task::LoadLiftBoxConfig(fs::path(WBMO_SOURCE_DIR) / "configs/lift_box.yaml");
  int n = 0;
  for (const char* dir : {"configs/ablation", "configs/step"}) {
    for (const auto& e : fs::directory_iterator(fs::path(WBMO_SOURCE_DIR) / dir)) {
      if (e.path().extension() != ".yaml") continue;
      ++n;
      const task::LiftBoxConfig c = task::LoadLiftBoxConfig(e.path());
      EXPECT_FALSE(LoadCampaign(e.path()).spec.algorithms.empty()) << e.path();
      EXPECT_EQ(c.file, base.file) << e.path();  // the experiment of the base
      if (e.path().stem() == "today") {
        EXPECT_FALSE(c.directional_margins);
        EXPECT_FALSE(c.count_limit_torques);
        EXPECT_FALSE(c.scene.payload_in_com);
        EXPECT_GT(c.scene.fall.max_waist_tilt, 0.7);
        EXPECT_EQ(c.retargeting.hands_frame, retarget::HandsFrame::kFloor);
        EXPECT_FALSE(c.overrides.empty());
      }
    }
  }
  EXPECT_GE(n, 9);
  EXPECT_TRUE(base.directional_margins);
  EXPECT_TRUE(base.count_limit_torques);
  EXPECT_TRUE(base.scene.payload_in_com);
  EXPECT_EQ(base.scene.fall.max_waist_tilt, 0.0);
  EXPECT_EQ(base.retargeting.hands_frame, retarget::HandsFrame::kPelvis);
}

TEST(LiftBoxSource, ConfigsCarryAValidCampaignSection) {
  for (const char* name : {"lift_box.yaml", "quick.yaml"}) {
    const fs::path file = fs::path(WBMO_SOURCE_DIR) / "configs" / name;
    const LoadedCampaign c = LoadCampaign(file);
    std::vector<std::string> algs;
    for (const auto& a : c.spec.algorithms) algs.push_back(a.name);
    // The paper's three, then our Bayesian optimization (issue #15).
    EXPECT_EQ(algs, (std::vector<std::string>{"ags", "cobyla", "ccmaes", "bo"})) << name;
    if (std::string(name) == "lift_box.yaml") {  // the paper's budgets (Section IV-B)
      EXPECT_EQ(c.spec.Algorithm("ags").budget, 2000);
      EXPECT_EQ(c.spec.Algorithm("cobyla").budget, 500);
      EXPECT_EQ(c.spec.Algorithm("ccmaes").budget, 500);
      EXPECT_EQ(c.spec.Algorithm("ccmaes").runs, 30);
      EXPECT_DOUBLE_EQ(*c.spec.Algorithm("ccmaes").initial_step, 0.1);
      EXPECT_EQ(c.spec.convergence_set, "all");
      EXPECT_EQ(c.spec.Algorithm("bo").budget, 100);  // a fifth of COBYLA's
    } else {  // the quick campaign: small budgets (K = 60, 5 seeds)
      EXPECT_EQ(c.spec.Algorithm("ccmaes").budget, 60);
      EXPECT_EQ(c.spec.Algorithm("ccmaes").runs, 5);
    }
  }
}

TEST(LiftBoxCampaign, TinyCampaignOnTheRealTask) {
  testing::TempDir dir("lift_box");
  const LiftBoxSource source(Task());
  CampaignSpec spec = testing::TinySpec(5);
  CampaignOptions o;
  o.out = dir.path();
  o.jobs = 2;
  o.progress = -2;
  o.videos = false;
  // A feasible and an infeasible start when the task has them (paper: r_* feasible, s_* not).
  std::vector<std::string> sets;
  for (const auto& s : source.SetNames()) {
    const bool feasible = Task()->Evaluate(s, source.StartPoint(s)).feasible;
    if (sets.size() < 2 && (sets.empty() ? feasible : !feasible)) sets.push_back(s);
  }
  if (sets.size() < 2) sets = {"r_all", "s_all"};
  o.only_sets = sets;
  spec.trajectory_set = sets[0];  // Figs. 8-9 data from a set that is run (not in the hash)
  const CampaignOutcome out = RunCampaign(source, spec, o);
  EXPECT_EQ(out.units_total, 8);
  EXPECT_EQ(out.units_run, 8);

  const json results = ReadJsonFile(dir.path() / "results.json");
  ASSERT_EQ(results.at("units").size(), 8u);
  for (const auto& u : results.at("units")) {
    EXPECT_LE(u.at("evaluations").get<int>(), 5);
    EXPECT_EQ(u.at("best_weights").size(), 10u);
    EXPECT_EQ(u.at("best_margins").size(), Task()->margin_names().size());
    EXPECT_TRUE(u.at("versions").contains("mujoco"));
    if (!u.at("feasible_start").get<bool>() && u.at("algorithm") == "ccmaes") {
      EXPECT_EQ(u.at("status"), "infeasible_start");
    }
  }
  const std::string md = [&] {
    std::ifstream in(dir.path() / "table.md");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  for (const auto& s : sets) EXPECT_THAT(md, ::testing::HasSubstr("| " + s + " |"));

  // Figs. 8-9 data for the trajectory set; its best roll-out re-run reproduces F*.
  const Table t = ReadCsv(dir.path() / "trajectories.csv");
  EXPECT_TRUE(t.HasColumn("initial:waist_z"));
  EXPECT_TRUE(t.HasColumn("initial:com_x"));
  EXPECT_EQ(t.data.rows(), 201);
  if (results.at("units").at(0).at("feasible_end").get<bool>()) {
    EXPECT_TRUE(t.HasColumn("cobyla:1:waist_z"));
    EXPECT_TRUE(fs::exists(dir.path() / "torques.csv"));
    const json r = ReadJsonFile(dir.path() / "rollouts.json");
    EXPECT_EQ(r.at("best").at("cost"), r.at("best").at("recorded_F_star"));
    EXPECT_FALSE(r.contains("videos"));
  }
}

}  // namespace
}  // namespace wbmo::bench
