// The wall-clock budget of a planner run, shared by the planners that plan guide paths
// first (K-ARC and prioritized-opt).
#pragma once

#include "karc/util/deadline.hpp"

#include <algorithm>

namespace karc {

struct RunBudget {
  /// Seconds kept back from the time limit for the final check and writing the answer;
  /// [0, 1]. 0.25 s: the checker on the 64-robot cross takes well under that.
  double reserve = 0.25;
  /// The least a run gets (s), whatever the time limit; > 0.
  double minimum = 0.05;
  /// Guide paths get this share of the time limit (0, 1], but at least guideMinimum s:
  /// all robots' guides are planned in parallel and each normally takes well under a
  /// second; the budget only matters when a guide is hard to find (narrow passages).
  double guideShare = 0.2;
  double guideMinimum = 2.0;

  /// The run's deadline, from now; `cancel` as in PlanOptions.
  Deadline run(double timeLimit, const std::atomic<bool> *cancel = nullptr) const {
    return Deadline(std::max(minimum, timeLimit - reserve), cancel);
  }
  /// The guide paths' deadline within the run's.
  Deadline guides(const Deadline &run, double timeLimit) const {
    return run.sub(std::max(guideMinimum, guideShare * timeLimit));
  }
};

} // namespace karc
