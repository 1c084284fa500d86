// dynobench's robots as they are (issue 14): a single-robot plan for each new model, a
// db-CBS hetero instance and a mixed team, all planned by K-ARC and judged by the checker
// with the real footprints (boxes, the car's trailer).
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/planner.hpp"

#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace karc {
namespace {

namespace fs = std::filesystem;

void expectSolved(const Instance &inst) {
  test::expectAccepted(inst, test::planWith("karc", inst, test::planOptions()));
}

Instance single(const std::string &robot, const std::string &env = "min: [0, 0]\n  max: [5, 5]") {
  return parseInstance("environment:\n  " + env +
                           "\n  obstacles:\n    - {type: box, center: [2.5, 2.5], size: [0.5, 0.5]}\nrobots:\n" + robot,
                       "single.yaml");
}

TEST(DynobenchModels, CarWithTrailerAlone) {
  expectSolved(
      single("  - {type: car_first_order_with_1_trailers_0, start: [1, 1.5, 0, 0], goal: [4, 3.5, 0.5, 0.5]}\n"));
}

TEST(DynobenchModels, CarWithTrailerTurnsAroundOnArcs) {
  // Facing away from its goal, a block in the way: the car's guide turns on arcs of its
  // turning radius (engine/guide/car_guide), the answer passes the checker and is the
  // same at one and two threads.
  const Instance inst = single("  - {type: car_first_order_with_1_trailers_0, start: [1.5, 2.5, 3.14159, 3.14159], "
                               "goal: [4, 2.5, 0, 0]}\n");
  const PlanResult two = test::planWith("karc", inst, test::planOptions());
  test::expectAccepted(inst, two);
  const PlanResult one = test::planWith("karc", inst, test::planOptions(120, 1, 1));
  ASSERT_TRUE(one.solution.solved);
  ASSERT_EQ(one.solution.result.size(), 1u);
  EXPECT_EQ(one.solution.result[0].states, two.solution.result[0].states);
}

TEST(DynobenchModels, BoxUnicycleAlone) {
  expectSolved(single("  - {type: unicycle_first_order_0, start: [1, 1, 0], goal: [4, 4, 1.5]}\n"));
}

TEST(DynobenchModels, SingleIntegratorAlone) {
  expectSolved(single("  - {type: single_integrator, start: [1, 1], goal: [4, 4]}\n"));
}

TEST(DynobenchModels, DoubleIntegrator3dAlone) {
  expectSolved(parseInstance("environment:\n  min: [0, 0, 0]\n  max: [4, 4, 2]\n  obstacles:\n"
                             "    - {type: box, center: [2, 2, 1], size: [0.6, 0.6, 2]}\n"
                             "robots:\n  - {type: integrator2_3d_v0, start: [0.5, 0.5, 1, 0, 0, 0], goal: [3.5, 3.5, "
                             "1.2, 0, 0, 0]}\n",
                             "drone.yaml"));
}

TEST(DynobenchModels, DbcbsHeteroSwap) {
  // A box unicycle and a car with its trailer swap places (db-CBS swap2_hetero).
  expectSolved(loadInstance((fs::path(KARC_DATA_DIR) / "instances" / "dbcbs" / "swap2_hetero.yaml").string()));
}

// Two cars with trailers, a double integrator and a box unicycle (db-CBS
// gen_p10_n4_0_hetero): unsolved while robot-robot separation used each robot's covering
// disc (0.66 m for the car and its trailer); with cover discs on both sides it is solved.
TEST(DynobenchModels, DbcbsHeteroCarsTrailersIntegratorAndUnicycle) {
  expectSolved(loadInstance((fs::path(KARC_DATA_DIR) / "instances" / "dbcbs" / "gen_p10_n4_0_hetero.yaml").string()));
}

// Corridors 0.5 m wide: narrower than the 0.56 m covering disc of the 0.5 x 0.25 m box, so
// K-ARC found no guide path before its planners kept the box's cover discs clear.
TEST(DynobenchModels, DbcbsAtGoalThroughACorridorNarrowerThanTheCoveringDisc) {
  const Instance inst = test::dbcbsInstance("at_goal_unicycle");
  const PlanResult r = test::planWith("karc", inst, test::planOptions());
  KARC_SKIP_UNSOLVED_IF_SANITIZED(r);
  test::expectAccepted(inst, r);
}

TEST(DynobenchModels, DbcbsAlcoveThroughACorridorNarrowerThanTheCoveringDisc) {
  const Instance inst = test::dbcbsInstance("alcove_unicycle");
  const PlanResult r = test::planWith("karc", inst, test::planOptions());
  KARC_SKIP_UNSOLVED_IF_SANITIZED(r);
  test::expectAccepted(inst, r);
}

TEST(DynobenchModels, MixedTeam) {
  expectSolved(loadInstance((fs::path(KARC_DATA_DIR) / "instances" / "karc" / "mixed_team.yaml").string()));
}

} // namespace
} // namespace karc
