// `kcbs`: Kinodynamic Conflict-Based Search, the K-ARC paper's sampling-based baseline.
#pragma once

#include "karc/planner/cbs/constraint_tree.hpp"
#include "karc/planner/planner.hpp"

#include <memory>
#include <string>

namespace karc {

std::unique_ptr<Planner> makeKcbsPlanner();

/// K-CBS's low level `kind` ("sipp" or "rrt", as PlanOptions::kcbsLowLevel) for `inst`,
/// which must outlive it. Groups of several robots are planned by the composite RRT.
std::unique_ptr<LowLevel> makeKcbsLowLevel(const Instance &inst, const std::string &kind, unsigned seed);

} // namespace karc
