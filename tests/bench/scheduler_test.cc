// The thread pool: every unit exactly once, one worker object per thread used only by its
// thread, on_done on the calling thread, failures rethrown; the progress display's numbers.
#include "wbmo/bench/scheduler.h"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/bench/progress.h"
#include "wbmo/common/error.h"

namespace wbmo::bench {
namespace {

class EchoWorker : public UnitWorker {
 public:
  explicit EchoWorker(std::atomic<int>* created) : owner_(std::this_thread::get_id()) {
    created->fetch_add(1);
  }
  std::string Run(int unit) override {
    if (std::this_thread::get_id() != owner_) throw Error("worker used from another thread");
    std::this_thread::sleep_for(std::chrono::microseconds(200 * (unit % 3)));
    return "unit " + std::to_string(unit);
  }

 private:
  std::thread::id owner_;
};

TEST(Scheduler, EveryUnitExactlyOnceWithOneWorkerPerThread) {
  for (int jobs : {1, 2, 5}) {
    std::vector<int> pending;
    for (int i = 0; i < 40; ++i) pending.push_back(3 * i + 1);
    std::atomic<int> created{0};
    std::map<int, int> seen;
    const auto caller = std::this_thread::get_id();
    ScheduleOptions o;
    o.jobs = jobs;
    o.tick = 0.001;
    int ticks = 0;
    o.on_tick = [&] { ++ticks; };
    o.on_done = [&](int unit, const std::string& record) {
      EXPECT_EQ(std::this_thread::get_id(), caller);
      EXPECT_EQ(record, "unit " + std::to_string(unit));
      ++seen[unit];
    };
    const int n = RunUnits(
        pending, [&](int) { return std::make_unique<EchoWorker>(&created); }, o);
    EXPECT_EQ(n, 40);
    EXPECT_EQ(created.load(), jobs);
    ASSERT_EQ(seen.size(), 40u);
    for (int u : pending) EXPECT_EQ(seen[u], 1) << u;
    EXPECT_GE(ticks, 1);
  }
}

TEST(Scheduler, NothingToDo) {
  ScheduleOptions o;
  o.jobs = 3;
  std::atomic<int> created{0};
  EXPECT_EQ(RunUnits(
                {}, [&](int) { return std::make_unique<EchoWorker>(&created); }, o),
            0);
}

class FailingWorker : public UnitWorker {
 public:
  std::string Run(int unit) override {
    if (unit == 7) throw Error("unit 7 broke");
    return "ok";
  }
};

TEST(Scheduler, AWorkerFailureIsRethrownAndStopsTheQueue) {
  std::vector<int> pending;
  for (int i = 0; i < 1000; ++i) pending.push_back(i);
  std::atomic<int> done{0};
  ScheduleOptions o;
  o.jobs = 2;
  o.on_done = [&](int, const std::string&) { done.fetch_add(1); };
  EXPECT_THAT(
      [&] {
        RunUnits(
            pending, [](int) { return std::make_unique<FailingWorker>(); }, o);
      },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("unit 7 broke")));
  EXPECT_LT(done.load(), 1000);
}

TEST(Scheduler, AFactoryFailureIsRethrown) {
  ScheduleOptions o;
  o.jobs = 2;
  EXPECT_THROW(RunUnits(
                   {1, 2, 3},
                   [](int t) -> std::unique_ptr<UnitWorker> {
                     if (t == 1) throw Error("no model");
                     return std::make_unique<FailingWorker>();
                   },
                   o),
               Error);
}

TEST(Progress, CountsBestPerSetAndEta) {
  Progress p(ProgressMode::kQuiet, stderr, 30.0, {"r1", "s1"}, 4, 1, 300);
  EXPECT_LT(p.Eta(), 0.0);  // nothing done in this run yet
  p.Known("r1", 150.0);
  p.AddEvaluations(50);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double eta = p.Eta();  // 250 of 300 evaluations left at 50 per elapsed
  EXPECT_GT(eta, 0.0);
  p.UnitDone("r1", 100, 50, true, 120.0);  // budget 100 done, 50 counted evaluations removed
  p.UnitDone("s1", 100, 1, false, NAN);
  EXPECT_THAT(p.StatusLine(), ::testing::StartsWith("3/4 units  75%"));
  EXPECT_EQ(p.BestLine(), "best F*: r1 120 s1 -");
  p.UnitDone("s1", 100, 100, false, 300.0);
  EXPECT_DOUBLE_EQ(p.Eta(), 0.0);
  EXPECT_EQ(p.BestLine(), "best F*: r1 120 s1 300");
}

// The bar moves within a unit: running evaluations count as their share of a unit.
TEST(Progress, FractionCountsRunningEvaluations) {
  Progress one(ProgressMode::kQuiet, stderr, 30.0, {"feasible"}, 1, 0, 200);
  EXPECT_DOUBLE_EQ(one.Fraction(), 0.0);
  one.AddEvaluations(50);
  EXPECT_DOUBLE_EQ(one.Fraction(), 0.25);
  EXPECT_THAT(one.StatusLine(), ::testing::StartsWith("0/1 units  25%"));
  one.UnitDone("feasible", 200, 50, true, 1.0);
  EXPECT_DOUBLE_EQ(one.Fraction(), 1.0);
  // 1 of 4 units finished before; 3 to run with 100 evaluations each.
  Progress resumed(ProgressMode::kQuiet, stderr, 30.0, {"r1"}, 4, 1, 300);
  resumed.AddEvaluations(50);
  EXPECT_DOUBLE_EQ(resumed.Fraction(), (1 + 0.5) / 4);
}

TEST(Progress, Durations) {
  EXPECT_EQ(FormatDuration(0), "0:00");
  EXPECT_EQ(FormatDuration(65.4), "1:05");
  EXPECT_EQ(FormatDuration(3 * 3600 + 2 * 60 + 1), "3:02:01");
  EXPECT_EQ(FormatDuration(-1), "?");
}

}  // namespace
}  // namespace wbmo::bench
