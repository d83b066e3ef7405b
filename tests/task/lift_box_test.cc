// The lift-box evaluation end to end (roll-out in MuJoCo with the controller in the loop) on a
// synthetic, reachable set; perturbations that must fail; payload; determinism; threads; and
// the real initial sets' API (their verdict is reported by `wbmo rollout`, not asserted).
#include <filesystem>
#include <functional>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"
#include "task/synthetic_task.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::task {
namespace {

using ::testing::HasSubstr;

using fixtures::kConfig;
using fixtures::Synthetic;
using fixtures::SyntheticTask;

TEST(LiftBoxTask, ExposesWhatAnOptimizerNeeds) {
  const auto& t = *Synthetic();
  ASSERT_EQ(t.dimension(), 10);
  EXPECT_EQ(t.lower().head(5), Vec::Zero(5));
  EXPECT_EQ(t.upper().head(5), Vec::Ones(5));
  EXPECT_EQ(t.lower().tail(5), Vec::Constant(5, -0.5));
  EXPECT_EQ(t.upper().tail(5), Vec::Constant(5, 0.5));
  EXPECT_EQ(t.variable_names().front(), "waist_z[0]");
  EXPECT_EQ(t.variable_names().back(), "com_x[4]");
  EXPECT_EQ(t.margin_names(), (std::vector<std::string>{"front", "back", "left", "right", "height",
                                                        "contact", "grasp", "return", "qp"}));
  const Vec x0 = t.StartPoint("synthetic");
  EXPECT_DOUBLE_EQ(x0[2], 0.46);
  EXPECT_DOUBLE_EQ(x0[5], -0.028);
  // x replaces the waist and CoM weights only.
  const Vec w = t.FullWeights(t.Set("synthetic"), Vec::Constant(10, 0.3));
  EXPECT_EQ(w.head(10), Vec::Constant(10, 0.3));
  EXPECT_EQ(w.tail(10), t.Set("synthetic").promp.weights().tail(10));
  EXPECT_THROW(t.Set("nope"), Error);
  EXPECT_THROW(t.FullWeights(t.Set("synthetic"), Vec::Zero(3)), Error);
}

TEST(LiftBoxTask, ReachableSyntheticLiftCompletesTheTask) {
  LiftBoxWorker worker(Synthetic());
  const Evaluation e = worker.Evaluate("synthetic", Synthetic()->StartPoint("synthetic"));
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_EQ(e.outcome, sim::Outcome::kCompleted);
  EXPECT_EQ(e.steps, e.planned_steps);
  EXPECT_GE(e.grasp_step, 0);  // grasp reached, payload attached
  EXPECT_EQ(worker.log().payload[e.steps - 1], 1);
  EXPECT_LT(e.margin("grasp"), 0.0);
  EXPECT_LT(e.margin("return"), 0.0);                          // hands back above 0.40
  for (const char* side : {"front", "back", "left", "right"})  // CoM inside the polygon
    EXPECT_LT(e.margin(side), 0.0) << side;
  EXPECT_LT(e.margin("height"), 0.0);
  EXPECT_LT(e.margin("contact"), 0.0);
  EXPECT_EQ(e.margin("qp"), -1.0);
  EXPECT_GT(e.cost, 0.0);
  EXPECT_EQ(e.reason, "");
}

TEST(LiftBoxTask, WaistFarTooLowIsAFall) {
  Vec x = Synthetic()->StartPoint("synthetic");
  x.segment(1, 3) << 0.25, 0.20, 0.25;  // 20 cm waist height at the bottom
  LiftBoxWorker worker(Synthetic());
  const Evaluation e = worker.Evaluate("synthetic", x);
  EXPECT_FALSE(e.feasible);
  // The fall is charged to the standing margin of its cause (height, or the side it fell to).
  double worst = -1.0;
  for (const char* m : {"front", "back", "left", "right", "height", "contact"})
    worst = std::max(worst, e.margin(m));
  EXPECT_GT(worst, 0.0) << e.reason;
  EXPECT_EQ(e.outcome, sim::Outcome::kFell);
  EXPECT_THAT(e.reason, HasSubstr("fell at t ="));
  EXPECT_LT(e.steps, e.planned_steps);
}

TEST(LiftBoxTask, CoMFarForwardIsAFall) {
  Vec x = Synthetic()->StartPoint("synthetic");
  x.segment(5, 5) << -0.028, 0.1, 0.2, 0.3, 0.3;  // CoM 30 cm in front of the feet
  LiftBoxWorker worker(Synthetic());
  const Evaluation e = worker.Evaluate("synthetic", x);
  EXPECT_FALSE(e.feasible);
  EXPECT_GT(e.margin("front"), 0.0);  // a fall forwards is charged to the front margin
  EXPECT_LT(e.margin("back"), 0.0);
  EXPECT_EQ(e.outcome, sim::Outcome::kFell);
  EXPECT_THAT(e.reason, HasSubstr("fell at t ="));
  // A fall is padded: it costs more than the complete roll-out.
  const Evaluation ok = worker.Evaluate("synthetic", Synthetic()->StartPoint("synthetic"));
  EXPECT_GT(e.cost, ok.cost);
}

// Mean |tau| of a joint group after the grasp.
double MeanTorqueAfterGrasp(const LiftBoxTask& t, const LiftBoxLog& log,
                            const std::string& group) {
  double sum = 0.0;
  int n = 0;
  for (int j : t.model().GroupJoints(group)) {
    for (int k = log.grasp_step; k < log.rollout.steps; ++k, ++n)
      sum += std::abs(log.rollout.tau(k, j));
  }
  return sum / n;
}

TEST(LiftBoxTask, PayloadRaisesShoulderAndHipTorquesAfterTheGrasp) {
  const auto without = SyntheticTask(false);
  LiftBoxWorker with_box(Synthetic()), no_box(without);
  const Vec x = Synthetic()->StartPoint("synthetic");
  const Evaluation a = with_box.Evaluate("synthetic", x);
  const Evaluation b = no_box.Evaluate("synthetic", x);
  ASSERT_GE(a.grasp_step, 0);
  ASSERT_EQ(a.grasp_step, b.grasp_step);  // the same motion up to the grasp
  EXPECT_EQ(no_box.log().payload[b.steps - 1], 0);
  for (const char* group : {"shoulders", "hips"}) {
    EXPECT_GT(MeanTorqueAfterGrasp(*Synthetic(), with_box.log(), group),
              1.05 * MeanTorqueAfterGrasp(*without, no_box.log(), group))
        << group;
  }
  EXPECT_GT(a.cost, b.cost);
}

TEST(LiftBoxTask, AfterTheGraspTheTasksCoMIncludesTheBox) {
  // The box in the balance: from the grasp on, the CoM that the task tracks and the support
  // margins judge is the mass-weighted sum of the robot's CoM and the box at the hands.
  const auto& t = *Synthetic();
  LiftBoxWorker worker(Synthetic());
  const Evaluation e = worker.Evaluate("synthetic", t.StartPoint("synthetic"));
  ASSERT_GE(e.grasp_step, 0);
  const LiftBoxLog& log = worker.log();
  robot::RobotData d(t.model());
  const double M = t.model().Mass(), m = t.config().scene.payload_mass;
  ASSERT_GT(m, 0.0);
  for (int k : {e.grasp_step / 2, e.grasp_step + 1, e.steps - 1}) {
    const Eigen::VectorXd q = log.rollout.qpos.row(k).transpose();
    robot::ForwardKinematics(t.model(), &d, q);
    const Vec3 robot_com = robot::CenterOfMass(t.model(), d);
    const Vec3 got = log.com.row(k).transpose();
    if (k < e.grasp_step) {
      EXPECT_LT((got - robot_com).norm(), 1e-12) << k;
      continue;
    }
    const Vec3 hands = 0.5 * (log.p_lhand.row(k) + log.p_rhand.row(k)).transpose();
    const Vec3 expected = (M * robot_com + m * hands) / (M + m);
    EXPECT_LT((got - expected).norm(), 1e-12) << k;
    EXPECT_GT((got - robot_com).norm(), 1e-3) << k;  // the box moves it by millimetres
  }
}

TEST(LiftBoxTask, SameWeightsGiveBitIdenticalResults) {
  LiftBoxWorker worker(Synthetic());
  const Vec x = Synthetic()->StartPoint("synthetic");
  const Evaluation a = worker.Evaluate("synthetic", x);
  Vec other = x;
  other[7] += 0.01;
  worker.Evaluate("synthetic", other);  // something else in between
  const Evaluation b = worker.Evaluate("synthetic", x);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_TRUE((a.margins.array() == b.margins.array()).all());
  EXPECT_EQ(a.steps, b.steps);
}

TEST(LiftBoxTask, TwoThreadsGiveTheSameResultsAsOne) {
  const auto& t = Synthetic();
  Vec x1 = t->StartPoint("synthetic");
  Vec x2 = x1;
  x2.segment(1, 3).array() -= 0.03;  // a deeper squat
  const Evaluation s1 = t->Evaluate("synthetic", x1);
  const Evaluation s2 = t->Evaluate("synthetic", x2);
  Evaluation p1, p2;
  std::thread a([&] { p1 = t->Evaluate("synthetic", x1); });
  std::thread b([&] { p2 = t->Evaluate("synthetic", x2); });
  a.join();
  b.join();
  EXPECT_EQ(p1.cost, s1.cost);
  EXPECT_EQ(p2.cost, s2.cost);
  EXPECT_TRUE((p1.margins.array() == s1.margins.array()).all());
  EXPECT_TRUE((p2.margins.array() == s2.margins.array()).all());
  EXPECT_NE(s1.cost, s2.cost);
}

TEST(LiftBoxTask, LoadsTheRealInitialSetsOfTableI) {
  const auto t = LiftBoxTask::Load(kConfig);
  const auto names = t->SetNames();
  ASSERT_FALSE(names.empty());
  // Table I order: single straight-back demos, r_all, single bent-back demos, s_all, all.
  EXPECT_EQ(names.back(), "all");
  const auto r_all = std::find(names.begin(), names.end(), "r_all");
  const auto s_all = std::find(names.begin(), names.end(), "s_all");
  ASSERT_NE(r_all, names.end());
  ASSERT_NE(s_all, names.end());
  EXPECT_LT(r_all, s_all);
  for (auto it = names.begin(); it != r_all; ++it) EXPECT_EQ(it->front(), 'r') << *it;
  for (auto it = r_all + 1; it != s_all; ++it) EXPECT_EQ(it->front(), 's') << *it;
  // A single-demonstration set is the ridge fit of that demonstration.
  const InitialSet& one = t->Set(names.front());
  EXPECT_EQ(one.demos.size(), 1u);
  EXPECT_EQ(t->Set("all").demos.size(), names.size() - 3);
  EXPECT_EQ(t->StartPoint("all").size(), 10);
}

// The error of building the task from the shipped config after `edit`.
std::string TaskErrorOf(const std::function<void(LiftBoxConfig*)>& edit) {
  LiftBoxConfig config = LoadLiftBoxConfig(kConfig);
  edit(&config);
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::Load(config.robot));
  return ErrorOf([&] { LiftBoxTask(config, model, {}); });
}

TEST(LiftBoxTask, ThePayloadBodyMustBeAMocapBodyOfTheModel) {
  const std::string err = TaskErrorOf([](LiftBoxConfig* c) { c->scene.payload_body = "chest"; });
  EXPECT_THAT(err, HasSubstr("payload.body"));
  EXPECT_THAT(err, HasSubstr("must be a mocap body"));
}

TEST(LiftBoxTask, ModelTimestepMustMatchTheConfig) {
  const std::string err = TaskErrorOf([](LiftBoxConfig* c) { c->physics_dt = 0.002; });
  EXPECT_THAT(err, HasSubstr("rollout.physics_dt"));
}

}  // namespace
}  // namespace wbmo::task
