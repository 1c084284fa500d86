// PlanOptions::cancel: a cancelled run returns (as at its time limit, here 600 s, which the
// test would otherwise wait for) with an answer the checker agrees with.
#include "karc/check/checker.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <atomic>

namespace karc {
namespace {

TEST(PlannerCancel, EveryPlannerStopsWhenCancelled) {
  const Instance inst = makeScenario("open-cross", 8);
  std::atomic<bool> cancel{true};
  PlanOptions opts;
  opts.timeLimit = 600;
  opts.seed = 1;
  opts.cancel = &cancel;
  for (const std::string &name : plannerNames()) {
    const PlanResult r = makePlanner(name)->solve(inst, opts);
    EXPECT_FALSE(r.solution.solved) << name;
    EXPECT_EQ(r.solution.solved, checkSolution(inst, r.solution).valid()) << name;
  }
}

} // namespace
} // namespace karc
