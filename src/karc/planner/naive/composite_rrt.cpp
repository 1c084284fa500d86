// `composite-rrt`: one kinodynamic RRT (engine/kinorrt) in the product of all robots' state
// spaces, robot-robot clearance checked along every joint Euler step. Complete in the limit
// but the product space grows with every robot.
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/planner/naive/naive.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"

#include <sstream>

namespace karc {

namespace {

class CompositeRrt final : public Planner {
public:
  std::string name() const override { return "composite-rrt"; }
  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const Stopwatch clock;
    KinoRrtProblem p;
    p.env = &inst.env;
    for (size_t i = 0; i < inst.robots.size(); ++i)
      p.robots.push_back(queryOf(inst, static_cast<int>(i)));
    p.seed = opts.seed;
    p.deadline = Deadline(opts.timeLimit, opts.cancel);
    const KinoRrtResult r = planKinoRrt(p);
    if (logEnabled(LogLevel::Info)) {
      std::ostringstream line;
      line << name() << ": " << (r.success ? "solved" : "no solution") << " after " << r.iterations << " iterations, "
           << r.seconds << " s";
      logLine(LogLevel::Info, line.str());
    }
    PlanResult res;
    res.solution.solved = r.success;
    res.solution.result = r.trajs;
    res.stats["iterations"] = r.iterations;
    res.stats["phases"] = {{"rrt", r.seconds}};
    finalizeResult(inst, name(), clock.seconds(), res);
    return res;
  }
};

} // namespace

std::unique_ptr<Planner> makeCompositeRrtPlanner() { return std::make_unique<CompositeRrt>(); }

} // namespace karc
