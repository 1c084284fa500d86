#include "karc/planner/free_flow.hpp"

#include "karc/planner/improve/improve.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <optional>

namespace karc {

Instance robotAlone(const Instance &inst, int i) {
  Instance one = inst;
  one.robots = {inst.robots[static_cast<size_t>(i)]};
  one.name = inst.name + ", robot " + std::to_string(i) + " alone";
  return one;
}

FreeFlowTotals freeFlowTotals(const std::vector<double> &durations) {
  FreeFlowTotals t;
  for (const double d : durations) {
    t.cost += d;
    t.makespan = std::max(t.makespan, d);
  }
  return t;
}

nlohmann::json freeFlow(const Instance &inst, const std::string &planner, const PlanOptions &opts) {
  const Stopwatch clock;
  const int n = static_cast<int>(inst.robots.size());
  std::vector<std::optional<double>> durations(static_cast<size_t>(n));
  PlanOptions alone = opts;
  alone.threads = 1;
  parallelFor(n, resolveThreads(opts.threads), [&](int i) {
    const auto p = makePlanner(planner);
    const PlanResult r = planAndImprove(*p, robotAlone(inst, i), alone);
    if (r.solution.solved)
      durations[static_cast<size_t>(i)] = r.solution.cost;
  });
  nlohmann::json j;
  std::vector<double> solved;
  j["durations"] = nlohmann::json::array();
  for (const auto &d : durations) {
    j["durations"].push_back(d ? nlohmann::json(*d) : nlohmann::json(nullptr));
    if (d)
      solved.push_back(*d);
  }
  const FreeFlowTotals t = freeFlowTotals(solved);
  j["solved"] = solved.size();
  j["cost"] = t.cost;
  j["makespan"] = t.makespan;
  j["runtime"] = clock.seconds();
  return j;
}

FreeFlowTotals straightLineTotals(const Instance &inst) {
  std::vector<double> times;
  for (const auto &r : inst.robots) {
    // The checker accepts a goal within the tolerance: no plan is faster than this.
    const double gap = (r.model->position(r.goal) - r.model->position(r.start)).norm() - inst.goalTolerance;
    times.push_back(std::max(0.0, gap) / r.model->maxSpeed());
  }
  return freeFlowTotals(times);
}

nlohmann::json straightLineBound(const Instance &inst) {
  const FreeFlowTotals t = straightLineTotals(inst);
  return {{"cost", t.cost}, {"makespan", t.makespan}};
}

} // namespace karc
