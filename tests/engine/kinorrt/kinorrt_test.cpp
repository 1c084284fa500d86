#include "karc/check/checker.hpp"
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/io/instance.hpp"
#include "karc/scenario/scenarios.hpp"

#include "worlds.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <thread>

namespace karc {
namespace {

using test::field;

RobotQuery query(const char *model, std::initializer_list<double> start, std::initializer_list<double> goal) {
  RobotQuery q;
  q.model = makeModel(model).get();
  q.radius = q.model->radius();
  q.start = vec(start);
  q.goal = vec(goal);
  return q;
}

/// The robots' queries in env, with the problem's defaults otherwise.
KinoRrtProblem problemIn(const Environment &env, std::vector<RobotQuery> robots) {
  KinoRrtProblem p;
  p.env = &env;
  p.robots = std::move(robots);
  return p;
}

void expectValid(const KinoRrtProblem &p, const KinoRrtResult &r) {
  ASSERT_TRUE(r.success);
  ASSERT_EQ(r.trajs.size(), p.robots.size());
  for (size_t i = 0; i < p.robots.size(); ++i) {
    for (const auto &v : checkTrajectory(*p.env, p.robots[i], r.trajs[i], static_cast<int>(i), p.t0))
      ADD_FAILURE() << describe(v);
    for (double d : r.trajs[i].durations)
      EXPECT_EQ(d, kMaxStepDuration);
  }
}

TEST(KinoRrt, UnicycleAroundAnObstacle) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {1, 2, 0}, {3, 2, 0})});
  p.seed = 1;
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  EXPECT_GT(r.iterations, 0);
}

TEST(KinoRrt, DoubleIntegratorComesToRest) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("double_integrator", {1, 1, 0, 0}, {3, 3, 0, 0})});
  p.seed = 2;
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
}

// restAtEnd: the goal region holds moving states too (tolerance 0.3 in every component),
// but with braking the last state is exactly at rest, so the robot can hold it.
TEST(KinoRrt, RestAtEndBrakesToAHoldableState) {
  const Environment env = field();
  for (const char *model : {"unicycle2", "double_integrator"}) {
    KinoRrtProblem p =
        problemIn(env, {std::string(model) == "unicycle2" ? query(model, {1, 1, 0, 0, 0}, {3, 1, 0, 0, 0})
                                                          : query(model, {1, 1, 0, 0}, {3, 1, 0, 0})});
    p.robots[0].goalTolerance = 0.3;
    p.restAtEnd = true;
    p.seed = 5;
    p.deadline = Deadline(30);
    const KinoRrtResult r = planKinoRrt(p);
    expectValid(p, r);
    EXPECT_TRUE(p.robots[0].model->holdControl(r.trajs[0].states.back())) << model;
  }
}

TEST(KinoRrt, CompositeRestAtEndEveryRobotHolds) {
  const Environment env = test::area(4, 4);
  KinoRrtProblem p = problemIn(env, {query("double_integrator", {1, 1, 0, 0}, {3, 3, 0, 0}),
                                     query("double_integrator", {3, 1, 0, 0}, {1, 3, 0, 0})});
  for (auto &q : p.robots)
    q.goalTolerance = 0.3;
  p.restAtEnd = true;
  p.seed = 6;
  p.deadline = Deadline(60);
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  std::vector<Motion> ms;
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(p.robots[i].model->holdControl(r.trajs[i].states.back()));
    ms.push_back(motionOf(*p.robots[i].model, r.trajs[i], p.robots[i].radius));
  }
  EXPECT_FALSE(firstConflict(ms));
}

TEST(KinoRrt, AvoidsAMovingKeepOutAndKeepsItsGoalFree) {
  const Environment env = test::area(4, 4);
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {0.5, 2, 0}, {2.5, 2, 0})});
  // A robot crossing the straight path around t = 2..4 and passing the goal at t = 6..8.
  Motion k;
  k.pos = {{1.5, 0.3, 0}, {1.5, 3.7, 0}, {2.5, 3.7, 0}, {2.5, 0.3, 0}};
  k.times = {1.0, 5.0, 5.5, 9.5};
  k.radius = 0.28;
  p.keepOuts = {k};
  p.seed = 3;
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  const Motion m = motionOf(*p.robots[0].model, r.trajs[0], p.robots[0].radius);
  EXPECT_TRUE(checkKeepOuts(m, p.keepOuts).empty());
  // Waiting out the keep-out at the goal means arriving after it has passed there.
  EXPECT_GT(m.end(), 7.0);
}

