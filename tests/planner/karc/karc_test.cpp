// K-ARC end to end: real scenarios, every answer judged by the checker.
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include "build_kind.hpp"
#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

PlanResult plan(const Instance &inst, unsigned seed = 1, int threads = 2, int segments = 0) {
  PlanOptions o = test::planOptions(300, seed, threads);
  o.segments = segments;
  return test::planWith("karc", inst, o);
}

void expectSolved(const Instance &inst, const PlanResult &r) { test::expectAccepted(inst, r); }

TEST(Karc, OpenCross2) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  expectSolved(inst, plan(inst));
}

TEST(Karc, OpenCross4) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult r = plan(inst);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["conflicts_found"].get<int>(), 1);
}

// Sixteen robots through one crossing: the subproblems are solved by the prioritised
// level with timed corridor warm starts (engine/guide/corridor) in a few seconds.
TEST(Karc, OpenCross16) {
  const Instance inst = makeScenario("open-cross", 16, "unicycle1");
  const PlanResult r = plan(inst);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["solved_by"]["prioritized-opt"].get<int>(), 1);
  // The first solution is construction's; step 8 only ever lowers the cost after it.
  const double first = r.stats["first_solution_time"].get<double>();
  EXPECT_GT(first, 0.0);
  EXPECT_LE(first, r.stats["runtime"].get<double>());
  const auto &curve = r.stats["cost_over_time"];
  ASSERT_GE(curve.size(), 1u);
  EXPECT_DOUBLE_EQ(curve[0]["t"].get<double>(), first);
  EXPECT_DOUBLE_EQ(curve[0]["cost"].get<double>(), r.stats["first_solution"]["cost"].get<double>());
  for (size_t k = 1; k < curve.size(); ++k) {
    EXPECT_GE(curve[k]["t"].get<double>(), curve[k - 1]["t"].get<double>());
    EXPECT_LT(curve[k]["cost"].get<double>(), curve[k - 1]["cost"].get<double>());
  }
  EXPECT_NEAR(curve.back()["cost"].get<double>(), r.solution.cost, 1e-6);
}

TEST(Karc, OpenCross4SecondOrderUnicycle) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle2");
  expectSolved(inst, plan(inst));
}

// Pocket 4 (docs/scenarios.md): two queues of two meet head-on in a 1 m corridor with two
// side pockets. The first conflict's two robots cannot be solved among the other two (one
// of them would have to let its own queue's robot pass); the group grows to all four once
// the window spans the whole problem, and the give-way level parks one queue in the
// pockets while the other passes.
TEST(Karc, Pocket4ByGivingWay) {
  const Instance inst = makeScenario("pocket", 4, "unicycle1");
  const PlanResult r = plan(inst);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["solved_by"]["give-way"].get<int>(), 1);
}

// Maze 2 (docs/scenarios.md): the two robots cross a maze of 1 m corridors from opposite
// bays, along corridors they share, judged by the checker.
TEST(Karc, Maze2) {
  const Instance inst = makeScenario("maze", 2, "unicycle1");
  expectSolved(inst, plan(inst));
}

// Maze 6: a conflict no other level solves goes to the routes level, whose search over the
// whole workspace finds the members blocked at their window's sub-goals; the window is
// widened to the whole problem at once, where timed routes solve it, at any thread count.
TEST(Karc, Maze6ByTimedRoutes) {
  const Instance inst = makeScenario("maze", 6, "unicycle1");
  const PlanResult r = plan(inst);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["solved_by"]["routes"].get<int>(), 1);
  // The same answer with one thread, as promised while no wall-clock budget decides
  // (docs/karc.md, "Determinism"): in a sanitizer build, 5-10 times slower, the routes
  // level's safety bound can.
  const PlanResult one = plan(inst, 1, 1);
  ASSERT_TRUE(one.solution.solved);
  const auto onWork = [](const PlanResult &p) {
    for (const auto &[step, n] : p.stats["budgets_reached"].items())
      if (n.get<int>() != 0)
        return false;
    return true;
  };
  if (test::kSanitized && !(onWork(r) && onWork(one)))
    GTEST_SKIP() << "a wall-clock budget was reached under the sanitizer's slowdown";
  EXPECT_TRUE(onWork(r) && onWork(one));
  EXPECT_TRUE(solutionToYaml(one.solution) == solutionToYaml(r.solution))
      << "cost " << one.solution.cost << " vs " << r.solution.cost;
}

TEST(Karc, ClutteredCross4) {
  const Instance inst = makeScenario("cluttered-cross", 4, "unicycle1");
  expectSolved(inst, plan(inst));
}

