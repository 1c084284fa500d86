#include "karc/planner/free_flow.hpp"

#include "karc/planner/improve/improve.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <optional>

namespace karc {

nlohmann::json freeFlow(const Instance &inst, const std::string &planner, const PlanOptions &opts) {
  const Stopwatch clock;
  const int n = static_cast<int>(inst.robots.size());
  std::vector<std::optional<double>> durations(static_cast<size_t>(n));
  PlanOptions alone = opts;
  alone.threads = 1;
  parallelFor(n, resolveThreads(opts.threads), [&](int i) {
    Instance one = inst;
    one.robots = {inst.robots[static_cast<size_t>(i)]};
    one.name = inst.name + "_robot" + std::to_string(i);
    const auto p = makePlanner(planner);
    const PlanResult r = planAndImprove(*p, one, alone);
    if (r.solution.solved)
      durations[static_cast<size_t>(i)] = r.solution.cost;
  });
  nlohmann::json j;
  int solved = 0;
  double cost = 0.0, makespan = 0.0;
  j["durations"] = nlohmann::json::array();
  for (const auto &d : durations) {
    j["durations"].push_back(d ? nlohmann::json(*d) : nlohmann::json(nullptr));
    if (d) {
      ++solved;
      cost += *d;
      makespan = std::max(makespan, *d);
    }
  }
  j["solved"] = solved;
  j["cost"] = cost;
  j["makespan"] = makespan;
  j["runtime"] = clock.seconds();
  return j;
}

nlohmann::json straightLineBound(const Instance &inst) {
  double cost = 0.0, makespan = 0.0;
  for (const auto &r : inst.robots) {
    // The checker accepts a goal within the tolerance: no plan is faster than this.
    const double gap = (r.model->position(r.goal) - r.model->position(r.start)).norm() - inst.goalTolerance;
    const double t = std::max(0.0, gap) / r.model->maxSpeed();
    cost += t;
    makespan = std::max(makespan, t);
  }
  return {{"cost", cost}, {"makespan", makespan}};
}

} // namespace karc
