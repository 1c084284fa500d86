#include "karc/engine/sipp/sipp.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace karc {
namespace {

Environment box(double x0, double y0, double x1, double y1) {
  Environment env;
  env.dim = 2;
  env.min = {x0, y0, 0.0};
  env.max = {x1, y1, 0.0};
  return env;
}

Vec state(double x, double y, double th) {
  Vec s(3);
  s << x, y, th;
  return s;
}

/// Vertices (0,0), (1,0), ..., (n-1,0) heading +x; edges forward and backward between
/// neighbours at full speed: 20 steps of 0.1 s, 2 s per edge.
Roadmap lineRoadmap(const Environment &env, const Model &model, double radius, int n) {
  std::vector<Vec> states;
  std::vector<RoadmapMotion> motions;
  for (int i = 0; i < n; ++i)
    states.push_back(state(i, 0.0, 0.0));
  Vec fwd(2), bwd(2);
  fwd << 0.5, 0.0;
  bwd << -0.5, 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    motions.push_back({i, i + 1, std::vector<Vec>(20, fwd), std::vector<double>(20, 0.1)});
    motions.push_back({i + 1, i, std::vector<Vec>(20, bwd), std::vector<double>(20, 0.1)});
  }
  return buildRoadmap(env, model, radius, states, motions);
}

/// q on the roadmap rm in env, no keep-outs yet.
SippProblem sippProblem(const Environment &env, const Roadmap &rm, const RobotQuery &q) {
  SippProblem p;
  p.env = &env;
  p.roadmap = &rm;
  p.query = q;
  return p;
}

/// The result passes the checker and keeps clear of every keep-out (checked here with the
/// checker's continuous-time clearance).
void expectValid(const Environment &env, const RobotQuery &q, const SippProblem &p, const SippResult &r) {
  ASSERT_TRUE(r.success) << r.status;
  for (const auto &v : checkTrajectory(env, q, r.traj, 0, p.t0))
    ADD_FAILURE() << describe(v);
  const Motion m = motionOf(*q.model, r.traj, q.radius, p.t0);
  for (const auto &k : p.keepOuts) {
    const double until = std::min(k.t1, std::max(k.t0, m.end()) + 1.0); // an endless keep-out: past the arrival
    Motion disc;
    disc.pos = {k.center, k.center};
    disc.times = {k.t0, until};
    disc.radius = k.radius;
    EXPECT_GE(minClearance(m, disc, k.t0, until), -1e-9);
  }
  EXPECT_NEAR(r.arrival, p.t0 + r.traj.duration(), 1e-9);
}

struct LineFixture {
  Environment env = box(-1.0, -1.0, 5.0, 1.0);
  ModelPtr model = makeModel("unicycle1");
  RobotQuery q{model.get(), 0.28, state(0, 0, 0), state(3, 0, 0), 0.2};
  Roadmap rm = lineRoadmap(env, *model, 0.28, 4);
  SippProblem problem() const { return sippProblem(env, rm, q); }
};

TEST(Sipp, WaitsForAKeepOutToPassAndArrivesAtTheEarliestTime) {
  LineFixture f;
  SippProblem p = f.problem();
  p.keepOuts.push_back({{2.0, 0.0, 0.0}, 0.2, 0.0, 5.0});
  const SippResult r = planSipp(p);
  expectValid(f.env, f.q, p, r);
  // The footprint may reach x = 2 - 0.48 (keep-out radius + robot radius) at t = 5 at the
  // earliest, and then drives on to x = 3 at 0.5 m/s; the margins are the planner's.
  const double edgeX = 2.0 - 0.48 - kSippSpaceMargin;
  EXPECT_NEAR(r.arrival, 5.0 + kSippTimeMargin + (3.0 - edgeX) / 0.5, 1e-9);
  EXPECT_EQ(r.goalVertex, 3);
  bool waited = false;
  for (const auto &u : r.traj.actions)
    waited |= u.isZero();
  EXPECT_TRUE(waited);
}

TEST(Sipp, DoesNotFinishAtAGoalThatAKeepOutCoversLater) {
  LineFixture f;
  SippProblem p = f.problem();
  const SippResult free = planSipp(p);
  expectValid(f.env, f.q, p, free);
  EXPECT_NEAR(free.arrival, 6.0, 1e-9);

  p.keepOuts.push_back({{3.0, 0.0, 0.0}, 0.2, 10.0, 12.0});
  const SippResult r = planSipp(p);
  expectValid(f.env, f.q, p, r);
  // Arriving at 6 and staying would meet the keep-out at t = 10: the robot must come within
  // 0.48 of the goal only after t = 12.
  EXPECT_NEAR(r.arrival, 12.0 + kSippTimeMargin + (0.48 + kSippSpaceMargin) / 0.5, 1e-9);
}

