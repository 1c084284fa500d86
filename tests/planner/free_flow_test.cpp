// Free flow and the straight-line bound: the yardsticks every plan is reported against.
#include "karc/check/checker.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

// A robot alone on a 10 m lane of the 32-robot open cross at 0.5 m/s: at least 19.6 s (it
// may stop 0.2 m short), and K-ARC's plan, three segments with stops, within 1.2 times that.
TEST(FreeFlow, RobotAloneDrivesNearItsSpeedLimit) {
  Instance inst = makeScenario("open-cross", 32, "unicycle1");
  inst.robots.resize(1);
  PlanOptions o;
  o.seed = 1;
  o.timeLimit = 120;
  const nlohmann::json ff = freeFlow(inst, "karc", o);
  ASSERT_EQ(ff["solved"], 1) << ff.dump();
  const double minimum = (10.0 - inst.goalTolerance) / 0.5;
  EXPECT_GE(ff["cost"].get<double>(), minimum - 1e-6);
  EXPECT_LE(ff["cost"].get<double>(), 1.2 * minimum);
}

TEST(FreeFlow, EachRobotAloneWithTheSameOptions) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  PlanOptions o;
  o.seed = 3;
  o.timeLimit = 120;
  o.threads = 2;
  const nlohmann::json ff = freeFlow(inst, "karc", o);
  ASSERT_EQ(ff["solved"], 4) << ff.dump();
  double sum = 0.0, longest = 0.0;
  for (int i = 0; i < 4; ++i) {
    Instance one = inst;
    one.robots = {inst.robots[static_cast<size_t>(i)]};
    PlanOptions alone = o;
    alone.threads = 1;
    const PlanResult r = planAndImprove(*makePlanner("karc"), one, alone); // improvement included
    ASSERT_TRUE(r.solution.solved);
    EXPECT_DOUBLE_EQ(ff["durations"][static_cast<size_t>(i)].get<double>(), r.solution.cost);
    sum += r.solution.cost;
    longest = std::max(longest, r.solution.cost);
  }
  EXPECT_DOUBLE_EQ(ff["cost"].get<double>(), sum);
  EXPECT_DOUBLE_EQ(ff["makespan"].get<double>(), longest);
  const nlohmann::json sl = straightLineBound(inst);
  EXPECT_DOUBLE_EQ(sl["makespan"].get<double>(), (4.0 - inst.goalTolerance) / 0.5);
  EXPECT_DOUBLE_EQ(sl["cost"].get<double>(), 4 * (4.0 - inst.goalTolerance) / 0.5);
  EXPECT_LE(sl["cost"].get<double>(), sum);
}

} // namespace
} // namespace karc
