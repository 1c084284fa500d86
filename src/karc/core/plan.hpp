// What a planner is asked (PlanOptions) and what it answers (PlanResult); the Planner
// interface itself is planner/planner.hpp.
#pragma once

#include "karc/core/trajectory.hpp"

#include <nlohmann/json.hpp>

namespace karc {

struct PlanOptions {
  double timeLimit = 600.0; ///< wall-clock seconds
  unsigned seed = 0;
  int threads = 0;  ///< 0: all cores
  int segments = 0; ///< K-ARC's m; 0: the planner's default
};

struct PlanResult {
  /// solved is true only when the checker accepted the trajectories.
  Solution solution;
  /// Planner statistics: at least runtime, solved, cost, makespan, phases (seconds per phase).
  nlohmann::json stats;
};

} // namespace karc
