// K-ARC's synchronous windows (docs/karc.md, "Time: synchronous windows"): every robot
// starts a window at the same instant t0 from the state it reached; the window lasts as
// long as its slowest robot.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/instance.hpp"

#include <set>
#include <vector>

namespace karc {

/// One window: segments s..e (0-based, inclusive), every robot from start[i] at time t0.
struct Window {
  int s = 0, e = 0;
  double t0 = 0.0;
  std::vector<Vec> start;
  std::vector<Trajectory> traj;
  /// Robots whose conflict at `time` was resolved together.
  struct Resolution {
    std::set<int> robots;
    double time;
  };
  std::vector<Resolution> groups;

  /// The longest robot trajectory of the window.
  double duration() const;
  /// Every robot's motion over the window, from t0.
  std::vector<Motion> motions(const Instance &inst) const;
};

/// A trajectory that stays at x (no steps).
Trajectory standing(const Vec &x);

} // namespace karc
