// Anytime improvement of a valid plan, after any planner (docs/improve.md). A round first
// cuts waits out of the plan where the others allow (waits.hpp), then every robot's
// whole trajectory is re-optimised by the free-time optimiser (engine/optimize) with all
// other robots' trajectories as moving keep-outs, warm-started from its current
// trajectory sampled at equal times, and robots far slower than their guide path allows
// are also planned again from it (timed corridor, then the optimiser); a change is kept
// only when the checker accepts the plan with it and the robot's duration, hence the
// cost, falls. Rounds optimise every robot against the same plan (in parallel) and accept
// in index order, so the answer does not depend on the thread count. After the rounds, the
// robot that arrives last is raised to plan first (raise.hpp) and the rounds run again on
// that plan, kept when the makespan falls and the cost does not rise.
#pragma once

#include "karc/planner/planner.hpp"
#include "karc/util/deadline.hpp"

#include <nlohmann/json.hpp>
#include <vector>

namespace karc {

struct ImproveOptions {
  double effortWeight = kDefaultEffortWeight; ///< the optimiser's beta
  int maxRounds = 8;                          ///< rounds over all robots; stops early when one changes nothing
  int threads = 0;                            ///< 0: all cores
  unsigned seed = 0;                          ///< guide paths of robots planned again
  /// Robot i's guide path as planGuides plans it with `seed` (PlanResult::guides), one a
  /// robot: used as they are; empty: each robot's planned here on first use (1 s each).
  std::vector<GuidePath> guides;
  Deadline deadline = Deadline::never();
  double clockOffset = 0.0; ///< added to the times of costOverTime (time already spent planning)
};

struct ImproveStats {
  int rounds = 0, attempts = 0, accepted = 0;
  int replanned = 0;     ///< accepted changes that planned a robot again from its guide
  int waitsCut = 0;      ///< waits cut out at the start of the rounds (cutWaits)
  int raiseAttempts = 0; ///< priority raises of the makespan robot tried (raise.hpp)
  int raised = 0;        ///< of those, kept (the makespan fell, the cost did not rise)
  /// (seconds since planning began, cost) after the first plan and after every round.
  std::vector<std::pair<double, double>> costOverTime;
};

/// Improves `sol` (valid for `inst`) in place; it stays valid and its cost never rises.
ImproveStats improveSolution(const Instance &inst, Solution &sol, const ImproveOptions &opts);

/// planner.solve(inst, opts), then, when solved and opts.improveRounds > 0, improveSolution
/// within what is left of opts.timeLimit. Stats gain `first_solution` ({runtime, cost,
/// makespan}: the planner's answer), `cost_over_time` ([{t, cost}]) and `improve`
/// ({rounds, attempts, accepted, runtime}); `runtime`, `cost` and `makespan` are then the
/// final plan's.
PlanResult planAndImprove(Planner &planner, const Instance &inst, const PlanOptions &opts);

} // namespace karc
