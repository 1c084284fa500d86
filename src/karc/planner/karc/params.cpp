#include "karc/planner/karc/params.hpp"

#include "karc/util/text.hpp"

#include <algorithm>

namespace karc {

double KarcParams::localTolerance(double goalTolerance) const {
  return std::min(localToleranceFactor * goalTolerance, maxLocalTolerance);
}

double KarcParams::prioritizedSeconds(size_t k, double scale) const {
  return prioritizedBudget * (1.0 + prioritizedPerRobot * static_cast<double>(k)) * scale;
}

std::vector<std::pair<std::string, std::string>> KarcParams::list() const {
  return {
      {"reserve", formatDouble(budget.reserve)},
      {"minimum_run", formatDouble(budget.minimum)},
      {"guide_share", formatDouble(budget.guideShare)},
      {"guide_minimum", formatDouble(budget.guideMinimum)},
      {"segment_length", formatDouble(segmentLength)},
      {"max_segments", std::to_string(maxSegments)},
      {"local_tolerance_factor", formatDouble(localToleranceFactor)},
      {"max_local_tolerance", formatDouble(maxLocalTolerance)},
      {"subgoal_gap", formatDouble(subgoalGap)},
      {"subgoal_path_gap", formatDouble(subgoalPathGap)},
      {"optimize_budget", formatDouble(optimizeBudget)},
      {"retry_step_factor", std::to_string(retryStepFactor)},
      {"rrt_budget", formatDouble(rrtBudget)},
      {"stretch_retry", formatDouble(stretchRetry)},
      {"merge_span", formatDouble(mergeSpan)},
      {"max_group_with_blockers", std::to_string(maxGroupWithBlockers)},
      {"max_blocker_rounds", std::to_string(maxBlockerRounds)},
      {"max_grown_group", std::to_string(maxGrownGroup)},
      {"group_guide_iterations", std::to_string(groupGuideIterations)},
      {"group_guide_budget", formatDouble(groupGuideBudget)},
      {"prioritized_budget", formatDouble(prioritizedBudget)},
      {"prioritized_per_robot", formatDouble(prioritizedPerRobot)},
      {"decoupled_extensions", std::to_string(decoupledExtensions)},
      {"composite_extensions", std::to_string(compositeExtensions)},
      {"decoupled_per_robot", formatDouble(decoupledPerRobot)},
      {"composite_per_robot", formatDouble(compositePerRobot)},
      {"scale_growth", formatDouble(scaleGrowth)},
      {"order_batch", std::to_string(orderBatch)},
      {"max_permuted_group", std::to_string(maxPermutedGroup)},
      {"max_orders", std::to_string(maxOrders)},
      {"max_give_way_group", std::to_string(maxGiveWayGroup)},
      {"route_orders", std::to_string(routeOrders)},
      {"route_piece_steps", std::to_string(routePieceSteps)},
      {"route_max_steps", std::to_string(routeMaxSteps)},
      {"routes_per_robot", formatDouble(routesPerRobot)},
      {"replan_ratio", formatDouble(replanRatio)},
      {"replan_passes", std::to_string(replanPasses)},
      {"replan_batch", std::to_string(replanBatch)},
      {"replan_active_distance", formatDouble(replanActiveDistance)},
      {"rrt_seed_salt", std::to_string(rrtSeedSalt)},
      {"robot_seed_salt", std::to_string(robotSeedSalt)},
      {"subproblem_seed_salt", std::to_string(subproblemSeedSalt)},
  };
}

} // namespace karc
