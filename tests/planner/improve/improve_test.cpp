// Anytime improvement: never a worse or invalid plan than the first one, a fleet's
// makespan near free flow, the same answer at any thread count, on time, K-ARC's guides reused.
#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/scenario/scenarios.hpp"
#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace karc {
namespace {

PlanOptions options(unsigned seed, int threads = 2) {
  PlanOptions o;
  o.seed = seed;
  o.threads = threads;
  o.timeLimit = 300;
  return o;
}

struct Case {
  const char *scenario;
  int robots;
  const char *model;
  unsigned seed;
};

// Property over several scenarios and seeds: the improved plan is accepted by the checker
// and costs no more than the first one, and the recorded cost never rises.
TEST(Improve, NeverWorseNorInvalidThanTheFirstPlan) {
  for (const Case c : {Case{"open-cross", 4, "unicycle1", 1}, Case{"open-cross", 4, "unicycle1", 2},
                       Case{"open-cross", 4, "unicycle2", 1}, Case{"cluttered-cross", 4, "unicycle1", 1},
                       Case{"quadrotor-cross", 2, "quadrotor", 1}}) {
    SCOPED_TRACE(std::string(c.scenario) + " " + std::to_string(c.robots) + " " + c.model + " seed " +
                 std::to_string(c.seed));
    const Instance inst = makeScenario(c.scenario, c.robots, c.model);
    const PlanResult first = makePlanner("karc")->solve(inst, options(c.seed));
    ASSERT_TRUE(first.solution.solved);
    Solution sol = first.solution;
    ImproveOptions io;
    io.threads = 2;
    const ImproveStats st = improveSolution(inst, sol, io);
    const CheckReport rep = checkSolution(inst, sol);
    ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
    EXPECT_LE(sol.cost, first.solution.cost);
    EXPECT_NEAR(sol.cost, rep.cost, 1e-9);
    ASSERT_GE(st.costOverTime.size(), 2u);
    EXPECT_DOUBLE_EQ(st.costOverTime.front().second, first.solution.cost);
    for (size_t k = 1; k < st.costOverTime.size(); ++k) {
      EXPECT_LE(st.costOverTime[k].second, st.costOverTime[k - 1].second);
      EXPECT_GE(st.costOverTime[k].first, st.costOverTime[k - 1].first);
    }
    EXPECT_DOUBLE_EQ(st.costOverTime.back().second, sol.cost);
  }
}

// With the default options, improvement included (kDefaultImproveRounds).
TEST(Improve, OpenCross4MakespanWithinOneAndAHalfFreeFlow) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanOptions o = options(1);
  ASSERT_EQ(o.improveRounds, kDefaultImproveRounds);
  auto planner = makePlanner("karc");
  const PlanResult r = planAndImprove(*planner, inst, o);
  ASSERT_TRUE(r.solution.solved);
  ASSERT_TRUE(checkSolution(inst, r.solution).valid());
  const nlohmann::json ff = freeFlow(inst, "karc", o);
  ASSERT_EQ(ff["solved"], 4);
  EXPECT_LE(r.solution.makespan, 1.5 * ff["makespan"].get<double>()) << r.stats.dump();
  EXPECT_LE(r.stats["cost"].get<double>(), r.stats["first_solution"]["cost"].get<double>());
  EXPECT_GE(r.stats["cost_over_time"].size(), 2u);
  EXPECT_GE(r.stats["improve"]["accepted"].get<int>(), 1);
}

// The decoupled RRT's trajectories wander (2.5x their free flow here); planned again from
// their guides among the others (replan), they leave the loops the local re-optimisation
// keeps. Over two seeds at least one robot is replanned, and the plan stays valid.
TEST(Improve, ReplansRrtDetoursFromTheirGuides) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  int replanned = 0;
  for (unsigned seed : {2u, 3u}) {
    const PlanResult first = makePlanner("decoupled-rrt")->solve(inst, options(seed));
    ASSERT_TRUE(first.solution.solved);
    Solution sol = first.solution;
    ImproveOptions io;
    io.threads = 2;
    io.seed = seed;
    io.maxRounds = 2;
    const ImproveStats st = improveSolution(inst, sol, io);
    const CheckReport rep = checkSolution(inst, sol);
    ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
    EXPECT_LT(sol.cost, 0.7 * first.solution.cost) << "seed " << seed;
    replanned += st.replanned;
  }
  EXPECT_GE(replanned, 1);
}

