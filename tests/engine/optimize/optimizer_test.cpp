#include "karc/engine/optimize/optimizer.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"
#include "worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace karc {
namespace {

using namespace test;

constexpr double kPi = std::numbers::pi;

OptimizeProblem problem(const Environment &env, const char *model, Vec start, Vec goal, int steps) {
  OptimizeProblem p;
  p.env = &env;
  p.query.model = makeModel(model).get();
  p.query.radius = p.query.model->radius();
  p.query.start = std::move(start);
  p.query.goal = std::move(goal);
  p.query.goalTolerance = 0.2;
  p.steps = steps;
  p.beta = 0.1;
  return p;
}

/// What success promises: the checker passes, T+1 states, equal durations, Euler bit for
/// bit (with restAtEnd the last state's rest components are snapped to zero: within 1e-7).
void expectValid(const OptimizeProblem &p, const OptimizeResult &r) {
  ASSERT_TRUE(r.success) << r.status;
  const auto v = checkTrajectory(*p.env, p.query, r.traj, 0, p.t0);
  ASSERT_TRUE(v.empty()) << describe(v.front());
  ASSERT_EQ(r.traj.states.size(), static_cast<size_t>(p.steps + 1));
  const Model &m = *p.query.model;
  for (size_t k = 0; k < r.traj.actions.size(); ++k) {
    EXPECT_EQ(r.traj.durations[k], r.dt);
    const Vec next = m.step(r.traj.states[k], r.traj.actions[k], r.dt);
    if (p.restAtEnd && k + 1 == r.traj.actions.size())
      EXPECT_LT((r.traj.states[k + 1] - next).cwiseAbs().maxCoeff(), 1e-7);
    else
      EXPECT_TRUE(r.traj.states[k + 1] == next) << "step " << k;
  }
  EXPECT_GE(r.dt, p.dtMin);
  EXPECT_LE(r.dt, p.dtMax);
}

TEST(Optimizer, Unicycle1EmptyWorld) {
  const Environment env = world(2, 5);
  const auto p = problem(env, "unicycle1", vec({1, 1, 0}), vec({4, 3, kPi / 2}), 100);
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
}

// The objective is the time integral of 1 + beta |v|^2 (v: bound-normalised controls): for
// beta <= 1 cruising at the speed limit is cheapest, so a 4 m trip at 0.5 m/s takes about
// 8 s, whatever the step count; a larger beta trades time for gentler controls.
TEST(Optimizer, PlansNearTheSpeedLimitAndEffortWeightSlowsDown) {
  const Environment env = world(2, 5);
  double last = 0.0;
  for (const double beta : {0.0, 0.1, 1.0, 4.0}) {
    for (const int steps : {100, 250}) {
      auto p = problem(env, "unicycle1", vec({0.5, 2.5, 0}), vec({4.5, 2.5, 0}), steps);
      p.beta = beta;
      const auto r = optimizeTrajectory(p);
      expectValid(p, r);
      const double minimum = (4.0 - p.query.goalTolerance) / p.query.model->maxSpeed();
      if (beta <= 0.1)
        EXPECT_LT(r.traj.duration(), 1.02 * minimum) << "beta " << beta << " T " << steps;
      if (steps == 250) {
        EXPECT_GE(r.traj.duration(), last - 1e-6) << "beta " << beta;
        last = r.traj.duration();
      }
    }
  }
  EXPECT_GT(last, 1.2 * (4.0 - 0.2) / 0.5); // beta = 4: cruise at half the speed limit
}

TEST(Optimizer, Unicycle1GoesAroundTheBoxItsWarmStartCrosses) {
  const Environment env = fiveBoxes();
  auto p = problem(env, "unicycle1", vec({0.5, 2.5, 0}), vec({4.5, 2.5, 0}), 100);
  for (int k = 0; k <= 100; ++k)
    p.warmStates.push_back(vec({0.5 + 0.04 * k, 2.5, 0}));
  // The warm start runs through the middle box.
  Trajectory warm;
  warm.states = p.warmStates;
  warm.actions.assign(100, Vec::Zero(2));
  warm.durations.assign(100, 0.1);
  bool crosses = false;
  for (const auto &v : checkTrajectory(env, p.query, warm))
    crosses |= v.kind == ViolationKind::Obstacle;
  ASSERT_TRUE(crosses);
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
}

TEST(Optimizer, Unicycle2RestToRest) {
  const Environment env = world(2, 5);
  const auto p = problem(env, "unicycle2", vec({1, 1, 0, 0, 0}), vec({3, 2, 0, 0, 0}), 100);
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
}

// With restAtEnd the last state is exactly at rest, so the model can hold it (K-ARC pads
// its window ends with hold steps); without it the goal region lets the robot arrive moving.
TEST(Optimizer, RestAtEndCanBeHeld) {
  const Environment env = world(3, 5);
  for (const char *name : {"unicycle2", "double_integrator", "quadrotor"}) {
    const Model &m = *makeModel(name);
    const int d = m.workspaceDim();
    const Eigen::Vector3d a(1, 1, d == 3 ? 1 : 0), b(3, 2, d == 3 ? 1 : 0);
    const Environment &e = d == 3 ? env : world(2, 5);
    auto p = problem(e, name, m.restState(a, 0), m.restState(b, 0), 60);
    p.query.goalTolerance = 0.3;
    p.restAtEnd = true;
    const auto r = optimizeTrajectory(p);
    expectValid(p, r);
    EXPECT_TRUE(m.holdControl(r.traj.states.back()).has_value()) << name;
  }
}

TEST(Optimizer, DoubleIntegrator) {
  const Environment env = world(2, 5);
  const auto p = problem(env, "double_integrator", vec({1, 1, 0, 0}), vec({3, 2, 0, 0}), 60);
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
}

TEST(Optimizer, QuadrotorHoverToHover) {
  const Environment env = world(3, 5);
  const Model &m = *makeModel("quadrotor");
  auto p = problem(env, "quadrotor", m.restState({1, 1, 1}, 0), m.restState({3, 1, 1}, 0), 50);
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
}

/// Another robot crosses the straight path just when the straight warm start passes.
TEST(Optimizer, AvoidsAMovingKeepOutInContinuousTime) {
  const Environment env = world(2, 5);
  auto p = problem(env, "unicycle1", vec({0.5, 2.5, 0}), vec({3, 2.5, 0}), 80);
  Motion other;
  other.radius = 0.28;
  for (int k = 0; k <= 80; ++k) {
    other.times.push_back(0.1 * k);
    other.pos.push_back({1.75, 4.0 - 0.05 * k, 0});
  }
  p.keepOuts = {other};
  // The warm start: straight at cruise speed (0.4 m/s), through the crossing robot.
  Trajectory warm;
  for (int k = 0; k <= 80; ++k)
    warm.states.push_back(vec({0.5 + 2.5 * k / 80.0, 2.5, 0}));
  warm.actions.assign(80, Vec::Zero(2));
  warm.durations.assign(80, 2.5 / 80 / 0.4);
  p.warmStates = warm.states;
  p.warmDt = warm.durations.front();
  ASSERT_FALSE(checkKeepOuts(motionOf(*p.query.model, warm, p.query.radius), p.keepOuts).empty());
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
  const auto v = checkKeepOuts(motionOf(*p.query.model, r.traj, p.query.radius), p.keepOuts);
  EXPECT_TRUE(v.empty()) << describe(v.front());
}

// The warm start keeps wide of a parked robot, so no clearance row holds the first solve,
// which cuts straight through it; the safety pass then solves again with the rows added.
TEST(Optimizer, SafetyPassAfterASolutionThroughAKeepOutNoRowHeld) {
  const Environment env = world(2, 5);
  auto p = problem(env, "unicycle1", vec({0.5, 2.5, 0}), vec({4.5, 2.5, 0}), 100);
  Motion parked;
  parked.radius = 0.28;
  parked.times = {0.0, 20.0};
  parked.pos = {{2.5, 2.5, 0}, {2.5, 2.5, 0}};
  p.keepOuts = {parked};
  // Half an ellipse 1.4 m to the side of the parked robot.
  for (int k = 0; k <= 100; ++k) {
    const double a = kPi * (1.0 - k / 100.0);
    p.warmStates.push_back(vec({2.5 + 2.0 * std::cos(a), 2.5 + 1.4 * std::sin(a), a - kPi / 2}));
  }
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
  const auto v = checkKeepOuts(motionOf(*p.query.model, r.traj, p.query.radius), p.keepOuts);
  EXPECT_TRUE(v.empty()) << describe(v.front());
}

TEST(Optimizer, FixedStepDuration) {
  const Environment env = world(2, 5);
  auto p = problem(env, "unicycle1", vec({1, 1, 0}), vec({3, 2, 0}), 70);
  p.dtMin = p.dtMax = 0.08;
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
  EXPECT_EQ(r.dt, 0.08);
}

TEST(Optimizer, KeepsClearOfATimedKeepOut) {
  const Environment env = world(2, 5);
  auto p = problem(env, "unicycle1", vec({0.5, 2.5, 0}), vec({4, 2.5, 0}), 90);
  KeepOut t;
  t.center = {2.25, 2.5, 0};
  t.radius = 0.3;
  t.t0 = 1.0;
  t.t1 = 6.0;
  p.timedKeepOuts = {t};
  const auto r = optimizeTrajectory(p);
  expectValid(p, r);
  // Independent dense check of the disc during [t0, t1].
  const Motion me = motionOf(*p.query.model, r.traj, p.query.radius);
  for (double s = t.t0; s <= t.t1; s += 1e-3)
    ASSERT_GE((me.at(s) - t.center).norm(), p.query.radius + t.radius) << "t = " << s;
}

TEST(Optimizer, UnreachableGoalFailsCleanly) {
  const Environment env = world(2, 5);
  const auto p = problem(env, "unicycle1", vec({0.5, 0.5, 0}), vec({4.5, 4.5, 0}), 20);
  const auto r = optimizeTrajectory(p);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status.find("unreachable"), std::string::npos) << r.status;
}

