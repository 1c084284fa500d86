// The list of planners `karc plan --planner NAME` knows. Each planner file provides a
// factory; adding a planner adds one line here.
#include "karc/check/checker.hpp"
#include "karc/planner/cbmpc/cbmpc.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/karc/karc.hpp"
#include "karc/planner/kcbs/kcbs.hpp"
#include "karc/planner/naive/naive.hpp"
#include "karc/planner/naive/prioritized_opt.hpp"
#include "karc/planner/planner.hpp"

#include <functional>
#include <map>

namespace karc {

namespace {
using Factory = std::function<std::unique_ptr<Planner>()>;
const std::map<std::string, Factory> &factories() {
  static const std::map<std::string, Factory> f = {
      {"karc", [] { return makeKarcPlanner(); }},
      {"kcbs", makeKcbsPlanner},
      {"cbmpc", makeCbmpcPlanner},
      {"prioritized-opt", makePrioritizedOptPlanner},
      {"decoupled-rrt", makeDecoupledRrtPlanner},
      {"composite-rrt", makeCompositeRrtPlanner},
  };
  return f;
}
} // namespace

std::unique_ptr<Planner> makePlanner(const std::string &name) {
  auto it = factories().find(name);
  return it == factories().end() ? nullptr : it->second();
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> n;
  for (const auto &[k, v] : factories())
    n.push_back(k);
  return n;
}

void finalizeResult(const Instance &inst, const std::string &planner, double runtime, PlanResult &res) {
  Solution &sol = res.solution;
  sol.planner = planner;
  sol.updateCost();
  bool valid = false;
  if (sol.result.size() == inst.robots.size()) {
    const CheckReport rep = checkSolution(inst, sol);
    valid = rep.valid();
    if (!valid && !rep.violations.empty())
      res.stats["checker_first_violation"] = describe(rep.violations.front());
    res.stats["checker_violations"] = rep.violations.size();
  }
  sol.solved = sol.solved && valid;
  res.stats["planner"] = planner;
  res.stats["solved"] = sol.solved;
  res.stats["runtime"] = runtime;
  res.stats["cost"] = sol.cost;
  res.stats["makespan"] = sol.makespan;
  res.stats["straight_line"] = straightLineBound(inst);
}

} // namespace karc
