// The multi-robot planner interface: every planner (K-ARC, the naive ones, the
// baselines) takes an instance and options and returns a checked solution plus stats.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/plan.hpp"

#include <memory>
#include <string>
#include <vector>

namespace karc {

class Planner {
public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual PlanResult solve(const Instance &inst, const PlanOptions &opts) = 0;
};

/// The planner of that name, or nullptr.
std::unique_ptr<Planner> makePlanner(const std::string &name);
std::vector<std::string> plannerNames();

/// Fill solution.planner/cost/makespan, run the checker and set solution.solved
/// accordingly; stats gets runtime, solved, cost, makespan and the checker's verdict.
/// Every planner calls this on its answer before returning it.
void finalizeResult(const Instance &inst, const std::string &planner, double runtime, PlanResult &res);

} // namespace karc