TEST(KinoRrt, CompositeSwapPassesTheChecker) {
  const Instance inst = loadInstance(KARC_DATA_DIR "/instances/dbcbs/swap2_unicycle_sphere.yaml");
  KinoRrtProblem p;
  p.env = &inst.env;
  for (int i = 0; i < 2; ++i)
    p.robots.push_back(queryOf(inst, i));
  p.seed = 4;
  p.deadline = Deadline(60);
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  Solution sol;
  sol.result = r.trajs;
  const CheckReport rep = checkSolution(inst, sol);
  for (const auto &v : rep.violations)
    ADD_FAILURE() << describe(v);
}

TEST(KinoRrt, DeterministicPerSeedAndAcrossThreads) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {1, 2, 0}, {3, 2, std::numbers::pi / 2})});
  p.seed = 9;
  const KinoRrtResult a = planKinoRrt(p), b = planKinoRrt(p);
  ASSERT_TRUE(a.success && b.success);
  EXPECT_EQ(a.trajs[0].states, b.trajs[0].states);
  KinoRrtResult t1, t2;
  std::thread th1([&] { t1 = planKinoRrt(p); });
  std::thread th2([&] { t2 = planKinoRrt(p); });
  th1.join();
  th2.join();
  ASSERT_TRUE(t1.success && t2.success);
  EXPECT_EQ(t1.trajs[0].actions, a.trajs[0].actions);
  EXPECT_EQ(t2.trajs[0].actions, a.trajs[0].actions);
}

TEST(KinoRrt, GoalBlockedForeverFails) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {1, 1, 0}, {3, 1, 0})});
  // An earlier robot that ends next to the goal and stays there.
  Motion k;
  k.pos = {{3, 3.5, 0}, {3.2, 1.2, 0}};
  k.times = {0, 12};
  k.radius = 0.28;
  p.keepOuts = {k};
  p.deadline = Deadline(5);
  const KinoRrtResult r = planKinoRrt(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.iterations, 0);
  // Without the stay-free requirement the robot may arrive before the keep-out does.
  p.goalMustStayFree = false;
  p.deadline = Deadline(60);
  const KinoRrtResult free = planKinoRrt(p);
  expectValid(p, free);
  const Motion m = motionOf(*p.robots[0].model, free.trajs[0], p.robots[0].radius);
  EXPECT_FALSE(firstConflict(m, k, 0, m.end()));
}

TEST(KinoRrt, AlreadyAtTheGoal) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {1, 2, 0}, {1.05, 2, 0})});
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  EXPECT_EQ(r.trajs[0].steps(), 0u);
}

// A keep-out that exists only during [2, 6] at the middle of the straight path: avoided then,
// and the goal region may be crossed by it before the robot gets there.
TEST(KinoRrt, BoundedKeepOutOnlyDuringItsInterval) {
  const Environment env = test::area(4, 4);
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {0.5, 2, 0}, {3.5, 2, 0})});
  BoundedKeepOut k;
  k.motion.pos = {{2, 2, 0}, {2, 2, 0}};
  k.motion.times = {2.0, 6.0};
  k.motion.radius = 0.5;
  p.boundedKeepOuts = {k};
  p.seed = 4;
  p.maxIterations = 200000;
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  const Motion m = motionOf(*p.robots[0].model, r.trajs[0], p.robots[0].radius);
  EXPECT_FALSE(firstConflict(m, k.motion, 2.0, 6.0));
  // Another robot's keep-out does not apply to this one.
  p.boundedKeepOuts.front().robot = 1;
  p.robots = {query("unicycle1", {0.5, 2, 0}, {3.5, 2, 0})};
  EXPECT_TRUE(planKinoRrt(p).success);
}

