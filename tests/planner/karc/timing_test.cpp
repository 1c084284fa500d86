// K-ARC's window timing: robots that arrive early hold for the rest of the window (braked
// to rest first where they stopped just short of it); the last window is left as it is.
#include "karc/planner/karc/timing.hpp"

#include "karc/check/checker.hpp"

#include <gtest/gtest.h>

#include <array>
#include <functional>

namespace karc {
namespace {

/// A 4 m lane along x at height y, in the states of a model with `dim` state components.
GuidePath straight(double y, int dim = 3) {
  GuidePath g;
  for (int k = 0; k <= 40; ++k) {
    Vec x = Vec::Zero(dim);
    x[0] = 0.1 * k;
    x[1] = y;
    g.states.push_back(x);
    g.times.push_back(0.1 * k);
  }
  g.length = 4.0;
  return g;
}

Instance lanes(const std::string &type = "unicycle1") {
  Instance inst;
  inst.env.dim = 2;
  inst.env.min = Eigen::Vector3d(-1, -1, 0);
  inst.env.max = Eigen::Vector3d(6, 6, 0);
  for (double y : {0.0, 3.0}) {
    RobotSpec r;
    r.type = type;
    r.model = makeModel(type);
    r.radius = r.model->radius();
    const GuidePath g = straight(y, r.model->stateDim());
    r.start = g.states.front();
    r.goal = g.states.back();
    inst.robots.push_back(r);
  }
  return inst;
}

/// Robot i drives `steps` steps of 0.1 s at 0.5 m/s along x.
Trajectory drive(const Instance &inst, int i, int steps) {
  Trajectory t;
  t.states.push_back(inst.robots[static_cast<size_t>(i)].start);
  Vec u(2);
  u << 0.5, 0.0;
  for (int k = 0; k < steps; ++k)
    t.push(*inst.robots[static_cast<size_t>(i)].model, u, 0.1);
  return t;
}

TEST(KarcTiming, HoldStepsFillTheGapExactly) {
  const auto model = makeModel("unicycle1");
  Trajectory t;
  t.states.push_back(Vec::Constant(3, 1.0));
  const auto hold = model->holdControl(t.states.back());
  ASSERT_TRUE(hold);
  appendHold(*model, *hold, 0.25, t);
  ASSERT_EQ(t.steps(), 3u);
  EXPECT_NEAR(t.duration(), 0.25, 1e-12);
  for (const auto &x : t.states)
    EXPECT_EQ(x, t.states.front()); // bit for bit: the checker's Euler test passes exactly
  for (double d : t.durations)
    EXPECT_LE(d, kMaxStepDuration);
}

/// The first window of two lanes cut into m segments: robot 0 drives 20 steps, robot 1 13.
Window firstWindow(KarcRun &run, int m) {
  const Instance &inst = run.inst;
  run.segments.emplace(inst, std::vector<GuidePath>{straight(0.0), straight(3.0)}, m, run.params);
  Window w;
  w.start = {inst.robots[0].start, inst.robots[1].start};
  w.traj = {drive(inst, 0, 20), drive(inst, 1, 13)};
  return w;
}

TEST(KarcTiming, EarlyRobotsHoldToTheWindowDuration) {
  const Instance inst = lanes();
  KarcRun run(inst, PlanOptions{}, KarcParams{});
  Window w = firstWindow(run, 2);
  ASSERT_TRUE(padWindow(run, w).empty());
  EXPECT_NEAR(w.traj[1].duration(), w.traj[0].duration(), 1e-12);
  EXPECT_EQ(w.traj[0].steps(), 20u); // the slowest robot is untouched
  EXPECT_EQ(run.stats.holds.load(), 1);
  EXPECT_EQ(run.stats.resolves.load(), 0);
  // A valid motion (it ends short of any goal: this window's sub-goal is further on).
  for (const Violation &v : checkTrajectory(inst.env, queryOf(inst, 1), w.traj[1], 1))
    EXPECT_EQ(v.kind, ViolationKind::Goal) << describe(v);
}

TEST(KarcTiming, TheLastWindowIsNotPadded) {
  const Instance inst = lanes();
  KarcRun run(inst, PlanOptions{}, KarcParams{});
  Window w = firstWindow(run, 1);
  ASSERT_TRUE(padWindow(run, w).empty());
  EXPECT_EQ(w.traj[1].steps(), 13u);
  EXPECT_EQ(run.stats.holds.load(), 0);
}

/// The first window of the two unicycle2 lanes cut into 2 segments: robot i drives
/// steps[i] steps of 0.1 s from its start with control(i, k) at step k.
Window unicycle2Window(KarcRun &run, const std::array<int, 2> &steps, const std::function<Vec(int, int)> &control) {
  const Instance &inst = run.inst;
  const int dim = inst.robots[0].model->stateDim();
  run.segments.emplace(inst, std::vector<GuidePath>{straight(0.0, dim), straight(3.0, dim)}, 2, run.params);
  Window w;
  w.start = {inst.robots[0].start, inst.robots[1].start};
  for (int i = 0; i < 2; ++i) {
    const Model &m = *inst.robots[static_cast<size_t>(i)].model;
    Trajectory t;
    t.states.push_back(inst.robots[static_cast<size_t>(i)].start);
    for (int k = 0; k < steps[static_cast<size_t>(i)]; ++k)
      t.push(m, control(i, k), 0.1);
    w.traj.push_back(t);
  }
  return w;
}

/// An end the optimiser left just short of rest (2 mm/s, IPOPT's acceptable level): the
/// unicycle2 cannot hold it, so it brakes in one step and holds, without a re-optimisation.
TEST(KarcTiming, AnEndJustShortOfRestIsBrakedAndHeld) {
  const Instance inst = lanes("unicycle2");
  KarcRun run(inst, PlanOptions{}, KarcParams{});
  // One step at 0.02 m/s^2, then coasting at 2 mm/s.
  Window w = unicycle2Window(run, {21, 13}, [](int, int k) { return k == 0 ? vec({0.02, 0.0}) : Vec::Zero(2); });
  ASSERT_TRUE(padWindow(run, w).empty());
  EXPECT_NEAR(w.traj[1].duration(), w.traj[0].duration(), 1e-12);
  EXPECT_EQ(run.stats.brakes.load(), 1);
  EXPECT_EQ(run.stats.resolves.load(), 0);
  EXPECT_EQ(w.traj[1].states.back()[3], 0.0);
  EXPECT_TRUE(inst.robots[1].model->holdControl(w.traj[1].states.back()));
  for (const Violation &v : checkTrajectory(inst.env, queryOf(inst, 1), w.traj[1], 1))
    EXPECT_EQ(v.kind, ViolationKind::Goal) << describe(v);
}

/// A robot that can be neither held, braked nor re-timed (here: no time left for the
/// re-optimisation) is returned, its trajectory untouched, for the caller to re-plan.
TEST(KarcTiming, ARobotThatCannotBeRetimedIsReturned) {
  const Instance inst = lanes("unicycle2");
  PlanOptions opts;
  opts.timeLimit = 1e-9;
  KarcRun run(inst, opts, KarcParams{});
  // Robot 1 reaches 0.5 m/s, too fast to brake within the 0.1 s left of the window.
  Window w = unicycle2Window(run, {21, 20}, [](int i, int) { return i == 0 ? Vec::Zero(2) : vec({0.25, 0.0}); });
  const Trajectory before = w.traj[1];
  EXPECT_EQ(padWindow(run, w), std::set<int>{1});
  EXPECT_EQ(w.traj[1].states, before.states);
  EXPECT_EQ(run.stats.brakes.load(), 0);
}

} // namespace
} // namespace karc
