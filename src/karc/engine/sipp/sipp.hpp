// Safe-Interval Path Planning (Phillips & Likhachev, "SIPP: Safe Interval Path Planning
// for Dynamic Environments", ICRA 2011) on a kinodynamic roadmap (engine/sipp/roadmap.hpp):
// A* over (vertex, safe interval) states with the arrival time as cost, waiting by holding
// still where the model can, against keep-outs that are discs/spheres over time intervals
// (the constraints a K-CBS high level imposes), a box footprint by the discs of its cover
// (two boxes side by side are no conflict where their covering discs would be one).
// Departure times are exact: the set of departure times at which an edge's
// piecewise-linear motion overlaps a keep-out is a union of intervals computed in closed
// form per Euler step, so the earliest collision-free departure needs no discretisation
// of time.
#pragma once

#include "karc/engine/sipp/safe_intervals.hpp"
#include "karc/util/deadline.hpp"

#include <string>
#include <vector>

namespace karc {

struct SippProblem {
  const Environment *env = nullptr;
  const Roadmap *roadmap = nullptr;
  /// q.start must be a roadmap vertex (Model::distance <= 1e-9); goals are the vertices
  /// within q.goalTolerance of q.goal.
  RobotQuery query;
  double t0 = 0.0; ///< absolute time of the start
  std::vector<KeepOut> keepOuts;
  /// Longest chain of edges through vertices where the robot cannot wait, followed as one
  /// edge. A tree has no cycles, so a kinodynamic RRT tree of a second-order robot (at rest
  /// only at its root) is searched with no practical limit.
  size_t maxChain = 32;
  /// When given, per roadmap vertex a lower bound on the time from it to a goal vertex
  /// (timeToGoal: the drive along roadmap edges ignoring the keep-outs), +infinity where
  /// no goal vertex can be reached, so the search never enters those vertices; the A*
  /// heuristic is then the larger of it and the straight-line bound. Without it, the
  /// straight-line bound alone: the search enters every branch of a tree that points
  /// towards the goal, whether or not it leads there.
  const std::vector<double> *timeToGoal = nullptr;
  Deadline deadline = Deadline(10.0);
};

/// Shortest driving time along the roadmap's edges from every vertex to a goal vertex of `q`
/// (Model::distance to q.goal within q.goalTolerance), ignoring keep-outs and waits, by a
/// backward Dijkstra search: admissible and consistent for planSipp (SippProblem::timeToGoal);
/// +infinity where no goal vertex is reachable.
std::vector<double> timeToGoal(const Roadmap &roadmap, const RobotQuery &q);

struct SippResult {
  bool success = false;
  /// From the start vertex to a goal vertex; passes checkTrajectory(env, query, traj, 0, t0)
  /// and keepOutViolated(...) == -1.
  Trajectory traj;
  double arrival = 0.0; ///< absolute time the robot reaches its goal vertex (t0 + traj.duration())
  int goalVertex = -1;
  int expansions = 0;
  double seconds = 0.0;
  /// "solved", "no path", "start not on the roadmap", "start blocked", "deadline", or
  /// "verification failed: ..." (a bug: the search's result did not pass the checker)
  std::string status;
};

/// Earliest arrival at a goal vertex whose safe interval is unbounded (a finished robot
/// stays where it is). The robot waits only at vertices where Model::holdControl exists;
/// through the others it drives on, so the search treats chains of edges through them (up
/// to SippProblem::maxChain edges) as single edges. Deterministic.
SippResult planSipp(const SippProblem &problem);

} // namespace karc
