// Wall-clock budgets: every planner and engine stops when its Deadline has passed.
#pragma once

#include <algorithm>
#include <chrono>

namespace karc {

class Deadline {
public:
  using Clock = std::chrono::steady_clock;
  /// A deadline `seconds` from now.
  explicit Deadline(double seconds) : end_(Clock::now() + toDuration(seconds)) {}
  static Deadline never() { return Deadline(1e9); }

  double remaining() const { return std::chrono::duration<double>(end_ - Clock::now()).count(); }
  bool expired() const { return Clock::now() >= end_; }
  /// The earlier of this deadline and `seconds` from now.
  Deadline sub(double seconds) const {
    Deadline d(seconds);
    d.end_ = std::min(d.end_, end_);
    return d;
  }

private:
  static Clock::duration toDuration(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::clamp(s, 0.0, 1e9)));
  }
  Clock::time_point end_;
};

/// Seconds since construction.
class Stopwatch {
public:
  double seconds() const { return std::chrono::duration<double>(Deadline::Clock::now() - start_).count(); }

private:
  Deadline::Clock::time_point start_ = Deadline::Clock::now();
};

} // namespace karc