TEST(Sipp, StartTimeIsAbsolute) {
  LineFixture f;
  SippProblem p = f.problem();
  p.t0 = 4.0;
  p.keepOuts.push_back({{2.0, 0.0, 0.0}, 0.2, 0.0, 5.0});
  const SippResult r = planSipp(p);
  expectValid(f.env, f.q, p, r);
  // Starting at t0 = 4 the footprint reaches x = 1.52 only at t = 7.04, after the keep-out.
  EXPECT_NEAR(r.arrival, 10.0, 1e-9);
}

TEST(Sipp, WaitsOnlyWhereTheModelCanHoldStill) {
  // Double integrator: accelerate from rest at A to B, cruise to C, brake to rest at D.
  // B and C are moving states, so a wait for the keep-out between them must happen at A.
  const Environment env = box(-1.0, -1.0, 3.0, 1.0);
  const ModelPtr m = makeModel("double_integrator");
  Vec a(4), acc(2), coast(2), brake(2);
  a << 0.0, 0.0, 0.0, 0.0;
  acc << 2.0, 0.0;
  coast << 0.0, 0.0;
  brake << -2.0, 0.0;
  const std::vector<double> ramp(5, 0.05);
  const Vec b = integrateControls(*m, a, std::vector<Vec>(5, acc), ramp).states.back();
  const Vec c = integrateControls(*m, b, std::vector<Vec>(20, coast), std::vector<double>(20, 0.1)).states.back();
  const Vec d = integrateControls(*m, c, std::vector<Vec>(5, brake), ramp).states.back();
  const Roadmap rm = buildRoadmap(env, *m, 0.1, {a, b, c, d},
                                  {{0, 1, std::vector<Vec>(5, acc), ramp},
                                   {1, 2, std::vector<Vec>(20, coast), std::vector<double>(20, 0.1)},
                                   {2, 3, std::vector<Vec>(5, brake), ramp}});
  ASSERT_EQ(rm.numEdges(), 3u);
  const RobotQuery q{m.get(), 0.1, a, d, 0.2};
  SippProblem p = sippProblem(env, rm, q);
  EXPECT_NEAR(planSipp(p).arrival, 2.5, 1e-9);

  p.keepOuts.push_back({{0.8, 0.0, 0.0}, 0.1, 0.0, 3.0});
  const SippResult r = planSipp(p);
  expectValid(env, q, p, r);
  // Cruising at 0.5 m/s from x = b[0] (0.25 s after leaving A), the footprint reaches
  // x = 0.8 - 0.2 at t = 3.
  const double depart = 3.0 + kSippTimeMargin - 0.25 - (0.6 - kSippSpaceMargin - b[0]) / 0.5;
  EXPECT_NEAR(r.arrival, depart + 2.5, 1e-9);
  for (size_t k = 0; k < r.traj.steps(); ++k)
    if (r.traj.states[k + 1] == r.traj.states[k])
      EXPECT_EQ(r.traj.states[k], a) << "held still at step " << k;
}

struct LatticeFixture {
  Environment env = [] {
    Environment e = box(0.0, 0.0, 4.0, 3.0);
    Obstacle o;
    o.type = Obstacle::Type::Box;
    o.center = {2.0, 1.5, 0.0};
    o.half = {0.3, 0.6, 0.0};
    e.obstacles.push_back(o);
    return e;
  }();
  ModelPtr model = makeModel("unicycle1");
  RobotQuery q{model.get(), 0.28, state(0.5, 1.5, 0.0), state(3.5, 1.5, 0.0), 0.2};
  Roadmap rm = buildUnicycleLattice(env, q);
  SippProblem problem() const { return sippProblem(env, rm, q); }
};

TEST(Sipp, LatticeEdgesAreFreeEulerMotionsBetweenTheirVertices) {
  LatticeFixture f;
  ASSERT_GT(f.rm.numEdges(), 1000u);
  EXPECT_EQ(f.rm.vertex(0), f.q.start);
  for (size_t e = 0; e < f.rm.numEdges(); ++e) {
    const RoadmapEdge &edge = f.rm.edge(static_cast<int>(e));
    EXPECT_TRUE(edge.motion.states.front() == f.rm.vertex(edge.from));
    EXPECT_LE(f.model->distance(edge.motion.states.back(), f.rm.vertex(edge.to)), kRoadmapTolerance);
    EXPECT_TRUE(motionIsFree(f.env, *f.model, f.q.radius, edge.motion));
  }
}

TEST(Sipp, LatticePathAvoidsObstacleAndKeepOuts) {
  LatticeFixture f;
  SippProblem p = f.problem();
  const SippResult free = planSipp(p);
  expectValid(f.env, f.q, p, free);

  // Block both ways around the obstacle for a while.
  p.keepOuts.push_back({{2.0, 0.55, 0.0}, 0.3, 0.0, 12.0});
  p.keepOuts.push_back({{2.0, 2.45, 0.0}, 0.3, 4.0, 9.0});
  p.keepOuts.push_back({{3.0, 1.5, 0.0}, 0.2, 0.0, 3.0});
  const SippResult r = planSipp(p);
  expectValid(f.env, f.q, p, r);
  // Constraints can only delay the earliest arrival.
  EXPECT_GE(r.arrival, free.arrival - 1e-9);
  EXPECT_LE(f.model->distance(r.traj.states.back(), f.q.goal), f.q.goalTolerance);
}

