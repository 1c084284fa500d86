// Timed guide among moving robots: space-time A* on a grid restricted to a corridor
// around a reference path (Silver's cooperative pathfinding, "Cooperative Pathfinding",
// AIIDE 2005, with waiting; restricted to a corridor like path-velocity decomposition,
// Kant & Zucker 1986, but free to step aside). Kinematic only: the result is a warm start
// for the trajectory optimiser that already keeps clear of the other robots in time, which
// a path with the right shape but the wrong timing does not give it.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/keep_out.hpp"
#include "karc/core/query.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <optional>
#include <string>
#include <vector>

namespace karc {

/// How a corridor search ended (CorridorResult::status).
enum class CorridorStatus {
  Solved,
  NoPath, ///< the corridor is exhausted
  /// the goal is farther than maxSteps moves, a keep-out passes every goal cell after
  /// the horizon, or the corridor is too large for the grid
  BeyondHorizon,
  GoalTaken, ///< another robot stays in the goal region for good
  Deadline,  ///< the deadline or the expansion limit stopped the search
};
/// "solved", "no path", "no path: the goal is beyond the search horizon", "goal occupied for ever", "deadline".
const char *statusName(CorridorStatus s);

/// Default clearance beyond the radii (CorridorProblem::margin).
inline constexpr double kCorridorMargin = 0.05;

struct CorridorProblem {
  const Environment *env = nullptr;
  RobotQuery query;                  ///< model, radius (passRadius of the footprint), start and goal are used
  std::vector<Eigen::Vector3d> path; ///< reference path of the footprint centre, start to goal
  double t0 = 0.0;                   ///< absolute time of the start
  double dt = kMaxStepDuration;      ///< time step of the result
  std::vector<Motion> keepOuts;      ///< other robots (stay at their last position afterwards)
  /// Keep-outs only during their own time span, gone before and after (CBS constraints).
  std::vector<Motion> passing;
  double margin = kCorridorMargin; ///< clearance beyond the radii, covers motion between steps
  /// Clearance beyond the radii in the goal region, where the robot comes to rest: the
  /// optimiser's own margin, so that a goal it can reach is not called taken.
  double restMargin = kKeepOutMargin;
  double width = 0.8; ///< the corridor: points this close to the path
  int maxSteps = 600; ///< horizon in steps
  /// A unicycle (Model::turnsOnTheSpot) moves along its heading only: a move in another
  /// direction first waits for it to turn on the spot at its turn rate. Slower to search
  /// (a state per heading), but a warm start its dynamics can follow.
  bool timeTurns = false;
  Deadline deadline = Deadline::never();
};

struct CorridorResult {
  bool success = false;
  /// One model state per step (moving states with the finite-difference velocity where the
  /// model has velocities): front() is query.start; back() is in the goal region (within
  /// max(2 cells, goalTolerance / 2), at most 16 cells, of the goal position), with the
  /// goal's other components, at a spot that stays clear of every keep-out by restMargin
  /// from then on.
  std::vector<Vec> states;
  int expansions = 0;
  CorridorStatus status = CorridorStatus::NoPath;
  /// Where a search that found no path got, for people (empty otherwise): no static path in
  /// the corridor, or how near the goal it came and until when the start stayed clear.
  std::string detail;
};

/// Earliest-arrival timed path on a grid of cell v dt / 2, v = min(maxSpeed, 2 cruiseSpeed),
/// with moves of up to two cells (Euclidean) or waiting per step; cells inside the
/// corridor, the workspace and clear of obstacles; clear of every keep-out at the end and
/// half way through every step. Deterministic. A car-like robot (Model::minTurningRadius()
/// > 0, planar) gets the timing of a curve it can drive instead (planCarCorridor,
/// car_corridor.hpp), the grid's path only where that finds none. See docs/engines.md.
CorridorResult planCorridor(const CorridorProblem &p);

/// The states with `substeps` - 1 more linearly in between each two (angles the short way,
/// Model::difference): a search result on a clock `substeps` times finer.
std::vector<Vec> refineSteps(const Model &model, const std::vector<Vec> &states, int substeps);

/// Searches timed for the optimiser (its warm starts, routes, coordinated guides) move this
/// many of its steps (kMaxStepDuration) at a time: a coarser grid in space and time, 8 times
/// fewer search states for the same corridor.
inline constexpr int kCorridorSubsteps = 2;

/// Robot q's search along the positions of `states` from time t0, one move every
/// kCorridorSubsteps optimiser steps, among `keepOuts` as the optimiser sees them (their
/// cover discs, discMotions); the corridor, the horizon and the deadline are the caller's.
CorridorProblem corridorAlong(const Environment &env, const RobotQuery &q, const std::vector<Vec> &states, double t0,
                              const std::vector<Motion> &keepOuts);

/// planCorridor on a problem of corridorAlong, its states on the optimiser's clock
/// (refineSteps); nullopt, and the search's status in `why` (its statusName and detail in
/// `what`, when given), when it finds none.
std::optional<std::vector<Vec>> timedStates(const CorridorProblem &p, CorridorStatus &why, std::string *what = nullptr);

} // namespace karc