TEST(Optimizer, GoalInsideAnObstacleFails) {
  Environment env = world(2, 5);
  env.obstacles = {box(3, 2.5, 0.5, 0.5)};
  auto p = problem(env, "unicycle1", vec({1, 2.5, 0}), vec({3, 2.5, 0}), 60);
  p.maxIterations = 100;
  const auto r = optimizeTrajectory(p);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.status.empty());
}

TEST(Optimizer, EdgeCases) {
  const Environment env = world(2, 5);
  // One step, a single warm state, a keep-out that is one knot far away.
  auto p = problem(env, "unicycle1", vec({1, 1, 0}), vec({1.04, 1, 0}), 1);
  p.warmStates = {vec({1, 1, 0})};
  Motion parked;
  parked.pos = {{4, 4, 0}};
  parked.times = {0.0};
  parked.radius = 0.3;
  p.keepOuts = {parked};
  expectValid(p, optimizeTrajectory(p));
  // Already at the goal.
  auto q = problem(env, "unicycle2", vec({2, 2, 0, 0, 0}), vec({2, 2, 0, 0, 0}), 10);
  expectValid(q, optimizeTrajectory(q));
  // Invalid inputs are reported, not thrown.
  auto bad = p;
  bad.keepOuts = {Motion{}};
  EXPECT_NE(optimizeTrajectory(bad).status.find("invalid problem"), std::string::npos);
  bad = p;
  bad.query.goal = vec({1, 1});
  EXPECT_NE(optimizeTrajectory(bad).status.find("invalid problem"), std::string::npos);
  bad = p;
  bad.dtMax = 0.2;
  EXPECT_NE(optimizeTrajectory(bad).status.find("invalid problem"), std::string::npos);
}

