// One robot's query: what its trajectory must satisfy on its own (the unit every engine
// plans for and the checker judges).
#pragma once

#include "karc/core/instance.hpp"

namespace karc {

struct RobotQuery {
  const Model *model = nullptr;
  double radius = 0.0; ///< the disc planners keep clear (covers the footprint)
  Vec start, goal;
  double goalTolerance = 0.2;
  Footprint footprint; ///< what the checker tests; none: the disc of `radius`

  Footprint shape() const { return footprint.parts.empty() ? Footprint::disc(radius) : footprint; }
};

/// Robot `robot` of the instance: its model, radius, start, goal, the goal tolerance and footprint.
RobotQuery queryOf(const Instance &inst, int robot);

} // namespace karc
