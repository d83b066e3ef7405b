// Physics settings over the model file's (sim/physics.h): only the given fields change, the
// names map to MuJoCo's enums, and RobotModel::Load applies an edit before its checks.
#include "wbmo/sim/physics.h"

#include <cstring>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/robot/robot_model.h"

namespace wbmo::sim {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kRobot = std::filesystem::path(WBMO_SOURCE_DIR) / "models/icub";

TEST(Physics, NoOptionsLeaveTheModelAsLoaded) {
  const PhysicsOptions none;
  EXPECT_TRUE(none.empty());
  const robot::RobotModel plain = robot::RobotModel::Load(kRobot);
  const robot::RobotModel edited = robot::RobotModel::Load(
      kRobot, [&none](mjModel* m) { ApplyPhysics(none, m); });
  EXPECT_EQ(std::memcmp(&plain.mj()->opt, &edited.mj()->opt, sizeof(mjOption)), 0);
  // The model file's settings (icub.xml: MuJoCo's defaults but the Euler integrator).
  EXPECT_EQ(DescribePhysics(plain.mj()),
            "solver Newton, iterations 100, tolerance 1e-08, noslip_iterations 0, cone "
            "pyramidal, jacobian auto, warmstart on, integrator Euler, timestep 0.001 s");
}

TEST(Physics, OnlyTheGivenFieldsChange) {
  PhysicsOptions o;
  o.solver = mjSOL_CG;
  o.iterations = 12;
  o.warmstart = false;
  const robot::RobotModel plain = robot::RobotModel::Load(kRobot);
  const robot::RobotModel edited =
      robot::RobotModel::Load(kRobot, [&o](mjModel* m) { ApplyPhysics(o, m); });
  const mjOption& a = plain.mj()->opt;
  const mjOption& b = edited.mj()->opt;
  EXPECT_EQ(b.solver, mjSOL_CG);
  EXPECT_EQ(b.iterations, 12);
  EXPECT_TRUE(b.disableflags & mjDSBL_WARMSTART);
  EXPECT_EQ(b.tolerance, a.tolerance);
  EXPECT_EQ(b.cone, a.cone);
  EXPECT_EQ(b.jacobian, a.jacobian);
  EXPECT_EQ(b.integrator, a.integrator);
  EXPECT_EQ(b.timestep, a.timestep);
  EXPECT_EQ(b.disableflags & ~mjDSBL_WARMSTART, a.disableflags);
  o = PhysicsOptions();
  o.warmstart = true;
  mjModel* m = mj_copyModel(nullptr, edited.mj());
  ApplyPhysics(o, m);
  EXPECT_FALSE(m->opt.disableflags & mjDSBL_WARMSTART);
  mj_deleteModel(m);
}

TEST(Physics, NamesMapToMujocosEnums) {
  EXPECT_EQ(SolverByName("PGS"), mjSOL_PGS);
  EXPECT_EQ(SolverByName("CG"), mjSOL_CG);
  EXPECT_EQ(SolverByName("Newton"), mjSOL_NEWTON);
  EXPECT_FALSE(SolverByName("newton").has_value());
  EXPECT_EQ(ConeByName("elliptic"), mjCONE_ELLIPTIC);
  EXPECT_EQ(JacobianByName("sparse"), mjJAC_SPARSE);
  EXPECT_EQ(IntegratorByName("implicit"), mjINT_IMPLICIT);
  EXPECT_FALSE(IntegratorByName("RK4").has_value());
  EXPECT_THAT(SolverNames(), HasSubstr("Newton"));
}

TEST(Physics, StageTimersAreInstalledForTheirLifetime) {
  const mjfTime before = mjcb_time;
  {
    const ScopedStageTimers timers;
    EXPECT_NE(mjcb_time, nullptr);
    EXPECT_NE(mjcb_time, before);
  }
  EXPECT_EQ(mjcb_time, before);
  EXPECT_STREQ(TimerName(mjTIMER_POS_COLLISION), "pos_collision");
}

}  // namespace
}  // namespace wbmo::sim
