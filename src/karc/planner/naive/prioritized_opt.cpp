// `prioritized-opt`: robots in priority order, each by the free-time trajectory
// optimiser (K-ARC paper Eq. 2) warm-started from its kinematic guide path, with the
// trajectories of the robots before it as moving keep-outs (engine/optimize/prioritized).
// A finished robot stays at its goal, so a robot may only arrive there once every
// earlier robot has passed that spot; prioritizedOptimize's timed warm starts see to that.
// Orders tried while time remains: index order, reverse, then seeded shuffles.
#include "karc/planner/naive/prioritized_opt.hpp"

#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/planner/budget.hpp"
#include "karc/util/deadline.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace karc {

namespace {

class PrioritizedOptPlanner final : public Planner {
public:
  std::string name() const override { return "prioritized-opt"; }

  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const Stopwatch clock;
    const RunBudget budget;
    const Deadline deadline = budget.run(opts.timeLimit, opts.cancel);
    const int n = static_cast<int>(inst.robots.size());
    PlanResult res;
    const auto guides = planGuides(inst, opts.seed, budget.guides(deadline, opts.timeLimit), opts.threads);
    const double guideTime = clock.seconds();
    reportProgress(opts, guideTime, "guides", 0.0, "guides planned");
    PrioritizedProblem p;
    p.env = &inst.env;
    p.beta = opts.effortWeight;
    bool haveGuides = true;
    for (int i = 0; i < n; ++i) {
      p.robots.push_back(queryOf(inst, i));
      if (!guides[static_cast<size_t>(i)]) {
        haveGuides = false;
        break;
      }
      p.warm.push_back(guides[static_cast<size_t>(i)]->states);
      p.steps.push_back(stepsForWarmStart(*inst.robots[static_cast<size_t>(i)].model, p.warm.back().size()));
    }
    int attempts = 0, optimizations = 0;
    std::string lastStatus = haveGuides ? "" : "no guide path";
    std::mt19937 rng(opts.seed);
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    while (haveGuides && !deadline.expired()) {
      if (attempts == 1)
        std::reverse(order.begin(), order.end());
      else if (attempts > 1)
        std::shuffle(order.begin(), order.end(), rng);
      ++attempts;
      p.order = order;
      p.deadline = deadline;
      PrioritizedResult r = prioritizedOptimize(p);
      optimizations += r.optimizations;
      lastStatus = r.status;
      if (!r.success && attempts <= 3)
        res.stats["first_failures"].push_back(r.status);
      reportProgress(opts, clock.seconds(), "order", r.success ? 1.0 : -1.0,
                     "order " + std::to_string(attempts) + ": " + (r.success ? "solved" : r.status));
      if (r.success) {
        res.solution.result = std::move(r.trajs);
        res.solution.solved = true;
        break;
      }
    }
    res.stats["phases"] = {{"guide", guideTime}, {"optimize", clock.seconds() - guideTime}};
    res.stats["orders_tried"] = attempts;
    res.stats["optimizations"] = optimizations;
    if (!res.solution.solved)
      res.stats["failure"] = lastStatus;
    finalizeResult(inst, name(), clock.seconds(), res);
    return res;
  }
};

} // namespace

std::unique_ptr<Planner> makePrioritizedOptPlanner() { return std::make_unique<PrioritizedOptPlanner>(); }

} // namespace karc
