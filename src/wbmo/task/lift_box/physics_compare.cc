#include "wbmo/task/lift_box/physics_compare.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/common/rng.h"

namespace wbmo::task {
namespace {

// The largest distance between the rows of a and b over the first n ticks, mm.
double MaxDistanceMm(const MatRM& a, const MatRM& b, int n) {
  double d = 0.0;
  for (int k = 0; k < n; ++k) d = std::max(d, (a.row(k) - b.row(k)).norm());
  return 1e3 * d;
}

const MatRM& Point(const LiftBoxLog& log, std::size_t i) {
  switch (i) {
    case 0:
      return log.p_waist;
    case 1:
      return log.com;
    case 2:
      return log.p_lhand;
    default:
      return log.p_rhand;
  }
}

}  // namespace

std::vector<PhysicsCase> PhysicsCases(const LiftBoxTask& task, const std::string& random_set,
                                      int n_random, std::uint64_t seed) {
  std::vector<PhysicsCase> cases;
  for (const InitialSet& s : task.sets()) cases.push_back({s.name, s.name, task.StartPoint(s.name)});
  (void)task.Set(random_set);  // names the sets when unknown
  Rng rng(seed);
  for (int i = 0; i < n_random; ++i) {
    Vec x(task.dimension());
    for (int j = 0; j < task.dimension(); ++j) x[j] = rng.Uniform(task.lower()[j], task.upper()[j]);
    cases.push_back({fmt::format("{}#{}", random_set, i), random_set, x});
  }
  return cases;
}

double CaseComparison::max_deviation_mm() const {
  return *std::max_element(deviation_mm.begin(), deviation_mm.end());
}

double PhysicsComparison::max_deviation_mm() const {
  double d = 0.0;
  for (const auto& c : cases) d = std::max(d, c.max_deviation_mm());
  return d;
}

double PhysicsComparison::max_cost_pct() const {
  double d = 0.0;
  for (const auto& c : cases) d = std::max(d, c.cost_difference_pct);
  return d;
}

int PhysicsComparison::verdict_changes() const {
  return static_cast<int>(
      std::count_if(cases.begin(), cases.end(), [](const auto& c) { return !c.same_verdict; }));
}

bool PhysicsComparison::Passes(const PhysicsCriteria& criteria) const {
  return verdict_changes() == 0 && max_cost_pct() <= criteria.max_cost_pct &&
         max_deviation_mm() <= criteria.max_deviation_mm;
}

PhysicsComparison ComparePhysics(const LiftBoxTask& candidate, const LiftBoxTask& reference,
                                 const std::vector<PhysicsCase>& cases, int repeats) {
  if (repeats < 1) throw Error("ComparePhysics: repeats must be >= 1");
  if (candidate.SetNames() != reference.SetNames() ||
      candidate.variable_names() != reference.variable_names() ||
      candidate.lower() != reference.lower() || candidate.upper() != reference.upper())
    throw Error(
        "the candidate and reference configs differ in their initial sets or variables: "
        "compare configs that differ in physics");
  LiftBoxWorker cand_worker(&candidate);
  LiftBoxWorker ref_worker(&reference);
  PhysicsComparison out;
  int order = 0;
  for (const PhysicsCase& pc : cases) {
    CaseComparison c;
    c.label = pc.label;
    // Interleaved: the order alternates from one roll-out pair to the next.
    for (int r = 0; r < repeats; ++r, ++order) {
      if (order % 2 == 0) {
        c.reference = ref_worker.Evaluate(pc.set, pc.x);
        c.candidate = cand_worker.Evaluate(pc.set, pc.x);
      } else {
        c.candidate = cand_worker.Evaluate(pc.set, pc.x);
        c.reference = ref_worker.Evaluate(pc.set, pc.x);
      }
      c.wall_reference += c.reference.wall_seconds;
      c.wall_candidate += c.candidate.wall_seconds;
    }
    const LiftBoxLog& a = ref_worker.log();
    const LiftBoxLog& b = cand_worker.log();
    const int n = std::min(a.rollout.steps, b.rollout.steps);
    for (std::size_t i = 0; i < kComparedPoints.size(); ++i)
      c.deviation_mm[i] = MaxDistanceMm(Point(a, i), Point(b, i), n);
    c.cost_reference = c.reference.cost;
    c.cost_candidate = c.candidate.cost;
    c.cost_difference_pct =
        100.0 * std::abs(c.cost_candidate - c.cost_reference) / std::abs(c.cost_reference);
    c.same_verdict = c.reference.feasible == c.candidate.feasible &&
                     c.reference.outcome == c.candidate.outcome;
    out.wall_reference += c.wall_reference;
    out.wall_candidate += c.wall_candidate;
    out.cases.push_back(std::move(c));
  }
  return out;
}

}  // namespace wbmo::task
