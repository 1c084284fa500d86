// The static part of the timed corridor search (engine/guide/corridor.cpp): the grid cells
// it may enter (inside the workspace, clear of the obstacles, near the reference path) and
// each one's distance in moves to the goal region, the keep-outs ignored.
#pragma once

#include "karc/engine/guide/cell_clock.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace karc::corridor {

/// The search's grid: cell c is the point origin + cell * c.
struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 0.05;
  Eigen::Vector3d at(const Eigen::Vector3i &c) const { return origin + cell * c.cast<double>(); }
};

/// Moves from every cell of the corridor to the goal region (breadth-first from the goal
/// cells over `moves`, up to maxSteps or the deadline), keyed by pack(): an exact heuristic
/// for the static part, and cells it does not reach are never entered. A cell belongs to
/// the corridor when it is inside `env`, farther than `clearance` from every obstacle and
/// within `width` of the polyline `path`. Where the start (grid.origin) or the goal is nearer
/// an obstacle than `clearance` (a box robot whose cover disc overlaps it), cells near it
/// need less: the room there plus half their distance from it, up to `clearance`.
std::unordered_map<std::int64_t, int> staticDistances(const Environment &env, const Grid &grid, const GoalRegion &goal,
                                                      const std::vector<Eigen::Vector3d> &path, double width,
                                                      double clearance, const std::vector<Eigen::Vector3i> &moves,
                                                      int maxSteps, const Deadline &deadline);

} // namespace karc::corridor