TEST(Optimizer, ProblemsTooLargeToFinishAreRefusedBeforeSolving) {
  // Issue 16: the KKT analysis of a 16,000-step problem outlasted any deadline.
  const Environment env = world(2, 1000);
  auto p = problem(env, "unicycle1", vec({1, 5, 0}), vec({801, 5, 0}), 16000);
  Stopwatch sw;
  auto r = optimizeTrajectory(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "too large: 16000 steps (at most 2000)");
  // Ten thousand equal boxes cost the rows of one; as many different ones near the path
  // would be too many rows.
  Environment crowd = world(2, 10);
  crowd.obstacles.assign(10000, box(5, 5, 0.5, 0.5));
  p = problem(crowd, "unicycle1", vec({1, 5, 0}), vec({9, 5, 0}), 200);
  r = optimizeTrajectory(p);
  EXPECT_EQ(r.status.find("too large"), std::string::npos) << r.status;
  for (int i = 0; i < 10000; ++i)
    crowd.obstacles[static_cast<size_t>(i)].center.y() += 1e-4 * i;
  r = optimizeTrajectory(p);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status.find("too large"), std::string::npos) << r.status;
  EXPECT_NE(r.status.find("clearance rows (at most 20000)"), std::string::npos) << r.status;
  EXPECT_LT(sw.seconds(), 60.0); // no solve started: a generous bound for a loaded machine
}

