// OMPL's RRT-Connect (Kuffner & LaValle 2000) as the guide searches run it: with a local
// seed, so that concurrent planners are deterministic, and ended by a deadline or by an
// iteration count, whichever comes first (joint_path.cpp, car_guide.cpp).
#pragma once

#include "karc/util/deadline.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <cstdint>

namespace karc::guide {

class SeededRrtConnect : public ompl::geometric::RRTConnect {
public:
  SeededRrtConnect(const ompl::base::SpaceInformationPtr &si, std::uint_fast32_t seed)
      : ompl::geometric::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }

  /// solve() until `deadline` or after maxIterations iterations (0: no limit). RRT-Connect
  /// asks its termination condition about once per iteration, so the count is the same on
  /// every run, however busy the machine.
  void solveWithin(const Deadline &deadline, int maxIterations) {
    int asked = 0;
    solve(ompl::base::PlannerTerminationCondition([&deadline, &asked, maxIterations] {
      return deadline.expired() || (maxIterations > 0 && asked++ >= maxIterations);
    }));
  }
};

} // namespace karc::guide
