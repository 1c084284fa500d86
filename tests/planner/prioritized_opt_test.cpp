// prioritized-opt on real instances, every answer judged by the checker.
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

void expectSolved(const Instance &inst) {
  const PlanResult r = test::planWith("prioritized-opt", inst, test::planOptions(120, 1, 0));
  test::expectAccepted(inst, r, {"orders_tried"});
  EXPECT_GE(r.stats.value("orders_tried", 0), 1);
}

TEST(PrioritizedOpt, SolvesDbcbsSwap2) {
  expectSolved(loadInstance(std::string(KARC_DATA_DIR) + "/instances/dbcbs/swap2_unicycle_sphere.yaml"));
}

TEST(PrioritizedOpt, SolvesOpenCross4) { expectSolved(makeScenario("open-cross", 4, "unicycle1")); }

} // namespace
} // namespace karc
