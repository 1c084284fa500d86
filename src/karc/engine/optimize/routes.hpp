// Timed routes: prioritised planning of whole trips through tight spaces. Each robot, in a
// priority order, is timed along its guide by the corridor search over the whole workspace
// (engine/guide/corridor: it may back into a side corridor or a pocket and wait there while
// the robots before it pass), then optimised along that timed route piece by piece on the
// route's clock as a receding horizon, the robots before it as moving keep-outs. A robot for which either finds
// nothing goes first in the next order (Silver's cooperative pathfinding with the priority
// raise of Bennewitz, Burgard and Thrun's prioritised path planning, RAS 2002). Unlike the
// prioritised level (prioritized.hpp) nothing bounds a trip's length: a piece is at most
// RouteProblem::pieceSteps steps, so that one IPOPT problem stays small.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/query.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <optional>
#include <string>
#include <vector>

namespace karc {

struct RouteProblem {
  const Environment *env = nullptr;
  std::vector<RobotQuery> robots;     ///< each from its start to its goal region
  std::vector<std::vector<Vec>> warm; ///< each robot's guide states, from its start
  double t0 = 0.0;                    ///< absolute start time of every robot
  std::vector<Motion> keepOuts;       ///< fixed trajectories of other robots
  double beta = 1.0;                  ///< the optimiser's effort weight
  bool restAtEnd = false;             ///< every robot ends at rest
  /// Optimiser steps a piece of a route keeps (fixed dt, kMaxStepDuration); it is
  /// optimised half as far again; >= 8.
  int pieceSteps = 200;
  /// Longest trip in optimiser steps (the corridor search's horizon is half of it); >= 8.
  int maxSteps = 3000;
  /// Priority orders tried: the index order, then each with the robot that failed the one
  /// before raised to the front, until the first robot fails or a raised one fails
  /// again; >= 1.
  int maxOrders = 4;
  Deadline deadline = Deadline::never();
};

struct RouteResult {
  bool success = false;
  std::vector<Trajectory> trajs; ///< per robot, in the problem's robot order
  std::vector<int> order;        ///< the last order tried
  int orders = 0;                ///< orders tried
  int optimizations = 0;         ///< optimiser runs (pieces)
  int searches = 0;              ///< corridor searches
  std::string status;            ///< why the last order failed, for people
  /// Every order failed on a robot for which the search over the whole workspace found no
  /// timed route (no path, its goal region taken, or beyond the horizon), not on the
  /// optimiser: where the robots start and must end, not how, is what stops them.
  bool blocked = false;
};

/// Plans every robot of `p` along a timed route (header comment); deterministic.
RouteResult planRoutes(const RouteProblem &p);

/// One robot's optimisation along a timed route (followRoute).
struct FollowedRoute {
  std::optional<Trajectory> traj; ///< nullopt: a piece failed, see status
  std::string status;
  int optimizations = 0;
};

/// Robot q's timed `route` (one state per kMaxStepDuration from `t0`, front() its start)
/// optimised piece by piece among `keepOuts` as a receding horizon: each piece from where
/// the last one ended, `pieceSteps` steps kept and optimised half as far again, the last
/// one to the goal region (at rest with `restAtEnd`), so that no IPOPT problem is longer
/// than 1.5 pieces whatever the route's length. Also used by the prioritised level for
/// timed warm starts too long for one problem (prioritized.hpp).
FollowedRoute followRoute(const Environment &env, const RobotQuery &q, const std::vector<Vec> &route,
                          const std::vector<Motion> &keepOuts, double t0, int pieceSteps, double beta, bool restAtEnd,
                          const Deadline &deadline);

} // namespace karc