// Shortening RRT-level answers (on by default) and --shorten-rrt=false: both plans valid,
// nothing shortened without it. (Each member only gets shorter, but the plan's later
// conflicts change, so the cost can rise: docs/results.md.)
TEST(Karc, ShortenRrtKeepsThePlanValid) {
  const Instance inst = makeScenario("cluttered-cross", 8, "unicycle1");
  // Seed 2: RRT levels solve some of its subproblems (seed 1: the prioritised level solves
  // all). Which ones depends on wall-clock budgets on a loaded machine, so that shortening
  // itself is asserted by KarcHierarchy.ShortenMembersKeepsAnRrtAnswerValidAndShortensIt.
  const PlanResult shortened = plan(inst, 2);
  PlanOptions o = test::planOptions(300, 2, 2);
  o.shortenRrt = false;
  const PlanResult plain = test::planWith("karc", inst, o);
  expectSolved(inst, plain);
  expectSolved(inst, shortened);
  EXPECT_EQ(plain.stats["rrt_trajectories_shortened"].get<int>(), 0);
  const auto &by = shortened.stats["solved_by"];
  EXPECT_LE(shortened.stats["rrt_trajectories_shortened"].get<int>(),
            8 * (by["decoupled-rrt"].get<int>() + by["composite-rrt"].get<int>()));
}

TEST(Karc, QuadrotorSwap2) {
  const Instance inst = makeScenario("quadrotor-cross", 2, "quadrotor");
  expectSolved(inst, plan(inst));
}

// Two robots swap through a corridor too narrow to pass in. Cut into three segments,
// the first ends with both robots inside the corridor; the second segment's subproblem
// (pass each other inside it) has no solution, so K-ARC must widen it (Alg. 2 line 10).
TEST(Karc, CorridorSwapNeedsAdaptation) {
  const Instance inst = parseInstance(R"(
environment:
  min: [0, 0]
  max: [7, 3]
  obstacles:
    - {type: box, center: [3.5, 0.5], size: [3, 1]}
    - {type: box, center: [3.5, 2.5], size: [3, 1]}
robots:
  - {type: unicycle1, start: [0.8, 1.5, 0], goal: [6.2, 1.5, 0]}
  - {type: unicycle1, start: [6.2, 1.5, 3.14159], goal: [0.8, 1.5, 3.14159]}
)",
                                      "corridor");
  const PlanResult r = plan(inst, 1, 2, 3);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["adaptations"].get<int>(), 1);
}

TEST(Karc, SameSeedSameAnswerWithOneAndTwoThreads) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult a = plan(inst, 7, 1);
  const PlanResult b = plan(inst, 7, 2);
  ASSERT_TRUE(a.solution.solved);
  ASSERT_TRUE(b.solution.solved);
  EXPECT_TRUE(solutionToYaml(a.solution) == solutionToYaml(b.solution))
      << "cost " << a.solution.cost << " vs " << b.solution.cost;
}

// Three windows: robots that reach their sub-goals early are padded with holds, which
// the assembled plan loses again where nobody needs them (docs/karc.md, "Waits cut"); the
// cut is serial, so the answer is the same at any thread count.
TEST(Karc, WindowWaitsAreCutTheSameAtAnyThreadCount) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult a = plan(inst, 1, 1, 3);
  const PlanResult b = plan(inst, 1, 2, 3);
  expectSolved(inst, a);
  EXPECT_GE(a.stats["holds"].get<int>(), 1);
  EXPECT_GE(a.stats["waits_cut"].get<int>(), 1);
  EXPECT_GT(a.stats["wait_saved"].get<double>(), 0.0);
  ASSERT_TRUE(b.solution.solved);
  EXPECT_TRUE(solutionToYaml(a.solution) == solutionToYaml(b.solution))
      << "cost " << a.solution.cost << " vs " << b.solution.cost;
}

// The paper's two design choices (docs/karc.md, "Coordinated guides", "Segments by
// time"), alone and together: every plan accepted by the checker, the same at any thread
// count. gen_p10_n4_1_unicycle_sphere's guides differ in length, so its cuts by time are
// not its cuts by count.
TEST(Karc, CoordinatedGuidesAndSegmentsByTime) {
  for (const char *name : {"open-cross-4", "cluttered-cross-4", "gen_p10_n4_1_unicycle_sphere"}) {
    const Instance inst = name[0] == 'g'                ? test::dbcbsInstance(name)
                          : std::string(name)[0] == 'o' ? makeScenario("open-cross", 4, "unicycle1")
                                                        : makeScenario("cluttered-cross", 4, "unicycle1");
    for (const auto &[guides, by] :
         {std::pair{"coordinated", "count"}, {"independent", "time"}, {"coordinated", "time"}}) {
      SCOPED_TRACE(std::string(name) + " --guides " + guides + " --segment-by " + by);
      PlanOptions o = test::planOptions(300, 1, 2);
      o.guides = guides;
      o.segmentBy = by;
      o.segments = 2;
      const PlanResult r = test::planWith("karc", inst, o);
      expectSolved(inst, r);
      EXPECT_EQ(r.stats.contains("guides_coordinated"), std::string(guides) == "coordinated");
      o.threads = 1;
      const PlanResult one = test::planWith("karc", inst, o);
      ASSERT_TRUE(one.solution.solved);
      EXPECT_TRUE(solutionToYaml(one.solution) == solutionToYaml(r.solution));
    }
  }
}

} // namespace
} // namespace karc
