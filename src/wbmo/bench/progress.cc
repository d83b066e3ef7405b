#include "wbmo/bench/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace wbmo::bench {

ProgressMode AutoProgressMode(std::FILE* stream) {
  return ::isatty(::fileno(stream)) ? ProgressMode::kBar : ProgressMode::kPlain;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

Progress::Progress(ProgressMode mode, std::FILE* stream, double interval,
                   std::vector<std::string> sets, int total_units, int already_done,
                   long long total_budget)
    : mode_(mode),
      stream_(stream),
      interval_(interval),
      sets_(std::move(sets)),
      total_units_(total_units),
      already_done_(already_done),
      done_units_(already_done),
      total_budget_(total_budget),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::UnitDone(const std::string& set, int budget, int evaluations, bool counted,
                        double f_star) {
  std::lock_guard lock(mu_);
  ++done_units_;
  done_budget_ += budget;
  if (counted) running_evals_.fetch_sub(evaluations, std::memory_order_relaxed);
  if (std::isfinite(f_star)) {
    auto it = best_.find(set);
    if (it == best_.end() || f_star < it->second) best_[set] = f_star;
  }
}

void Progress::Known(const std::string& set, double f_star) {
  std::lock_guard lock(mu_);
  if (!std::isfinite(f_star)) return;
  auto it = best_.find(set);
  if (it == best_.end() || f_star < it->second) best_[set] = f_star;
}

double Progress::Eta() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double done =
      static_cast<double>(done_budget_ + std::max<long long>(0, running_evals_.load()));
  if (done_units_ >= total_units_) return 0.0;
  if (done <= 0 || elapsed <= 0) return -1.0;
  const double remaining = std::max(0.0, static_cast<double>(total_budget_) - done);
  return remaining * elapsed / done;
}

double Progress::Fraction() const {
  if (total_units_ <= 0) return 1.0;
  const int pending = total_units_ - already_done_;
  if (pending <= 0 || total_budget_ <= 0) return std::min(1.0, 1.0 * done_units_ / total_units_);
  // This run's share by evaluations, as the ETA counts them.
  const double work =
      static_cast<double>(done_budget_ + std::max<long long>(0, running_evals_.load())) /
      static_cast<double>(total_budget_);
  return std::clamp((already_done_ + pending * std::min(1.0, work)) / total_units_, 0.0, 1.0);
}

std::string Progress::StatusLine() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Rounded down (a unit still running is not 100%), round-off of exact ratios aside.
  const double pct = std::floor(100.0 * Fraction() + 1e-9);
  return fmt::format("{}/{} units  {:.0f}%  elapsed {}  ETA {}", done_units_, total_units_, pct,
                     FormatDuration(elapsed), FormatDuration(Eta()));
}

std::string Progress::BestLine() const {
  std::string out = "best F*:";
  for (const auto& s : sets_) {
    auto it = best_.find(s);
    out += it == best_.end() ? fmt::format(" {} -", s) : fmt::format(" {} {:.4g}", s, it->second);
  }
  return out;
}

void Progress::Tick() {
  std::lock_guard lock(mu_);
  if (mode_ == ProgressMode::kQuiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (mode_ == ProgressMode::kPlain && since < interval_) return;
  if (mode_ == ProgressMode::kBar && drawn_ && since < 0.2) return;
  last_print_ = now;
  Draw(false);
}

void Progress::Finish() {
  std::lock_guard lock(mu_);
  if (mode_ == ProgressMode::kQuiet) return;
  Draw(true);
}

void Progress::Draw(bool final) {
  if (mode_ == ProgressMode::kPlain) {
    std::fprintf(stream_, "benchmark: %s; %s\n", StatusLine().c_str(), BestLine().c_str());
    std::fflush(stream_);
    return;
  }
  int width = 100;
  winsize ws{};
  if (::ioctl(::fileno(stream_), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) width = ws.ws_col;
  constexpr int kBar = 24;
  const int filled = std::clamp(static_cast<int>(kBar * Fraction()), 0, kBar);
  std::string line1 = "[";
  line1.append(static_cast<std::size_t>(filled), '#');
  line1.append(static_cast<std::size_t>(kBar - filled), '.');
  line1.append("] ");
  line1.append(StatusLine());
  std::string line2 = BestLine();
  const auto w = static_cast<std::size_t>(width - 1);
  if (line1.size() > w) line1.resize(w);
  if (line2.size() > w) line2.resize(w);
  // Move up over the previous two lines, clear them, redraw.
  if (drawn_) std::fputs("\x1b[2F", stream_);
  std::fprintf(stream_, "\x1b[2K%s\n\x1b[2K%s\n", line1.c_str(), line2.c_str());
  drawn_ = !final;
  std::fflush(stream_);
}

}  // namespace wbmo::bench