TEST(Optimizer, ExpiredDeadlineFailsCleanly) {
  const Environment env = world(2, 5);
  auto p = problem(env, "unicycle1", vec({1, 1, 0}), vec({3, 2, 0}), 60);
  p.deadline = Deadline(0.0);
  const auto r = optimizeTrajectory(p);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status.find("deadline"), std::string::npos) << r.status;
  // A deadline passing during the solve stops IPOPT; the result is still checked.
  const Environment env3 = world(3, 5);
  const Model &quad = *makeModel("quadrotor");
  auto q = problem(env3, "quadrotor", quad.restState({1, 1, 1}, 0), quad.restState({4, 3, 2}, 0), 100);
  q.deadline = Deadline(0.002);
  const auto rq = optimizeTrajectory(q);
  if (!rq.success) {
    EXPECT_TRUE(rq.status.find("User_Requested_Stop") != std::string::npos ||
                rq.status.find("deadline") != std::string::npos)
        << rq.status;
  }
}

/// A corridor 0.4 m wide: narrower than the 0.56 m covering disc of the 0.5 x 0.25 m box, wide
/// enough for the box lengthwise. The optimiser keeps the box's cover discs clear and the
/// checker, testing the box itself, accepts the answer.
/// The plan of p's box unicycle (r) and a box parked for good is accepted by the checker.
void expectAcceptedBesideParkedBox(const OptimizeProblem &p, const OptimizeResult &r, const Trajectory &parked) {
  const Model &m = *p.query.model;
  Instance inst;
  inst.env = *p.env;
  for (const Vec &start : {p.query.start, parked.states.front()}) {
    RobotSpec rs;
    rs.model = makeModel(m.name());
    rs.footprint = m.footprint();
    rs.radius = m.radius();
    rs.start = start;
    rs.goal = start;
    inst.robots.push_back(rs);
  }
  inst.robots[0].goal = p.query.goal;
  inst.goalTolerance = p.query.goalTolerance;
  Solution sol;
  sol.result = {r.traj, parked};
  sol.solved = true;
  const CheckReport rep = checkSolution(inst, sol);
  EXPECT_TRUE(rep.valid()) << describe(rep.violations.front());
}

TEST(Optimizer, BoxUnicyclePassesACorridorNarrowerThanItsCoveringDisc) {
  Environment env = world(2, 4);
  env.obstacles = {box(2.0, 0.9, 1.0, 0.9), box(2.0, 3.1, 1.0, 0.9)};
  auto p = problem(env, "unicycle_first_order_0", vec({0.4, 2.0, 0.0}), vec({3.6, 2.0, 0.0}), 100);
  p.query.footprint = p.query.model->footprint();
  ASSERT_GT(2.0 * p.query.radius, 0.4);
  expectValid(p, optimizeTrajectory(p));
}

