// The optimiser's pruned clearance constraints (optimizer.cpp): which (knot, obstacle) and
// (knot, keep-out) rows the NLP carries, chosen where a trajectory comes close, and
// strengthened where the exact check finds a keep-out closer than the knots saw.
#pragma once

#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <map>
#include <tuple>
#include <vector>

namespace karc::detail {

/// What the row choice knows of the problem, and the rows already chosen.
struct RowContext {
  RowContext(const OptimizeProblem &problem, const Model &m) : p(problem), model(m) {}
  const OptimizeProblem &p;
  const Model &model;
  int T = 0, n = 0, m = 0, wd = 0;
  double vmax = 0.0;
  double obstacleClearance = 0.0; ///< sd(p_k) required at knots (a disc footprint)
  /// Discs covering a footprint that is not one disc, and the sd(q_k) each needs at knots.
  std::vector<FootprintPart> discs;
  std::vector<double> discClearance;
  std::vector<double> keepOutSpeed; ///< max speed of each keep-out motion
  std::vector<Motion> motions;      ///< keep-outs as the NLP sees them
  /// Rows already present, (kind, knot, source, sub) -> index in obstacleRows/clearanceRows.
  std::map<std::tuple<int, int, int, int>, size_t> present;
  /// Obstacles equal to an earlier one: their rows would repeat its rows.
  std::vector<bool> duplicate;
};

/// Per obstacle, whether it equals an earlier one (its rows would repeat that one's).
std::vector<bool> duplicateObstacles(const std::vector<Obstacle> &obs);

/// The fastest a keep-out motion moves between two of its knots.
double maxMotionSpeed(const Motion &m);

/// Adds every row the states xs come within `slack` of violating; keep-out times are matched
/// over step durations [dtLo, dtHi]. Returns the number added.
int addRows(RowContext &c, NlpSetup &s, const std::vector<Vec> &xs, double dtLo, double dtHi, double slack,
            int dilation);

/// A conflict with a moving keep-out between knots k and k+1 that the knot rows did not
/// prevent (the keep-out turned inside the step): ask both knots for the missing distance more.
int strengthen(RowContext &c, NlpSetup &s, int keepOut, double time, double distance, double dt);

} // namespace karc::detail
