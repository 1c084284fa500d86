// What a planner is asked (PlanOptions) and what it answers (PlanResult); the Planner
// interface itself is planner/planner.hpp.
#pragma once

#include "karc/core/trajectory.hpp"

#include <nlohmann/json.hpp>
#include <atomic>
#include <string>

namespace karc {

struct PlanOptions {
  double timeLimit = 600.0; ///< wall-clock seconds
  unsigned seed = 0;
  int threads = 0;  ///< 0: all cores
  int segments = 0; ///< K-ARC's m; 0: the planner's default
  /// K-CBS's low level: "sipp" (kept RRT trees queried with SIPP, the K-ARC paper's) or
  /// "rrt" (a new kinodynamic RRT among the constraints per replan, the original K-CBS).
  std::string kcbsLowLevel = "sipp";
  int mergeBound = 0; ///< K-CBS: merge a pair after this many conflicts between them (>= 0; 0: never)
  /// K-CBS, CB-MPC (>= 1): expand, among the constraint-tree nodes of cost at most this
  /// times the least, the one with the fewest conflicting pairs; 1: plain best-first CBS.
  double focal = 1.0;
  /// When set, the run stops as at its time limit once `*cancel` is true (set from any
  /// thread); the result is then the planner's answer so far (usually unsolved).
  const std::atomic<bool> *cancel = nullptr;
};

struct PlanResult {
  /// solved is true only when the checker accepted the trajectories.
  Solution solution;
  /// Planner statistics: at least runtime, solved, cost, makespan, phases (seconds per phase).
  nlohmann::json stats;
};

} // namespace karc