// The kept tree: grown in steps, its edges replay bit for bit from their parents, and the
// same seed grows the same tree.
TEST(KinoRrtTree, GrowsAndHandsOutReplayableEdges) {
  const Environment env = field();
  KinoRrtProblem p = problemIn(env, {query("unicycle1", {1, 2, 0}, {3, 2, 0})});
  p.seed = 5;
  KinoRrtTree a(p), b(p);
  const Model &m = *p.robots[0].model;
  std::vector<Vec> states = {p.robots[0].start};
  int goals = 0;
  for (int round = 0; round < 3; ++round) {
    goals += a.grow(3000, Deadline(30.0));
    for (const auto &e : a.takeNewEdges()) {
      ASSERT_EQ(e.node, static_cast<int>(states.size()));
      ASSERT_LT(e.parent, e.node);
      EXPECT_EQ(e.motion.states.front(), states[static_cast<size_t>(e.parent)]);
      for (size_t k = 0; k < e.motion.steps(); ++k)
        EXPECT_EQ(m.step(e.motion.states[k], e.motion.actions[k], e.motion.durations[k]), e.motion.states[k + 1]);
      EXPECT_EQ(e.motion.states.back(), a.state(e.node));
      states.push_back(e.motion.states.back());
    }
  }
  EXPECT_EQ(states.size(), a.size());
  EXPECT_EQ(a.extensions(), 9000);
  EXPECT_GT(goals, 0);
  EXPECT_EQ(goals, a.goalNodes());
  b.grow(9000, Deadline(30.0));
  EXPECT_EQ(b.size(), a.size());
  const auto eb = b.takeNewEdges();
  ASSERT_EQ(eb.size() + 1, a.size());
  EXPECT_EQ(eb.back().motion.states.back(), a.state(static_cast<int>(a.size()) - 1));
}

/// One robot of a quadrotor scenario alone (inst outlives the problem).
KinoRrtProblem quadrotorAlone(const Instance &inst, int robot, unsigned seed) {
  KinoRrtProblem p = problemIn(inst.env, {queryOf(inst, robot)});
  p.seed = seed;
  return p;
}

// The quadrotor's goal region asks for near-hover attitude and rates: the feedback candidate
// of the steering reaches it (uniform constant controls alone did not in 127,747 iterations).
TEST(KinoRrt, QuadrotorReachesItsHoverGoal) {
  const Instance inst = makeScenario("quadrotor-cross", 2, "");
  KinoRrtProblem p = quadrotorAlone(inst, 0, 1);
  p.maxIterations = 20000;
  p.deadline = Deadline(60);
  const KinoRrtResult r = planKinoRrt(p);
  expectValid(p, r);
  EXPECT_LE(p.robots[0].model->distance(r.trajs[0].states.back(), p.robots[0].goal), p.robots[0].goalTolerance);
}

// A quadrotor's tree edges hold the feedback's control at every step (not one constant
// control): they still replay bit for bit, and the tree reaches the goal region.
TEST(KinoRrtTree, QuadrotorFeedbackEdgesReplay) {
  const Instance inst = makeScenario("quadrotor-cross", 2, "");
  KinoRrtTree tree(quadrotorAlone(inst, 1, 2));
  const Model &m = *inst.robots[1].model;
  EXPECT_GT(tree.grow(4000, Deadline(60.0)), 0);
  int varying = 0;
  for (const auto &e : tree.takeNewEdges()) {
    EXPECT_EQ(e.motion.states.front(), tree.state(e.parent));
    for (size_t k = 0; k < e.motion.steps(); ++k)
      EXPECT_EQ(m.step(e.motion.states[k], e.motion.actions[k], e.motion.durations[k]), e.motion.states[k + 1]);
    EXPECT_EQ(e.motion.states.back(), tree.state(e.node));
    varying += e.motion.steps() > 1 && e.motion.actions.front() != e.motion.actions.back();
  }
  EXPECT_GT(varying, 0);
}

// The quadrotor inlet leaves the centre 0.3 m of play in the corridor: samples inside the
// walls drew robot 0's tree (seed 1) into them (no goal node in 30,000 extensions); its
// samples are drawn in free space, and the tree reaches the corridor's far end.
TEST(KinoRrtTree, QuadrotorInletTreeReachesTheFarEnd) {
  const Instance inst = makeScenario("quadrotor-inlet", 2, "");
  KinoRrtTree tree(quadrotorAlone(inst, 0, 1));
  EXPECT_GT(tree.grow(3000, Deadline(60.0)), 0);
}

} // namespace
} // namespace karc
