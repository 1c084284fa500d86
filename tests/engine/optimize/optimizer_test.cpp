#include "karc/engine/optimize/optimizer.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

Vec vec(std::initializer_list<double> v) {
  Vec r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v)
    r[i++] = d;
  return r;
}

Obstacle box(double x, double y, double hx, double hy) {
  Obstacle o;
  o.center = {x, y, 0};
  o.half = {hx, hy, 0};
  return o;
}

Environment world(int dim, double side) {
  Environment env;
  env.dim = dim;
  env.min = {0, 0, 0};
  env.max = {side, side, dim == 3 ? side : 0.0};
  return env;
}

/// 5x5 with a box in the middle of the straight line (0.5,2.5)-(4.5,2.5) and four more.
Environment fiveBoxes() {
  Environment env = world(2, 5);
  env.obstacles = {box(2.5, 2.5, 0.4, 0.4), box(1.2, 1.0, 0.3, 0.3), box(3.8, 4.0, 0.3, 0.3), box(1.2, 4.2, 0.3, 0.3),
                   box(3.8, 0.8, 0.3, 0.3)};
  return env;
}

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
  TimedKeepOut t;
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

/// eval_jac_g against central differences of eval_g, eval_h against central differences of
/// the Lagrangian gradient, at a random point, with every kind of row present.
void checkDerivatives(const char *modelName, int dim) {
  const Model &m = *makeModel(modelName);
  Environment env = world(dim, 5);
  Obstacle sphere;
  sphere.type = Obstacle::Type::Sphere;
  sphere.center = {2.0, 2.0, dim == 3 ? 2.0 : 0.0};
  sphere.radius = 0.4;
  Obstacle b = box(3.0, 2.5, 0.3, 0.5);
  if (dim == 3)
    b.half.z() = 0.4, b.center.z() = 2.0;
  env.obstacles = {b, sphere};
  Motion other;
  other.radius = 0.2;
  for (int k = 0; k <= 10; ++k) {
    other.times.push_back(0.13 * k);
    other.pos.push_back({1.0 + 0.2 * k, 3.0 - 0.1 * k, dim == 3 ? 1.5 : 0.0});
  }
  const std::vector<Motion> motions = {other};
  detail::NlpSetup s;
  s.model = &m;
  s.steps = 6;
  s.t0 = 0.05;
  s.dtMin = 0.01;
  s.dtMax = 0.1;
  s.beta = 0.7;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  s.start = m.restState({1, 1, dim == 3 ? 1.0 : 0.0}, 0.3);
  s.goal = m.restState({3, 2, dim == 3 ? 2.0 : 0.0}, 1.0);
  s.goalRadius = 0.2;
  s.controlScale = Vec::Ones(m.controlDim());
  for (int j = 0; j < m.controlDim(); ++j)
    s.controlScale[j] = std::max(std::abs(m.controlLower()[j]), std::abs(m.controlUpper()[j]));
  s.stateLower = m.stateLower();
  s.stateUpper = m.stateUpper();
  s.obstacles = &env.obstacles;
  s.motions = &motions;
  // A box footprint: obstacle rows for each disc of its cover (turned by the state's angles).
  if (!m.footprint().isDisc())
    s.discs = m.footprint().cover().parts;
  for (int k = 1; k <= s.steps; ++k) {
    for (int d = -1; d < static_cast<int>(s.discs.size()); ++d) {
      s.obstacleRows.push_back({k, 0, 0.3, d});
      s.obstacleRows.push_back({k, 1, 0.3, d});
    }
    // Keep-out rows for the footprint centre and for each cover disc.
    for (int d = -1; d < static_cast<int>(s.discs.size()); ++d)
      s.clearanceRows.push_back({k, 0, {}, 0.5, 0.8, d});
  }
  for (int d = -1; d < static_cast<int>(s.discs.size()); ++d)
    s.clearanceRows.push_back({s.steps, -1, {2.5, 1.5, dim == 3 ? 1.0 : 0.0}, 0.4, 0.25, d});
  detail::TrajectoryNlp nlp(s, Deadline::never());
  const int n = nlp.numVariables(), ng = nlp.numConstraints();
  std::vector<double> z(static_cast<size_t>(n));
  for (int k = 0; k <= s.steps; ++k)
    for (int i = 0; i < m.stateDim(); ++i)
      z[static_cast<size_t>(nlp.stateIndex(k) + i)] = (i < dim ? 2.2 : 0.0) + (i < dim ? 1.5 : 0.5) * U(rng);
  for (int k = 0; k < s.steps; ++k)
    for (int j = 0; j < m.controlDim(); ++j)
      z[static_cast<size_t>(nlp.controlIndex(k) + j)] = 0.5 + 0.4 * U(rng);
  z.back() = 0.06;
  std::vector<double> lambda(static_cast<size_t>(ng));
  for (auto &l : lambda)
    l = U(rng);
  const double sigma = 0.8;

  Ipopt::Index nn, mm, nnzJ, nnzH;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(nn, mm, nnzJ, nnzH, style);
  std::vector<Ipopt::Index> jr(static_cast<size_t>(nnzJ)), jc(static_cast<size_t>(nnzJ));
  std::vector<Ipopt::Index> hr(static_cast<size_t>(nnzH)), hc(static_cast<size_t>(nnzH));
  nlp.eval_jac_g(n, z.data(), true, ng, nnzJ, jr.data(), jc.data(), nullptr);
  nlp.eval_h(n, z.data(), true, sigma, ng, lambda.data(), true, nnzH, hr.data(), hc.data(), nullptr);
  auto jacobian = [&](const std::vector<double> &x) {
    std::vector<double> v(static_cast<size_t>(nnzJ));
    nlp.eval_jac_g(n, x.data(), true, ng, nnzJ, nullptr, nullptr, v.data());
    Mat J = Mat::Zero(ng, n);
    for (size_t e = 0; e < v.size(); ++e)
      J(jr[e], jc[e]) += v[e];
    return J;
  };
  auto lagrangianGradient = [&](const std::vector<double> &x) {
    Vec g(n);
    nlp.eval_grad_f(n, x.data(), true, g.data());
    return Vec(sigma * g + jacobian(x).transpose() * Eigen::Map<const Vec>(lambda.data(), ng));
  };
  const Mat J = jacobian(z);
  std::vector<double> hv(static_cast<size_t>(nnzH));
  nlp.eval_h(n, z.data(), true, sigma, ng, lambda.data(), true, nnzH, nullptr, nullptr, hv.data());
  Mat H = Mat::Zero(n, n);
  for (size_t e = 0; e < hv.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);
    H(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e])
      H(hc[e], hr[e]) += hv[e];
  }
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(z[static_cast<size_t>(j)]));
    std::vector<double> zp = z, zm = z;
    zp[static_cast<size_t>(j)] += h;
    zm[static_cast<size_t>(j)] -= h;
    Vec gp(ng), gm(ng);
    nlp.eval_g(n, zp.data(), true, ng, gp.data());
    nlp.eval_g(n, zm.data(), true, ng, gm.data());
    const Vec fdJ = (gp - gm) / (2 * h);
    const Vec fdH = (lagrangianGradient(zp) - lagrangianGradient(zm)) / (2 * h);
    for (int i = 0; i < ng; ++i)
      ASSERT_NEAR(J(i, j), fdJ[i], 1e-5 * std::max(1.0, std::abs(fdJ[i]))) << "jacobian row " << i << " col " << j;
    for (int i = 0; i < n; ++i)
      ASSERT_NEAR(H(i, j), fdH[i], 2e-4 * std::max(1.0, std::abs(fdH[i]))) << "hessian " << i << ", " << j;
  }
}

