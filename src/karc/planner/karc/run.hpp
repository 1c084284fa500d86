// The state of one K-ARC run that Alg. 1 (karc.cpp), Alg. 2 (subproblem.cpp) and the
// windows' timing (timing.cpp) share.
#pragma once

#include "karc/core/plan.hpp"
#include "karc/planner/karc/hierarchy.hpp"
#include "karc/planner/karc/params.hpp"
#include "karc/planner/karc/segments.hpp"
#include "karc/planner/karc/stats.hpp"
#include "karc/planner/karc/window.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"
#include "karc/util/text.hpp"

#include <optional>
#include <string>
#include <vector>

namespace karc {

struct KarcRun {
  KarcRun(const Instance &inst, const PlanOptions &opts, const KarcParams &params);

  const Instance &inst;
  const PlanOptions opts;
  const KarcParams params;
  const Stopwatch clock;
  const Deadline deadline;
  const int threads;
  const int n;
  const Hierarchy levels;
  std::optional<Segments> segments; ///< set once the guide paths are planned
  std::vector<Window> done;         ///< finished windows, in time order
  KarcStats stats;

  /// "[karc 1.23 s] message" at `level` (util/log).
  void log(const std::string &message, LogLevel level = LogLevel::Info) const;
};

/// Alg. 1 lines 14-15: robot i from `start` at t0 over segments s..e on its own, by the
/// optimiser warm-started from its guide (again with more steps), the kinodynamic RRT as a
/// fallback. Thread-safe (runs on parallelFor workers).
std::optional<Trajectory> planSingle(KarcRun &run, int i, double t0, const Vec &start, int s, int e);

} // namespace karc
