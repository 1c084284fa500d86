#include "karc/planner/karc/stats.hpp"

#include <algorithm>
#include <numeric>

namespace karc {

KarcStats::KarcStats(std::vector<std::string> levels)
    : levelNames(std::move(levels)), solvedBy(levelNames.size(), 0), levelBudgetsReached(levelNames.size(), 0) {}

void KarcStats::solved(int level, int adaptations) {
  ++solvedBy.at(static_cast<size_t>(level));
  ++solvedAfter[std::min(static_cast<size_t>(std::max(adaptations, 0)), kAdaptBins - 1)];
}

nlohmann::json KarcStats::toJson() const {
  nlohmann::json s;
  s["segments"] = segments;
  s["subgoals_moved"] = subgoalsMoved;
  if (guidesCoordinated >= 0)
    s["guides_coordinated"] = guidesCoordinated;
  s["threads"] = threads;
  s["conflicts_found"] = conflicts.load();
  s["subproblems_attempted"] = subproblems.load();
  s["solved_by"] = nlohmann::json::object();
  for (size_t l = 0; l < levelNames.size(); ++l)
    s["solved_by"][levelNames[l]] = solvedBy[l];
  s["conflicts_resolved"] = std::accumulate(solvedBy.begin(), solvedBy.end(), 0);
  s["adaptations"] = adaptations.load();
  s["solved_after_adaptations"] = solvedAfter;
  s["optimizations"] = optimizations.load();
  s["timed_warm_starts"] = timedWarmStarts.load();
  s["holds"] = holds.load();
  s["brakes"] = brakes.load();
  s["rrt_trajectories_shortened"] = shortened.load();
  s["fixed_duration_resolves"] = resolves.load();
  s["budgets_reached"] = {{"optimize", optimizeBudgetsReached.load()}, {"single_rrt", rrtBudgetsReached.load()}};
  for (size_t l = 0; l < levelNames.size(); ++l)
    s["budgets_reached"][levelNames[l]] = levelBudgetsReached[l];
  s["phases"] = phases;
  if (!failure.empty())
    s["failure"] = failure;
  return s;
}

} // namespace karc
