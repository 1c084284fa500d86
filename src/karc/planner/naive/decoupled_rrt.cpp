// `decoupled-rrt`: prioritised planning (Erdmann & Lozano-Perez 1987) with the kinodynamic
// RRT of engine/kinorrt. Robots are planned one by one in priority order, each alone among
// the earlier robots' trajectories as moving keep-outs. A finished robot stays at its goal,
// so it may only end there when no earlier robot passes that spot later (goalMustStayFree):
// the classic trap of prioritised planning, and the reason for retrying other orders (the
// robot that failed goes first) while time remains, each attempt with half the time left.
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/planner/naive/naive.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

namespace karc {

namespace {

class DecoupledRrt final : public Planner {
public:
  std::string name() const override { return "decoupled-rrt"; }
  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const Stopwatch clock;
    const Deadline deadline(opts.timeLimit, opts.cancel);
    const size_t n = inst.robots.size();
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::set<std::vector<int>> tried;
    std::mt19937 shuffler(opts.seed);
    PlanResult res;
    int iterations = 0, attempts = 0;
    double rrtSeconds = 0.0;
    while (!deadline.expired()) {
      tried.insert(order);
      // Half of what is left per attempt, so that other orders still get a chance.
      const Deadline attempt = deadline.sub(deadline.remaining() / 2);
      std::vector<Trajectory> trajs(n);
      std::vector<Motion> keepOuts;
      int failed = -1;
      for (size_t k = 0; k < n && failed < 0; ++k) {
        const int i = order[k];
        KinoRrtProblem p;
        p.env = &inst.env;
        p.robots = {queryOf(inst, i)};
        p.keepOuts = keepOuts;
        p.goalMustStayFree = true;
        p.seed = opts.seed + 7919u * static_cast<unsigned>(attempts) + 104729u * static_cast<unsigned>(i);
        // An equal share of the attempt's time left for each robot still to plan.
        p.deadline = attempt.sub(attempt.remaining() / static_cast<double>(n - k));
        const KinoRrtResult r = planKinoRrt(p);
        iterations += r.iterations;
        rrtSeconds += r.seconds;
        if (!r.success) {
          failed = i;
          break;
        }
        trajs[static_cast<size_t>(i)] = r.trajs.front();
        keepOuts.push_back(motionOf(inst.robots[static_cast<size_t>(i)], trajs[static_cast<size_t>(i)]));
      }
      ++attempts;
      const std::string line = name() + ": attempt " + std::to_string(attempts) +
                               (failed < 0 ? " solved" : " failed at robot " + std::to_string(failed));
      logLine(LogLevel::Info, line);
      reportProgress(opts, clock.seconds(), "attempt", failed < 0 ? 1.0 : -1.0, line);
      if (failed < 0) {
        res.solution.solved = true;
        res.solution.result = std::move(trajs);
        break;
      }
      // The robot that failed goes first; a shuffle when that order was tried already.
      std::vector<int> next{failed};
      for (int i : order)
        if (i != failed)
          next.push_back(i);
      for (int s = 0; s < 20 && tried.count(next); ++s)
        std::shuffle(next.begin(), next.end(), shuffler);
      order = std::move(next);
    }
    res.stats["iterations"] = iterations;
    res.stats["attempts"] = attempts;
    res.stats["order"] = order;
    res.stats["phases"] = {{"rrt", rrtSeconds}};
    finalizeResult(inst, name(), clock.seconds(), res);
    return res;
  }
};

} // namespace

std::unique_ptr<Planner> makeDecoupledRrtPlanner() { return std::make_unique<DecoupledRrt>(); }

} // namespace karc
