// K-ARC: Kinodynamic Adaptive Robot Coordination (the K-ARC paper, Algorithms 1 and 2).
#pragma once

#include "karc/planner/planner.hpp"

#include <memory>

namespace karc {

std::unique_ptr<Planner> makeKarcPlanner();

} // namespace karc
