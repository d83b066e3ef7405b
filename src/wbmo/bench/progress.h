// Campaign progress: units done, current best F* per set, elapsed time and ETA.
//
// On a terminal: a two-line bar redrawn in place (ANSI), e.g.
//   [##########..........] 120/330 units  36%  elapsed 1:02:11  ETA 1:50:40
//   best F*: r1 116.1  r2 125.0  r3 -  ...
// Otherwise one plain line every `interval` seconds and a final one. Thread-safe: worker threads
// call AddEvaluations, the coordinating thread calls UnitDone and Tick.
//
// ETA: work is counted in evaluations. A finished unit counts its full budget K (runs that
// stop early, e.g. an infeasible CMA-ES start, make the ETA shrink), a running unit its
// evaluations so far; ETA = remaining budget / (budget done per second in this run).
// The bar and the percentage show Fraction(): the units finished before, plus this run's units
// in the share of its budget done as the ETA counts it, so that a bar of one long unit
// (`wbmo optimize`) moves too.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace wbmo::bench {

enum class ProgressMode { kQuiet, kPlain, kBar };

// kBar when `stream` is a terminal, kPlain otherwise.
ProgressMode AutoProgressMode(std::FILE* stream);

// "1:02:11" / "3:05" (h:mm:ss, m:ss).
std::string FormatDuration(double seconds);

class Progress {
 public:
  // `sets` in table order; total_units / total_budget are what this run has to do;
  // already_done units were finished before (they count in "done" but not in the rate).
  Progress(ProgressMode mode, std::FILE* stream, double interval, std::vector<std::string> sets,
           int total_units, int already_done, long long total_budget);

  // A worker made n evaluations in its running unit (thread-safe, lock-free).
  void AddEvaluations(long long n) { running_evals_.fetch_add(n, std::memory_order_relaxed); }
  // A unit finished: its budget K, the evaluations it made (they were added as it ran when
  // `counted` is true), and its F* when feasible (NaN otherwise).
  void UnitDone(const std::string& set, int budget, int evaluations, bool counted, double f_star);
  // Records a finished unit of an earlier run (best per set only).
  void Known(const std::string& set, double f_star);
  // Redraws / prints when due.
  void Tick();
  // Final line.
  void Finish();

  // The current status line(s), for tests.
  std::string StatusLine() const;
  std::string BestLine() const;
  double Eta() const;       // seconds, < 0 when unknown
  double Fraction() const;  // in [0, 1] (header)

 private:
  void Draw(bool final);

  ProgressMode mode_;
  std::FILE* stream_;
  double interval_;
  std::vector<std::string> sets_;
  int total_units_;
  int already_done_;
  int done_units_;
  long long total_budget_;
  long long done_budget_ = 0;
  std::atomic<long long> running_evals_{0};
  std::map<std::string, double> best_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool drawn_ = false;
  mutable std::mutex mu_;
};

}  // namespace wbmo::bench
