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
  /// Per cover disc: its radius grown by the sagitta of its arc in a step of dtMax, and a
  /// bound on the speed of its centre.
  std::vector<double> discRadius, discSpeed;
  std::vector<double> keepOutSpeed; ///< max speed of each keep-out motion
  /// Keep-outs as the NLP sees them: one disc motion per cover disc of each keep-out (discMotions).
  std::vector<Motion> motions;
  /// Rows already present, (kind, knot, source, sub, disc) -> index in obstacleRows/clearanceRows.
  std::map<std::tuple<int, int, int, int, int>, size_t> present;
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

/// The robot's own discs the keep-out rows are for: the footprint centre (-1) or each cover disc.
std::vector<int> ownDiscs(const RowContext &c);

/// A conflict of own disc `disc` with keep-out disc motion `keepOut` between knots k and
/// k+1 that the knot rows did not prevent (the keep-out turned inside the step): ask both
/// knots for the missing distance more.
int strengthen(RowContext &c, NlpSetup &s, int keepOut, int disc, double time, double distance, double dt);

} // namespace karc::detail
