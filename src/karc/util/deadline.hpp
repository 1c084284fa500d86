// Wall-clock budgets: every planner and engine stops when its Deadline has passed.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>

namespace karc {

class Deadline {
public:
  using Clock = std::chrono::steady_clock;
  /// A deadline `seconds` from now.
  explicit Deadline(double seconds) : end_(Clock::now() + toDuration(seconds)) {}
  /// A deadline `seconds` from now that also passes as soon as `*cancel` is true (set from
  /// any thread; null: never). Deadlines derived with sub() share the flag.
  Deadline(double seconds, const std::atomic<bool> *cancel)
      : end_(Clock::now() + toDuration(seconds)), cancel_(cancel) {}
  static Deadline never() { return Deadline(1e9); }
  /// This deadline, also passed as soon as `*stop` is true: a task called off by its
  /// caller (parallelFirst), beside the run's own cancel flag.
  Deadline stoppable(const std::atomic<bool> *stop) const {
    Deadline d = *this;
    d.stop_ = stop;
    return d;
  }
  /// Whether the task was called off (the stoppable flag is set).
  bool stopped() const { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); }

  double remaining() const { return cancelled() ? 0.0 : std::chrono::duration<double>(end_ - Clock::now()).count(); }
  bool expired() const { return cancelled() || Clock::now() >= end_; }
  /// The earlier of this deadline and `seconds` from now.
  Deadline sub(double seconds) const {
    Deadline d(seconds, cancel_);
    d.end_ = std::min(d.end_, end_);
    d.stop_ = stop_;
    return d;
  }

private:
  static Clock::duration toDuration(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::clamp(s, 0.0, 1e9)));
  }
  bool cancelled() const { return (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) || stopped(); }
  Clock::time_point end_;
  const std::atomic<bool> *cancel_ = nullptr;
  const std::atomic<bool> *stop_ = nullptr;
};

/// Seconds since construction.
class Stopwatch {
public:
  double seconds() const { return std::chrono::duration<double>(Deadline::Clock::now() - start_).count(); }

private:
  Deadline::Clock::time_point start_ = Deadline::Clock::now();
};

} // namespace karc
