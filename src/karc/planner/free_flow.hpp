// Yardsticks for a plan's cost and makespan (docs/results.md): free flow, each robot
// planned alone by the same planner with the same options (what its trip costs without
// the others), and the straight-line bound, start-goal distance less the goal tolerance over
// the model's top speed (no plan the checker accepts is faster).
#pragma once

#include "karc/planner/planner.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace karc {

/// The instance free flow plans robot `i` of `inst` in: the same workspace, that robot alone.
Instance robotAlone(const Instance &inst, int i);

/// Free flow's cost and makespan from the robots' durations alone: their sum and maximum.
struct FreeFlowTotals {
  double cost = 0.0, makespan = 0.0;
};
FreeFlowTotals freeFlowTotals(const std::vector<double> &durations);

/// Every robot of `inst` planned alone (robotAlone) by `planner` with `opts`, improvement included
/// (planAndImprove; robots in parallel on
/// opts.threads threads, one each: the answers do not depend on it). JSON: `solved`
/// (robots planned alone), `cost` and `makespan` (sum and maximum of their durations,
/// over the solved ones), `durations` (per robot, null when not solved), `runtime`.
nlohmann::json freeFlow(const Instance &inst, const std::string &planner, const PlanOptions &opts);

/// The straight-line bound: per robot max(0, |goal - start| - goal tolerance) / maxSpeed,
/// summed (cost) and maximised (makespan).
FreeFlowTotals straightLineTotals(const Instance &inst);

/// straightLineTotals as JSON `cost` and `makespan`.
nlohmann::json straightLineBound(const Instance &inst);

} // namespace karc
