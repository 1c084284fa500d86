// A kinematic guide path: one robot's footprint path from start to goal, ignoring dynamics
// and the other robots, timed at its cruise speed (engine/guide plans them). Planners
// warm-start from it, and a planner that planned them hands them on (PlanResult::guides)
// so that the anytime improvement does not plan them again.
#pragma once

#include "karc/model/model.hpp"

#include <vector>

namespace karc {

struct GuidePath {
  std::vector<Vec> states;   ///< model states, one per step, states.front() == start
  std::vector<double> times; ///< time of each state (step dt, last step may be shorter)
  double length = 0.0;       ///< geometric length of the footprint path
  int dim = 2;               ///< workspace dimension (the position is states[k].head(dim))
  /// Footprint centre along the path.
  std::vector<Eigen::Vector3d> positions() const {
    std::vector<Eigen::Vector3d> out;
    out.reserve(states.size());
    for (const auto &x : states) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      p.head(dim) = x.head(dim);
      out.push_back(p);
    }
    return out;
  }
};

} // namespace karc
