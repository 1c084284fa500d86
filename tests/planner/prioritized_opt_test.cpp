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

// Dense traffic: the 64-robot open cross (lanes 1 m apart, every robot through the centre
// at once), its first 48 robots. The first order (by index) plans each among all before it;
// with four safety passes at 0.1 m, robot 42's solves met a keep-out no row held,
// 0.003-0.06 m too close, pass after pass, and that order failed. The wide passes hold them.
TEST(PrioritizedOpt, DenseTrafficNeedsTheWideSafetyPasses) {
  Instance inst = makeScenario("open-cross", 64, "unicycle1");
  inst.robots.resize(48);
  PlanOptions o = test::planOptions(300, 1, 1);
  o.improveRounds = 0;
  const PlanResult r = test::planWith("prioritized-opt", inst, o);
  test::expectAccepted(inst, r, {"orders_tried"});
  EXPECT_EQ(r.stats.value("orders_tried", 0), 1);
}

} // namespace
} // namespace karc
