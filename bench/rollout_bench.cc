// One lift-box roll-out with the controller in the loop against the same number of bare
// mj_step calls of the same model (goal: roll-out <= 2x bare stepping).
//
//   BM_Rollout_LiftBox     LiftBoxWorker::Evaluate(set, x0) of configs/lift_box.yaml, for the
//                          first initial set whose roll-out runs to the end (no fall), so
//                          it makes settle + (duration + hold) worth of physics steps
//   BM_Rollout_LiftBox_ReferencePhysics  the same set under configs/reference_physics.yaml
//                          (the physics before session 6): the shipped settings' gain is the
//                          ratio of the two in one run
//   BM_MjStepOnly_LiftBox  the same count of mj_step calls from home, servo targets fixed
//                          at home, no controller, no measurement, no log
// Counter mj_steps = physics steps per iteration (the same in both).
#include <cmath>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "wbmo/robot/robot_data.h"
#include "wbmo/task/lift_box.h"

namespace wbmo::task {
namespace {

const std::shared_ptr<const LiftBoxTask>& Task() {
  static const std::shared_ptr<const LiftBoxTask> task =
      LiftBoxTask::Load(WBMO_SOURCE_DIR "/configs/lift_box.yaml");
  return task;
}

const std::shared_ptr<const LiftBoxTask>& ReferencePhysicsTask() {
  static const std::shared_ptr<const LiftBoxTask> task =
      LiftBoxTask::Load(WBMO_SOURCE_DIR "/configs/reference_physics.yaml");
  return task;
}

// The first initial set whose roll-out under the shipped config runs to the end; "" if none.
const std::string& CompletingSet() {
  static const std::string set = [] {
    LiftBoxWorker worker(Task());
    for (const auto& name : Task()->SetNames()) {
      const Evaluation e = worker.Evaluate(name, Task()->StartPoint(name));
      if (e.steps == e.planned_steps) return name;
    }
    return std::string();
  }();
  return set;
}

int PhysicsSteps(const LiftBoxTask& task) {
  const auto& o = task.config().rollout;
  const double dt = task.model().timestep();
  const int settle = static_cast<int>(std::lround(o.settle_time / dt));
  const int ticks = static_cast<int>(std::lround((o.duration + o.hold_time) / o.control_period));
  return settle + ticks * static_cast<int>(std::lround(o.control_period / dt));
}

// Roll-outs of CompletingSet() at its x0 under `task`.
void RunRollouts(benchmark::State& state, const std::shared_ptr<const LiftBoxTask>& task) {
  const std::string& set = CompletingSet();
  if (set.empty()) {
    state.SkipWithError("no initial set rolls out to the end");
    return;
  }
  LiftBoxWorker worker(task);
  const Vec x0 = task->StartPoint(set);
  (void)worker.Evaluate(set, x0);  // warm-up
  for (auto _ : state) {
    const Evaluation e = worker.Evaluate(set, x0);
    benchmark::DoNotOptimize(e.cost);
  }
  state.SetLabel(set);
  state.counters["mj_steps"] = PhysicsSteps(*task);
  state.counters["ticks"] = worker.log().rollout.steps;
}

void BM_Rollout_LiftBox(benchmark::State& state) { RunRollouts(state, Task()); }
BENCHMARK(BM_Rollout_LiftBox)->Unit(benchmark::kMillisecond);

void BM_Rollout_LiftBox_ReferencePhysics(benchmark::State& state) {
  RunRollouts(state, ReferencePhysicsTask());
}
BENCHMARK(BM_Rollout_LiftBox_ReferencePhysics)->Unit(benchmark::kMillisecond);

void BM_MjStepOnly_LiftBox(benchmark::State& state) {
  const auto& task = Task();
  const robot::RobotModel& model = task->model();
  robot::RobotData data(model);
  const int steps = PhysicsSteps(*task);
  for (auto _ : state) {
    robot::ResetToHome(model, &data);
    for (int i = 0; i < steps; ++i) mj_step(model.mj(), data.mj());
    benchmark::DoNotOptimize(data.mj()->qpos[2]);
  }
  state.counters["mj_steps"] = steps;
}
BENCHMARK(BM_MjStepOnly_LiftBox)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wbmo::task
