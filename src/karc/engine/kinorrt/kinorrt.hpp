// Kinodynamic RRT with OMPL's control module (LaValle & Kuffner 2001): the robot model
// as StatePropagator applying explicit Euler steps of exactly dt = 0.1 s, a goal region
// with the problem's tolerance, a validity checker for workspace and obstacles, and
// time-indexed moving obstacles (other robots' fixed trajectories). With several robots
// it plans in the product of their state spaces with inter-robot clearance checked
// between steps too (the "composite" / naive coupled adaptation).
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/query.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <vector>

namespace karc {

struct KinoRrtProblem {
  const Environment *env = nullptr;
  std::vector<RobotQuery> robots; ///< one: single robot; several: composite
  double t0 = 0.0;                ///< absolute time of the starts
  std::vector<Motion> keepOuts;   ///< moving obstacles in absolute time
  /// When set, a robot may only end at its goal if no keep-out passes within clearance of that spot
  /// at any later time (a finished robot stays where it is).
  bool goalMustStayFree = true;
  /// When set (and every robot's model has Model::brakeControl), robots end at rest, so that
  /// they can hold their last state: a state in the goal region counts only if braking from
  /// it in straight lines stays valid and ends in the goal region; the braking steps are
  /// appended to the trajectories.
  bool restAtEnd = false;
  unsigned seed = 0;
  Deadline deadline = Deadline(10.0);
};

struct KinoRrtResult {
  bool success = false;
  std::vector<Trajectory> trajs; ///< one per robot, each passing checkTrajectory
  int iterations = 0;
  double seconds = 0.0;
};

KinoRrtResult planKinoRrt(const KinoRrtProblem &problem);

} // namespace karc
