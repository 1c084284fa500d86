// SolveSubProblem: Algorithm 2 (Sec. IV-C) of M. Qin, I. Solis, J. Motes, M. Morales and
// N. M. Amato, "K-ARC: Adaptive Robot Coordination for Multi-Robot Kinodynamic Planning".
// A conflict's robots over one window, solved by the solver hierarchy (hierarchy.hpp)
// and, when every level fails, adapted: widened by the previous and the next segment.
#pragma once

#include "karc/planner/karc/run.hpp"

#include <set>

namespace karc {

/// Alg. 2 for the robots of `group` in window `w` (their conflict at `time`): grows the
/// group by the robots standing in its goal regions, tries the hierarchy, adapts while
/// time remains. On success the members' trajectories are spliced into `w` (which may
/// have been widened) and the window is padded again; false at the time limit.
bool solveSubproblem(KarcRun &run, Window &w, std::set<int> group, double time);

/// Robots outside `group` whose window end is too close to a member's goal region for the
/// member to stop there: nearer than r_a + r_c + extra minus half the member's tolerance.
std::set<int> goalBlockers(const KarcRun &run, const Window &w, const std::set<int> &group, double extra);

/// True when the group's goal regions cannot all be reached without overlapping each
/// other or a robot outside the group that stands at its window end (every robot holds
/// its end state until the window is over, so such a subproblem has no solution).
bool goalsClash(const KarcRun &run, const Window &w, const std::set<int> &group);

} // namespace karc
