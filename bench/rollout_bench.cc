// One lift-box roll-out with the controller in the loop against the same number of bare
// mj_step calls of the same model (goal: roll-out <= 2x bare stepping).
//
//   BM_Rollout_LiftBox     LiftBoxWorker::Evaluate(set, x0) of configs/lift_box.yaml, for the
//                          first initial set whose roll-out runs to the end (no fall), so
//                          it makes settle + (duration + hold) worth of physics steps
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

int PhysicsSteps(const LiftBoxTask& task) {
  const auto& o = task.config().rollout;
  const double dt = task.model().timestep();
  const int settle = static_cast<int>(std::lround(o.settle_time / dt));
  const int ticks = static_cast<int>(std::lround((o.duration + o.hold_time) / o.control_period));
  return settle + ticks * static_cast<int>(std::lround(o.control_period / dt));
}

void BM_Rollout_LiftBox(benchmark::State& state) {
  const auto& task = Task();
  LiftBoxWorker worker(task);
  std::string set;
  for (const auto& name : task->SetNames()) {
    const Evaluation e = worker.Evaluate(name, task->StartPoint(name));  // also the warm-up
    if (e.steps == e.planned_steps) {
      set = name;
      break;
    }
  }
  if (set.empty()) {
    state.SkipWithError("no initial set rolls out to the end");
    return;
  }
  const Vec x0 = task->StartPoint(set);
  for (auto _ : state) {
    const Evaluation e = worker.Evaluate(set, x0);
    benchmark::DoNotOptimize(e.cost);
  }
  state.SetLabel(set);
  state.counters["mj_steps"] = PhysicsSteps(*task);
  state.counters["ticks"] = worker.log().rollout.steps;
}
BENCHMARK(BM_Rollout_LiftBox)->Unit(benchmark::kMillisecond);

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
