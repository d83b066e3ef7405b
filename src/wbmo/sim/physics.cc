#include "wbmo/sim/physics.h"

#include <chrono>

#include <fmt/format.h>

namespace wbmo::sim {
namespace {

// A name <-> enum table entry.
template <typename E>
struct Named {
  const char* name;
  E value;
};

constexpr Named<mjtSolver> kSolvers[] = {
    {"PGS", mjSOL_PGS}, {"CG", mjSOL_CG}, {"Newton", mjSOL_NEWTON}};
constexpr Named<mjtCone> kCones[] = {{"pyramidal", mjCONE_PYRAMIDAL},
                                     {"elliptic", mjCONE_ELLIPTIC}};
constexpr Named<mjtJacobian> kJacobians[] = {
    {"dense", mjJAC_DENSE}, {"sparse", mjJAC_SPARSE}, {"auto", mjJAC_AUTO}};
constexpr Named<mjtIntegrator> kIntegrators[] = {{"Euler", mjINT_EULER},
                                                 {"implicit", mjINT_IMPLICIT}};

template <typename E, std::size_t N>
std::optional<E> ByName(const Named<E> (&table)[N], const std::string& name) {
  for (const auto& entry : table)
    if (name == entry.name) return entry.value;
  return std::nullopt;
}

template <typename E, std::size_t N>
const char* NameOf(const Named<E> (&table)[N], int value) {
  for (const auto& entry : table)
    if (static_cast<int>(entry.value) == value) return entry.name;
  return "?";
}

// Microseconds since the first call (mjcb_time).
mjtNum MicrosecondClock() {
  static const auto start = std::chrono::steady_clock::now();
  return std::chrono::duration<mjtNum, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

bool PhysicsOptions::empty() const {
  return !solver && !iterations && !tolerance && !noslip_iterations && !cone && !jacobian &&
         !warmstart && !integrator && !timestep;
}

void ApplyPhysics(const PhysicsOptions& o, mjModel* m) {
  mjOption& opt = m->opt;
  if (o.solver) opt.solver = *o.solver;
  if (o.iterations) opt.iterations = *o.iterations;
  if (o.tolerance) opt.tolerance = *o.tolerance;
  if (o.noslip_iterations) opt.noslip_iterations = *o.noslip_iterations;
  if (o.cone) opt.cone = *o.cone;
  if (o.jacobian) opt.jacobian = *o.jacobian;
  if (o.warmstart) {
    if (*o.warmstart) {
      opt.disableflags &= ~mjDSBL_WARMSTART;
    } else {
      opt.disableflags |= mjDSBL_WARMSTART;
    }
  }
  if (o.integrator) opt.integrator = *o.integrator;
  if (o.timestep) opt.timestep = *o.timestep;
}

std::optional<mjtSolver> SolverByName(const std::string& name) { return ByName(kSolvers, name); }
std::optional<mjtCone> ConeByName(const std::string& name) { return ByName(kCones, name); }
std::optional<mjtJacobian> JacobianByName(const std::string& name) {
  return ByName(kJacobians, name);
}
std::optional<mjtIntegrator> IntegratorByName(const std::string& name) {
  return ByName(kIntegrators, name);
}
const char* SolverNames() { return "PGS, CG or Newton"; }
const char* ConeNames() { return "pyramidal or elliptic"; }
const char* JacobianNames() { return "dense, sparse or auto"; }
const char* IntegratorNames() { return "Euler or implicit"; }

std::string DescribePhysics(const mjModel* m) {
  const mjOption& o = m->opt;
  return fmt::format(
      "solver {}, iterations {}, tolerance {:g}, noslip_iterations {}, cone {}, jacobian {}, "
      "warmstart {}, integrator {}, timestep {:g} s",
      NameOf(kSolvers, o.solver), o.iterations, o.tolerance, o.noslip_iterations,
      NameOf(kCones, o.cone), NameOf(kJacobians, o.jacobian),
      (o.disableflags & mjDSBL_WARMSTART) ? "off" : "on",
      o.integrator == mjINT_RK4 ? "RK4" : NameOf(kIntegrators, o.integrator), o.timestep);
}

ScopedStageTimers::ScopedStageTimers() : previous_(mjcb_time) { mjcb_time = MicrosecondClock; }

ScopedStageTimers::~ScopedStageTimers() { mjcb_time = previous_; }

void PhysicsProfile::TakeTimers(const mjData* d) {
  for (int i = 0; i < mjNTIMER; ++i) timers[static_cast<std::size_t>(i)] = d->timer[i];
}

const char* TimerName(int timer) {
  switch (timer) {
    case mjTIMER_STEP:
      return "step";
    case mjTIMER_FORWARD:
      return "forward";
    case mjTIMER_INVERSE:
      return "inverse";
    case mjTIMER_POSITION:
      return "position";
    case mjTIMER_VELOCITY:
      return "velocity";
    case mjTIMER_ACTUATION:
      return "actuation";
    case mjTIMER_ACCELERATION:
      return "acceleration";
    case mjTIMER_CONSTRAINT:
      return "constraint";
    case mjTIMER_POS_KINEMATICS:
      return "pos_kinematics";
    case mjTIMER_POS_INERTIA:
      return "pos_inertia";
    case mjTIMER_POS_COLLISION:
      return "pos_collision";
    case mjTIMER_POS_MAKE:
      return "pos_make";
    case mjTIMER_POS_PROJECT:
      return "pos_project";
    default:
      return "?";
  }
}

}  // namespace wbmo::sim
