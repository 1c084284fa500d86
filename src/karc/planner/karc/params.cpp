#include "karc/planner/karc/params.hpp"

#include <algorithm>
#include <charconv>

namespace karc {

namespace {

/// Shortest text that reads back to the same double.
std::string num(double v) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

} // namespace

double KarcParams::localTolerance(double goalTolerance) const {
  return std::min(localToleranceFactor * goalTolerance, maxLocalTolerance);
}

double KarcParams::prioritizedSeconds(size_t k, double scale) const {
  return prioritizedBudget * (1.0 + prioritizedPerRobot * static_cast<double>(k)) * scale;
}

std::vector<std::pair<std::string, std::string>> KarcParams::list() const {
  return {
      {"reserve", num(budget.reserve)},
      {"minimum_run", num(budget.minimum)},
      {"guide_share", num(budget.guideShare)},
      {"guide_minimum", num(budget.guideMinimum)},
      {"segment_length", num(segmentLength)},
      {"max_segments", std::to_string(maxSegments)},
      {"local_tolerance_factor", num(localToleranceFactor)},
      {"max_local_tolerance", num(maxLocalTolerance)},
      {"subgoal_gap", num(subgoalGap)},
      {"subgoal_path_gap", num(subgoalPathGap)},
      {"optimize_budget", num(optimizeBudget)},
      {"retry_step_factor", std::to_string(retryStepFactor)},
      {"rrt_budget", num(rrtBudget)},
      {"stretch_retry", num(stretchRetry)},
      {"merge_span", num(mergeSpan)},
      {"max_group_with_blockers", std::to_string(maxGroupWithBlockers)},
      {"max_blocker_rounds", std::to_string(maxBlockerRounds)},
      {"group_guide_budget", num(groupGuideBudget)},
      {"prioritized_budget", num(prioritizedBudget)},
      {"prioritized_per_robot", num(prioritizedPerRobot)},
      {"decoupled_per_robot", num(decoupledPerRobot)},
      {"composite_per_robot", num(compositePerRobot)},
      {"scale_growth", num(scaleGrowth)},
      {"order_batch", std::to_string(orderBatch)},
      {"max_permuted_group", std::to_string(maxPermutedGroup)},
      {"max_orders", std::to_string(maxOrders)},
      {"rrt_seed_salt", std::to_string(rrtSeedSalt)},
      {"robot_seed_salt", std::to_string(robotSeedSalt)},
      {"subproblem_seed_salt", std::to_string(subproblemSeedSalt)},
  };
}

} // namespace karc
