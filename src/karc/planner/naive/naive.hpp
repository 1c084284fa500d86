// The naive kinodynamic RRT adaptations to several robots (K-ARC paper, baselines):
// `decoupled-rrt` (prioritised: one robot at a time among the earlier ones' trajectories)
// and `composite-rrt` (one RRT in the product of all robots' state spaces).
#pragma once

#include "karc/planner/planner.hpp"

#include <memory>

namespace karc {

std::unique_ptr<Planner> makeDecoupledRrtPlanner();
std::unique_ptr<Planner> makeCompositeRrtPlanner();

} // namespace karc
