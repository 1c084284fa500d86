// `cbmpc`: Conflict-Based Model Predictive Control, the K-ARC paper's optimisation-based baseline.
#pragma once

#include "karc/engine/guide/guide.hpp"
#include "karc/planner/cbs/constraint_tree.hpp"
#include "karc/planner/planner.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace karc {

std::unique_ptr<Planner> makeCbmpcPlanner();

/// CB-MPC's low level for `inst` with one guide path per robot (planGuides); both must
/// outlive it. Plans single robots only (CB-MPC does not merge).
std::unique_ptr<LowLevel> makeCbmpcLowLevel(const Instance &inst, const std::vector<std::optional<GuidePath>> &guides,
                                            double effortWeight = kDefaultEffortWeight);

} // namespace karc
