#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/planner.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

/// Four unicycles crossing in the middle of an open square, each starting on another's goal line.
const char *kCross = R"(
environment:
  min: [0, 0]
  max: [6, 6]
  obstacles: []
robots:
  - type: unicycle1
    start: [1, 3, 0]
    goal: [5, 3, 0]
  - type: unicycle1
    start: [5, 3, 3.141592653589793]
    goal: [1, 3, 3.141592653589793]
  - type: unicycle1
    start: [3, 1, 1.5707963267948966]
    goal: [3, 5, 1.5707963267948966]
  - type: unicycle1
    start: [3, 5, -1.5707963267948966]
    goal: [3, 1, -1.5707963267948966]
)";

void expectSolves(const std::string &planner, const Instance &inst, unsigned seed) {
  auto p = makePlanner(planner);
  ASSERT_TRUE(p);
  PlanOptions opts;
  opts.timeLimit = 300; // generous: the result must not depend on the machine's speed
  opts.seed = seed;
  const PlanResult a = p->solve(inst, opts);
  ASSERT_TRUE(a.solution.solved) << a.stats.dump();
  const CheckReport rep = checkSolution(inst, a.solution);
  for (const auto &v : rep.violations)
    ADD_FAILURE() << describe(v);
  EXPECT_EQ(a.stats["planner"], planner);
  EXPECT_GT(a.stats["iterations"].get<int>(), 0);
  EXPECT_TRUE(a.stats["phases"].contains("rrt"));
  EXPECT_NEAR(a.solution.cost, rep.cost, 1e-9);
  // Same seed, same answer.
  const PlanResult b = p->solve(inst, opts);
  ASSERT_TRUE(b.solution.solved);
  ASSERT_EQ(b.solution.result.size(), a.solution.result.size());
  for (size_t i = 0; i < a.solution.result.size(); ++i)
    EXPECT_EQ(b.solution.result[i].actions, a.solution.result[i].actions) << "robot " << i;
}

const Instance &swap2() {
  static const Instance inst = loadInstance(KARC_DATA_DIR "/instances/dbcbs/swap2_unicycle_sphere.yaml");
  return inst;
}

const Instance &cross4() {
  static const Instance inst = parseInstance(kCross, "cross4");
  return inst;
}

TEST(DecoupledRrt, SolvesSwap2) { expectSolves("decoupled-rrt", swap2(), 1); }
TEST(DecoupledRrt, SolvesOpenCross4) { expectSolves("decoupled-rrt", cross4(), 1); }
TEST(CompositeRrt, SolvesSwap2) { expectSolves("composite-rrt", swap2(), 1); }
TEST(CompositeRrt, SolvesOpenCross4) { expectSolves("composite-rrt", cross4(), 1); }

TEST(NaiveRrt, Registered) {
  const auto names = plannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "decoupled-rrt"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "composite-rrt"), names.end());
}

} // namespace
} // namespace karc