TEST(Sipp, TimeToGoalIsTheDriveAlongTheRoadmap) {
  LineFixture f;
  const std::vector<double> t = timeToGoal(f.rm, f.q);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0], 6.0, 1e-9); // three edges of 2 s to the goal vertex (3, 0)
  EXPECT_NEAR(t[1], 4.0, 1e-9);
  EXPECT_EQ(t[3], 0.0);
  // A vertex with no edge to the goal is out of reach.
  Roadmap rm = f.rm;
  const int island = rm.addVertex(state(4.5, 0.0, 0.0));
  EXPECT_EQ(timeToGoal(rm, f.q)[static_cast<size_t>(island)], std::numeric_limits<double>::infinity());
}

TEST(Sipp, TimeToGoalHeuristicKeepsTheEarliestArrival) {
  LatticeFixture f;
  SippProblem p = f.problem();
  p.keepOuts.push_back({{2.0, 0.55, 0.0}, 0.3, 0.0, 12.0});
  p.keepOuts.push_back({{2.0, 2.45, 0.0}, 0.3, 4.0, 9.0});
  const SippResult plain = planSipp(p);
  const std::vector<double> toGoal = timeToGoal(f.rm, f.q);
  p.timeToGoal = &toGoal;
  const SippResult guided = planSipp(p);
  expectValid(f.env, f.q, p, guided);
  EXPECT_NEAR(guided.arrival, plain.arrival, 1e-9); // an admissible, consistent heuristic
  EXPECT_LT(guided.expansions, plain.expansions);
}

TEST(Sipp, NoPathWhenTheGoalIsBlockedForever) {
  LatticeFixture f;
  SippProblem p = f.problem();
  p.keepOuts.push_back({{3.5, 1.5, 0.0}, 0.3, 5.0, std::numeric_limits<double>::infinity()});
  const SippResult r = planSipp(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "no path");
  EXPECT_GT(r.expansions, 100);
}

TEST(Sipp, StopsAtTheDeadline) {
  LatticeFixture f;
  SippProblem p = f.problem();
  p.deadline = Deadline(0.0);
  const SippResult r = planSipp(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "deadline");
}

TEST(Roadmap, RejectsMotionsThatMissTheirTarget) {
  const ModelPtr m = makeModel("unicycle1");
  Roadmap rm(*m);
  rm.addVertex(state(0, 0, 0));
  rm.addVertex(state(1, 0, 0));
  Vec u(2);
  u << 0.5, 0.0;
  EXPECT_THROW(rm.addEdge(0, 1, integrateControls(*m, rm.vertex(0), {u}, {0.1})), std::invalid_argument);
  EXPECT_EQ(
      rm.addEdge(0, 1, integrateControls(*m, rm.vertex(0), std::vector<Vec>(20, u), std::vector<double>(20, 0.1))), 0);
}

/// A box robot at (1, 1) heading +x and the cover discs of a box parked beside it, 0.35 m
/// between the centre lines: the covering disc (0.28 m) would be blocked for the keep-outs'
/// whole interval, the robot's own cover discs are clear; 0.25 m apart the boxes touch and
/// the cover discs say so.
TEST(Sipp, BoxBesideABoxIsSafeWhereItsCoveringDiscIsNot) {
  const Model &m = *makeModel("unicycle_first_order_0");
  const Footprint &f = m.footprint();
  auto parked = [&](double gap) {
    Trajectory t;
    t.states = {state(1, 1 + gap, 0)};
    std::vector<KeepOut> out;
    for (const Motion &d : discMotions(motionOf(m, f, t, m.radius())))
      out.push_back({d.pos.front(), d.radius, 0.0, 5.0});
    return out;
  };
  const Vec x = state(1, 1, 0);
  const auto beside = parked(0.35);
  ASSERT_EQ(beside.size(), 3u);
  EXPECT_EQ(safeIntervals(m.position(x), m.radius(), beside).front().hi, 0.0 - kSippTimeMargin);
  const auto free = safeIntervals(m, f, m.radius(), x, beside);
  ASSERT_EQ(free.size(), 1u);
  EXPECT_EQ(free.front().lo, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(free.front().hi, std::numeric_limits<double>::infinity());
  Trajectory stay;
  stay.states = {x, x};
  stay.actions = {Vec::Zero(2)};
  stay.durations = {0.1};
  EXPECT_EQ(keepOutViolated(m, f, m.radius(), stay, 0.0, beside), -1);
  EXPECT_GE(keepOutViolated(m, m.radius(), stay, 0.0, beside), 0);
  EXPECT_EQ(safeIntervals(m, f, m.radius(), x, parked(0.25)).size(), 2u);
}

} // namespace
} // namespace karc