// K-ARC hands its guide paths on (PlanResult::guides): the ones the improvement would plan
// itself (planGuides, same seeds), so the answer is the same with them or without; and it
// uses them as they are: made to look long, no robot counts as slow enough to plan again.
TEST(Improve, UsesThePlannersGuides) {
  const Instance inst = test::dbcbsInstance("gen_p10_n4_1_unicycle_sphere");
  const PlanResult first = makePlanner("karc")->solve(inst, options(1));
  ASSERT_TRUE(first.solution.solved);
  const auto planned = planGuides(inst, 1, Deadline(60.0), 2);
  ASSERT_EQ(first.guides.size(), inst.robots.size());
  for (size_t i = 0; i < planned.size(); ++i) {
    ASSERT_TRUE(planned[i]);
    EXPECT_EQ(first.guides[i].states, planned[i]->states) << "robot " << i;
  }
  ImproveOptions io;
  io.threads = 2;
  io.seed = 1;
  io.maxRounds = 2;
  Solution alone = first.solution, handed = first.solution, stretched = first.solution;
  const ImproveStats sa = improveSolution(inst, alone, io);
  ASSERT_GE(sa.replanned, 1);
  io.guides = first.guides;
  const ImproveStats sh = improveSolution(inst, handed, io);
  EXPECT_EQ(sh.replanned, sa.replanned);
  for (size_t i = 0; i < alone.result.size(); ++i) {
    EXPECT_EQ(handed.result[i].states, alone.result[i].states) << "robot " << i;
    EXPECT_EQ(handed.result[i].durations, alone.result[i].durations) << "robot " << i;
  }
  for (GuidePath &g : io.guides)
    g.length *= 100.0;
  EXPECT_EQ(improveSolution(inst, stretched, io).replanned, 0);
}

TEST(Improve, SameAnswerWithOneAndTwoThreads) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult first = makePlanner("karc")->solve(inst, options(2));
  ASSERT_TRUE(first.solution.solved);
  Solution a = first.solution, b = first.solution;
  ImproveOptions io;
  io.threads = 1;
  improveSolution(inst, a, io);
  io.threads = 2;
  improveSolution(inst, b, io);
  ASSERT_EQ(a.result.size(), b.result.size());
  for (size_t i = 0; i < a.result.size(); ++i) {
    EXPECT_EQ(a.result[i].states, b.result[i].states) << "robot " << i;
    EXPECT_EQ(a.result[i].durations, b.result[i].durations) << "robot " << i;
  }
}

// The promise, not a speed: improvement of a 16-robot plan (every robot a 150-300-step
// optimisation among 15 others) given 2 s ends within 2 s more, however far its rounds
// got, with a valid plan no costlier than the first (the brief's promise is a second; the
// margin is for a busy machine).
TEST(Improve, EndsOnTime) {
  const Instance inst = makeScenario("open-cross", 16, "unicycle1");
  const PlanResult first = makePlanner("prioritized-opt")->solve(inst, options(1));
  ASSERT_TRUE(first.solution.solved);
  Solution sol = first.solution;
  ImproveOptions io;
  io.threads = 2;
  io.maxRounds = 100;
  const Stopwatch clock;
  io.deadline = Deadline(2.0);
  improveSolution(inst, sol, io);
  EXPECT_LE(clock.seconds(), 4.0);
  const CheckReport rep = checkSolution(inst, sol);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_LE(sol.cost, first.solution.cost);
}

// PlanOptions::cancel reaches the improvement too: cancelled 3 s in, a run given 300 s and
// 100 rounds (planning, then improving) ends within 2 s more, and what it answers is valid.
TEST(Improve, StopsWhenCancelled) {
  const Instance inst = makeScenario("open-cross", 16, "unicycle1");
  PlanOptions o = options(1);
  o.improveRounds = 100;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  const Stopwatch clock;
  std::thread timer([&cancel] {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    cancel = true;
  });
  const PlanResult r = planAndImprove(*makePlanner("prioritized-opt"), inst, o);
  const double ended = clock.seconds();
  timer.join();
  EXPECT_LE(ended, 3.0 + 2.0) << r.stats.dump();
  if (r.solution.solved)
    EXPECT_TRUE(checkSolution(inst, r.solution).valid());
}

} // namespace
} // namespace karc
