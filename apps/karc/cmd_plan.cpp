// karc plan INSTANCE --planner NAME ...: plan, check, write the solution and stats.
// Exit 0 solved (checker accepted), 1 not solved within the limits, 2 bad input (outputs
// are checked before planning), 3 an output that could not be written after all.
#include "commands.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/planner/planner.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"

#include <algorithm>
#include <iostream>
#include <memory>

namespace karc::cli {

void addPlanCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::string instance, output, stats, planner = "karc";
    PlanOptions plan;
    int verbose = 0;
    bool freeFlow = false;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("plan", "Plan trajectories for every robot of an instance");
  sub->add_option("instance", o->instance, "problem file (YAML)")->required();
  std::string names;
  for (const auto &n : plannerNames())
    names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--planner", o->planner, "planner: " + names)->capture_default_str();
  sub->add_option("--time-limit", o->plan.timeLimit, "wall-clock limit in seconds")
      ->capture_default_str()
      ->check(numberIn(0.001, 1e7));
  sub->add_option("--seed", o->plan.seed, "random seed")->capture_default_str();
  sub->add_option("--threads", o->plan.threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(integerIn(0, 1024));
  sub->add_option("--segments", o->plan.segments, "K-ARC path segments m (0: default)")->check(integerIn(0, 10000));
  sub->add_option("--guides", o->plan.guides,
                  "K-ARC guide paths: independent (each robot alone) or coordinated (then timed among the others)")
      ->capture_default_str()
      ->check(CLI::IsMember({"independent", "coordinated"}));
  sub->add_option("--segment-by", o->plan.segmentBy,
                  "K-ARC segments: count (m pieces of equal length) or time (m pieces of equal duration)")
      ->capture_default_str()
      ->check(CLI::IsMember({"count", "time"}));
  sub->add_option("--kcbs-low-level", o->plan.kcbsLowLevel,
                  "K-CBS low level: sipp (kept RRT trees queried with SIPP) or rrt (a new RRT per replan)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sipp", "rrt"}));
  sub->add_option("--merge-bound", o->plan.mergeBound,
                  "K-CBS: plan a pair as one composite robot after this many conflicts between them (0: never)")
      ->capture_default_str()
      ->check(integerIn(0, 1000000));
  sub->add_option("--focal", o->plan.focal,
                  "K-CBS, CB-MPC: expand, among the nodes of cost at most W times the least, the one with the fewest "
                  "conflicts (1: plain best-first)")
      ->capture_default_str()
      ->check(numberIn(1.0, 100.0));
  sub->add_option("--effort-weight", o->plan.effortWeight,
                  "optimiser effort weight beta: 0 plans for time alone, larger is smoother and slower")
      ->capture_default_str()
      ->check(numberIn(0.0, 100.0));
  sub->add_option("--improve", o->plan.improveRounds,
                  "rounds of anytime improvement after the first solution (0: none), within the time limit")
      ->capture_default_str()
      ->check(integerIn(0, 100));
  sub->add_flag(
         "--shorten-rrt", o->plan.shortenRrt,
         "K-ARC: re-optimise subproblem answers of the RRT levels before splicing (on; --shorten-rrt=false: off)")
      ->capture_default_str();
  sub->add_flag("--replan-slowest", o->plan.replanSlowest,
                "K-ARC: plan the slowest robots of the assembled plan again among the others (on; "
                "--replan-slowest=false: off)")
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "solution file to write (YAML)")->required();
  sub->add_option("--stats", o->stats, "statistics file to write (JSON)");
  sub->add_flag("--free-flow", o->freeFlow,
                "also plan every robot alone with the same options; stats free_flow and the ratios to it");
  sub->add_flag("-v,--verbose", o->verbose, "progress on stderr (-vv: and details)");
  sub->callback([o, &run] {
    run = [o] {
      setLogLevel(o->verbose >= 2 ? LogLevel::Debug : o->verbose == 1 ? LogLevel::Info : LogLevel::Warn);
      // --time-limit counts from here: reading a large file is part of the run.
      const Stopwatch clock;
      const Instance inst = loadInstance(o->instance);
      auto planner = makePlanner(o->planner);
      if (!planner)
        inputError("--planner", 0, "", "unknown planner '" + o->planner + "'");
      // Every output is checked before planning starts, so that no plan is lost to a bad path.
      if (sameFile(o->output, o->instance))
        inputError(o->output, 0, "--output", "is the instance file; choose another solution file");
      checkWritable(o->output, "--output");
      if (!o->stats.empty()) {
        if (sameFile(o->stats, o->instance))
          inputError(o->stats, 0, "--stats", "is the instance file; choose another statistics file");
        if (sameFile(o->stats, o->output))
          inputError(o->stats, 0, "--stats", "is the solution file (--output); choose another statistics file");
        checkWritable(o->stats, "--stats");
      }
      PlanOptions plan = o->plan;
      plan.timeLimit = std::max(1e-3, plan.timeLimit - clock.seconds());
      PlanResult res = planAndImprove(*planner, inst, plan);
      // The planner already checked its answer; check again here so that nothing
      // unchecked is ever written as solved.
      if (res.solution.solved && !checkSolution(inst, res.solution).valid())
        res.solution.solved = false;
      res.stats["solved"] = res.solution.solved;
      res.stats["wall_time"] = clock.seconds();
      std::cout << planner->name() << ": " << (res.solution.solved ? "solved" : "not solved") << " in "
                << clock.seconds() << " s";
      if (res.solution.solved)
        std::cout << ", cost " << res.solution.cost << ", makespan " << res.solution.makespan;
      if (o->freeFlow) {
        const LogLevel level = logLevel();
        setLogLevel(LogLevel::Warn); // the robots planned alone are not this plan's progress
        const nlohmann::json ff = freeFlow(inst, o->planner, o->plan);
        setLogLevel(level);
        res.stats["free_flow"] = ff;
        const double cost = ff["cost"], makespan = ff["makespan"];
        const bool all = ff["solved"] == inst.robots.size();
        std::cout << "; free flow" << (all ? "" : " (not every robot alone)") << ": cost " << cost << ", makespan "
                  << makespan;
        if (res.solution.solved && all && cost > 0.0) {
          res.stats["cost_vs_free_flow"] = res.solution.cost / cost;
          res.stats["makespan_vs_free_flow"] = res.solution.makespan / makespan;
          std::cout << " (x" << res.solution.cost / cost << ", x" << res.solution.makespan / makespan << ")";
        }
      }
      std::cout << "\n";
      int rc = res.solution.solved ? 0 : 1;
      if (res.solution.solved) {
        const SolutionSave saved = saveSolutionOrRescue(res.solution, o->output);
        if (!saved.saved) {
          std::cerr << "error: " << saved.error
                    << (saved.rescue.empty() ? "; the solution could not be saved elsewhere either"
                                             : "; the solution was saved to " + saved.rescue)
                    << "\n";
          rc = 3;
        }
      }
      if (!o->stats.empty()) {
        try {
          writeFileAtomic(o->stats, res.stats.dump(2) + "\n");
        } catch (const std::runtime_error &e) {
          std::cerr << "error: " << e.what() << "\n";
          rc = 3;
        }
      }
      return rc;
    };
  });
}

} // namespace karc::cli
