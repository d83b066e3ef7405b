// MuJoCo's physics settings as the experiment chooses them, and where mj_step spends its time.
//
// PhysicsOptions: overrides of the model file's mjOption (solver, iterations, tolerance, cone,
// Jacobian, warm start, integrator, timestep), applied to the mjModel right after loading
// (robot::RobotModel::Load's edit). An unset field keeps the model file's value, so no
// options = the model as written. The config block is `rollout.physics` of
// configs/lift_box.yaml (task/lift_box/config.cc); every choice there is justified by the
// comparison against the reference physics (NOTES.md, session 6).
//
// PhysicsProfile: per-stage times of MuJoCo's own timers (mjData.timer, filled only while
// mjcb_time is set: ScopedStageTimers) and per-step counts of contacts (ncon), constraint
// rows (nefc) and solver iterations, accumulated over the physics steps of one roll-out
// (sim::Rollout::set_profile).
#pragma once

#include <array>
#include <optional>
#include <string>

#include <mujoco/mujoco.h>

namespace wbmo::sim {

struct PhysicsOptions {
  std::optional<mjtSolver> solver;       // PGS, CG, Newton
  std::optional<int> iterations;         // main solver iterations, >= 1
  std::optional<double> tolerance;       // main solver tolerance, >= 0 (0 = run all iterations)
  std::optional<int> noslip_iterations;  // >= 0 (0 = no noslip solver)
  std::optional<mjtCone> cone;           // pyramidal, elliptic
  std::optional<mjtJacobian> jacobian;   // dense, sparse, auto (dense below nv = 60)
  std::optional<bool> warmstart;         // warm-start the solver from the last step's forces
  std::optional<mjtIntegrator> integrator;  // Euler, implicit (RK4 is not a mj_step1/2 split)
  std::optional<double> timestep;        // s; rollout.physics_dt must then equal it

  bool empty() const;
};

// Sets the given fields of m->opt (the rest stays as loaded).
void ApplyPhysics(const PhysicsOptions& options, mjModel* m);

// Names <-> MuJoCo enums, as the config writes them (case-sensitive): nullopt for an unknown
// name. The *Names() lists are for error messages.
std::optional<mjtSolver> SolverByName(const std::string& name);
std::optional<mjtCone> ConeByName(const std::string& name);
std::optional<mjtJacobian> JacobianByName(const std::string& name);
std::optional<mjtIntegrator> IntegratorByName(const std::string& name);
const char* SolverNames();
const char* ConeNames();
const char* JacobianNames();
const char* IntegratorNames();
// The settings of m->opt that PhysicsOptions covers, e.g.
// "solver Newton, iterations 100, tolerance 1e-08, ..." (reports).
std::string DescribePhysics(const mjModel* m);

// Installs a microsecond clock as mjcb_time for its lifetime (MuJoCo fills mjData.timer only
// while one is installed) and restores the previous callback after. mjcb_time is global:
// use it in a single-threaded tool, never around parallel roll-outs.
class ScopedStageTimers {
 public:
  ScopedStageTimers();
  ~ScopedStageTimers();
  ScopedStageTimers(const ScopedStageTimers&) = delete;
  ScopedStageTimers& operator=(const ScopedStageTimers&) = delete;

 private:
  mjfTime previous_;
};

// What the physics of one roll-out cost and met.
struct PhysicsProfile {
  // MuJoCo's timers (mjtTimer order) at the end of the roll-out: cumulative microseconds and
  // calls (MuJoCo counts the calls always, the durations stay zero unless a
  // ScopedStageTimers was alive).
  std::array<mjTimerStat, mjNTIMER> timers{};
  // Per physics step, after the step: contacts, constraint rows, solver iterations.
  long steps = 0;
  long ncon_sum = 0, nefc_sum = 0, iter_sum = 0;
  int ncon_max = 0, nefc_max = 0, iter_max = 0;
  int iter_at_limit = 0;  // steps whose solver stopped at opt.iterations (not converged)

  void Reset() { *this = PhysicsProfile(); }
  // After each physics step.
  void Count(const mjModel* m, const mjData* d) {
    ++steps;
    ncon_sum += d->ncon;
    nefc_sum += d->nefc;
    iter_sum += d->solver_iter;
    if (d->ncon > ncon_max) ncon_max = d->ncon;
    if (d->nefc > nefc_max) nefc_max = d->nefc;
    if (d->solver_iter > iter_max) iter_max = d->solver_iter;
    if (d->solver_iter >= m->opt.iterations) ++iter_at_limit;
  }
  // At the end of the roll-out.
  void TakeTimers(const mjData* d);
};

// The name of a timer stage (mjtTimer), e.g. "position", "pos_collision".
const char* TimerName(int timer);

}  // namespace wbmo::sim
