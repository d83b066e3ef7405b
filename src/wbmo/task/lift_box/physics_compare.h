// Whether other physics settings give the same answers as a reference, and what they cost
// (`wbmo physics compare`; NOTES.md session 6 holds the table that chose the shipped ones).
//
// Cases: every initial set at its start point x0 (its ProMP mean weights), then n random
// weight vectors x ~ U[lower, upper] (the config's variable bounds, drawn in variable order
// from wbmo::Rng(seed)) applied to one fixed set. Each case is rolled out under both tasks,
// interleaved (reference then candidate, the next case the other way round, `repeats` times),
// so the wall-time ratio is measured under the same machine load.
//
// Per case: the wall seconds of both roll-outs (Evaluation::wall_seconds, the whole
// roll-out: physics, controller, observer); the largest distance over the common ticks
// between the two runs' waist, CoM (the task's), left- and right-hand positions, mm; the
// relative difference of F, |F_c - F_r| / |F_r| (%); and whether the verdicts are identical
// (feasible and outcome).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wbmo/common/types.h"
#include "wbmo/task/lift_box/evaluator.h"

namespace wbmo::task {

struct PhysicsCase {
  std::string label;  // the set's name, or "<set>#<i>" for the i-th random x
  std::string set;
  Vec x;
};

// The initial sets at x0, then `n_random` seeded random x on `random_set` (header comment).
std::vector<PhysicsCase> PhysicsCases(const LiftBoxTask& task, const std::string& random_set,
                                      int n_random, std::uint64_t seed);

// The points whose trajectories are compared, in CaseComparison::deviation_mm order.
inline constexpr std::array<const char*, 4> kComparedPoints = {"waist", "com", "lhand", "rhand"};

struct CaseComparison {
  std::string label;
  double wall_reference = 0.0, wall_candidate = 0.0;  // s, summed over the repeats
  std::array<double, 4> deviation_mm{};               // kComparedPoints order
  double cost_reference = 0.0, cost_candidate = 0.0;
  double cost_difference_pct = 0.0;                   // |F_c - F_r| / |F_r| * 100
  Evaluation reference, candidate;                    // the last repeat's
  bool same_verdict = false;                          // feasible and outcome identical

  double max_deviation_mm() const;
};

// Acceptance: every verdict identical, F within max_cost_pct, trajectories within
// max_deviation_mm (the brief of session 6: 0.5 %, 2 mm).
struct PhysicsCriteria {
  double max_cost_pct = 0.5;
  double max_deviation_mm = 2.0;
};

struct PhysicsComparison {
  std::vector<CaseComparison> cases;
  double wall_reference = 0.0, wall_candidate = 0.0;  // s, all cases and repeats
  double wall_ratio() const { return wall_candidate / wall_reference; }
  double max_deviation_mm() const;
  double max_cost_pct() const;
  int verdict_changes() const;
  bool Passes(const PhysicsCriteria& criteria) const;
};

// Rolls out every case under `candidate` and `reference` (header comment). The two tasks
// must have the same initial sets and variables (configs differing in physics); throws
// wbmo::Error otherwise or for repeats < 1.
PhysicsComparison ComparePhysics(const LiftBoxTask& candidate, const LiftBoxTask& reference,
                                 const std::vector<PhysicsCase>& cases, int repeats = 1);

}  // namespace wbmo::task
