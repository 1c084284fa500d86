// Yardsticks for a plan's cost and makespan (docs/results.md): free flow, each robot
// planned alone by the same planner with the same options (what its trip costs without
// the others), and the straight-line bound, start-goal distance less the goal tolerance over
// the model's top speed (no plan the checker accepts is faster).
#pragma once

#include "karc/planner/planner.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace karc {

/// Every robot of `inst` planned alone by `planner` with `opts`, improvement included
/// (planAndImprove; robots in parallel on
/// opts.threads threads, one each: the answers do not depend on it). JSON: `solved`
/// (robots planned alone), `cost` and `makespan` (sum and maximum of their durations,
/// over the solved ones), `durations` (per robot, null when not solved), `runtime`.
nlohmann::json freeFlow(const Instance &inst, const std::string &planner, const PlanOptions &opts);

/// JSON `cost` and `makespan` of the straight-line bound max(0, |goal - start| - goal
/// tolerance) / maxSpeed.
nlohmann::json straightLineBound(const Instance &inst);

} // namespace karc