TEST(OptimizerNlp, DerivativesUnicycle1) { checkDerivatives("unicycle1", 2); }
TEST(OptimizerNlp, DerivativesUnicycle2) { checkDerivatives("unicycle2", 2); }
TEST(OptimizerNlp, DerivativesDoubleIntegrator) { checkDerivatives("double_integrator", 2); }
TEST(OptimizerNlp, DerivativesQuadrotor) { checkDerivatives("quadrotor", 3); }
TEST(OptimizerNlp, DerivativesBoxUnicycle) { checkDerivatives("unicycle_first_order_0", 2); }
TEST(OptimizerNlp, DerivativesCarWithTrailer) { checkDerivatives("car_first_order_with_1_trailers_0", 2); }

/// A corridor 0.4 m wide: narrower than the 0.56 m covering disc of the 0.5 x 0.25 m box, wide
/// enough for the box lengthwise. The optimiser keeps the box's cover discs clear and the
/// checker, testing the box itself, accepts the answer.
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
  Instance inst;
  inst.env = env;
  for (const Vec &start : {p.query.start, parked.states.front()}) {
    RobotSpec rs;
    rs.model = makeModel("unicycle_first_order_0");
    rs.footprint = m.footprint();
    rs.radius = m.radius();
    rs.start = start;
    rs.goal = start;
    inst.robots.push_back(rs);
  }
  inst.robots[0].goal = p.query.goal;
  Solution sol;
  sol.result = {r.traj, parked};
  sol.solved = true;
  const CheckReport rep = checkSolution(inst, sol);
  EXPECT_TRUE(rep.valid()) << describe(rep.violations.front());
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
