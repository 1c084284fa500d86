// prioritized-opt on real instances, every answer judged by the checker.
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

void expectSolved(const Instance &inst) {
  auto planner = makePlanner("prioritized-opt");
  ASSERT_NE(planner, nullptr);
  PlanOptions o;
  o.timeLimit = 120;
  o.seed = 1;
  const PlanResult r = planner->solve(inst, o);
  ASSERT_TRUE(r.solution.solved) << r.stats.dump();
  EXPECT_TRUE(checkSolution(inst, r.solution).valid());
  EXPECT_GE(r.stats["orders_tried"].get<int>(), 1);
}

TEST(PrioritizedOpt, SolvesDbcbsSwap2) {
  expectSolved(loadInstance(std::string(KARC_DATA_DIR) + "/instances/dbcbs/swap2_unicycle_sphere.yaml"));
}

TEST(PrioritizedOpt, SolvesOpenCross4) { expectSolved(makeScenario("open-cross", 4, "unicycle1")); }

} // namespace
} // namespace karc