/// Two 0.5 x 0.25 m boxes side by side, 0.35 m between their centre lines: their covering
/// discs (0.28 m each) overlap, the boxes keep 0.1 m apart. The keep-out rows are between
/// cover discs, so the robot drives straight past the parked one; the checker, testing both
/// boxes, accepts it.
TEST(Optimizer, BoxKeepOutWhoseCoveringDiscOverlapsButBoxDoesNotIsPassed) {
  Environment env = world(2, 4);
  auto p = problem(env, "unicycle_first_order_0", vec({0.4, 2.0, 0.0}), vec({3.6, 2.0, 0.0}), 100);
  p.query.footprint = p.query.model->footprint();
  const Model &m = *p.query.model;
  Trajectory parked;
  parked.states = {vec({2.0, 2.35, 0.0})};
  p.keepOuts = {motionOf(m, m.footprint(), parked, m.radius())};
  ASSERT_LT(0.35, 2.0 * m.radius());
  const OptimizeResult r = optimizeTrajectory(p);
  expectValid(p, r);
  // Straight past: the centre line never bends away by more than a few centimetres.
  for (const Vec &x : r.traj.states)
    EXPECT_LT(std::abs(x[1] - 2.0), 0.05);
  expectAcceptedBesideParkedBox(p, r, parked);
}

/// A box unicycle parks nose to tail 0.056 m behind a parked box (db-CBS gen_p10_n16_0's
/// robots 4 and 15 stand so at their starts): the end cover discs overlap by 0.012 m at the
/// goal, the boxes do not touch. On the whole cover discs no solve can end there; with
/// shrinkAtRest the parked box's discs are shrunk, the final check is exact, and the
/// checker accepts the plan.
TEST(Optimizer, BoxParksNoseToTailCloserThanTheCoverDiscsAllow) {
  Environment env = world(2, 4);
  auto p = problem(env, "unicycle_first_order_0", vec({0.4, 2.0, 0.0}), vec({2.444, 2.0, 0.0}), 60);
  p.query.goalTolerance = 0.02;
  p.query.footprint = p.query.model->footprint();
  const Model &m = *p.query.model;
  Trajectory parked;
  parked.states = {vec({3.0, 2.0, 0.0})};
  p.keepOuts = {motionOf(m, m.footprint(), parked, m.radius())};
  const OptimizeResult whole = optimizeTrajectory(p);
  EXPECT_FALSE(whole.success);
  EXPECT_FALSE(whole.shrunkAtRest);
  p.shrinkAtRest = true;
  const OptimizeResult r = optimizeTrajectory(p);
  EXPECT_TRUE(r.shrunkAtRest);
  expectValid(p, r);
  expectAcceptedBesideParkedBox(p, r, parked);
}

TEST(Optimizer, ConcurrentSolvesMatchSequentialOnes) {
  const Environment boxes = fiveBoxes(), open3 = world(3, 5);
  const Model &quad = *makeModel("quadrotor");
  std::vector<OptimizeProblem> ps = {
      problem(boxes, "unicycle1", vec({0.5, 2.5, 0}), vec({2.9, 3.4, 0.5}), 60),
      problem(open3, "quadrotor", quad.restState({1, 1, 1}, 0), quad.restState({2.5, 2, 1.5}, 0), 40),
      problem(boxes, "unicycle2", vec({0.5, 2.5, 0, 0, 0}), vec({2.0, 3.0, 0, 0, 0}), 70),
      problem(boxes, "double_integrator", vec({1, 2.5, 0, 0}), vec({2.5, 3.3, 0, 0}), 50)};
  std::vector<OptimizeResult> seq;
  for (const auto &p : ps)
    seq.push_back(optimizeTrajectory(p));
  const detail::FactorisationCounts before = detail::factorisationCounts();
  std::vector<OptimizeResult> par(ps.size());
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = t; i < ps.size(); i += 2)
        par[i] = optimizeTrajectory(ps[i]);
    });
  for (auto &th : threads)
    th.join();
  // Concurrently, without a lock: KktSolver factorised.
  if (detail::kktSolverBuilt())
    EXPECT_GT(detail::factorisationCounts().kkt, before.kkt);
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_TRUE(seq[i].success) << i << ": " << seq[i].status;
    EXPECT_EQ(seq[i].status, par[i].status);
    EXPECT_EQ(seq[i].dt, par[i].dt);
    ASSERT_EQ(seq[i].traj.states.size(), par[i].traj.states.size());
    for (size_t k = 0; k < seq[i].traj.states.size(); ++k)
      ASSERT_TRUE(seq[i].traj.states[k] == par[i].traj.states[k]) << i << " state " << k;
  }
}

} // namespace
} // namespace karc
