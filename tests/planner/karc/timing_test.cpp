// K-ARC's window timing: robots that arrive early hold for the rest of the window; the
// last window is left as it is.
#include "karc/planner/karc/timing.hpp"

#include "karc/check/checker.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

GuidePath straight(double y) {
  GuidePath g;
  for (int k = 0; k <= 40; ++k) {
    Vec x(3);
    x << 0.1 * k, y, 0.0;
    g.states.push_back(x);
    g.times.push_back(0.1 * k);
  }
  g.length = 4.0;
  return g;
}

Instance lanes() {
  Instance inst;
  inst.env.dim = 2;
  inst.env.min = Eigen::Vector3d(-1, -1, 0);
  inst.env.max = Eigen::Vector3d(6, 6, 0);
  for (double y : {0.0, 3.0}) {
    RobotSpec r;
    r.type = "unicycle1";
    r.model = makeModel("unicycle1");
    r.radius = r.model->radius();
    r.start = straight(y).states.front();
    r.goal = straight(y).states.back();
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
  ASSERT_TRUE(padWindow(run, w));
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
  ASSERT_TRUE(padWindow(run, w));
  EXPECT_EQ(w.traj[1].steps(), 13u);
  EXPECT_EQ(run.stats.holds.load(), 0);
}

} // namespace
} // namespace karc
