// `prioritized-opt`: the naive prioritised adaptation of the trajectory optimiser.
#pragma once

#include "karc/planner/planner.hpp"

#include <memory>

namespace karc {

std::unique_ptr<Planner> makePrioritizedOptPlanner();

} // namespace karc
