// Car-like guides (car_guide.hpp): RRT-Connect (Kuffner & LaValle 2000) in OMPL's Dubins
// or Reeds-Shepp SE(2) space (the curves and their validity: car_curves.hpp), motions
// validated along the curve, seeded shortcutting by driving time, and a parameterisation
// that drives each curve piece in whole steps.
#include "karc/engine/guide/car_guide.hpp"

#include "karc/engine/guide/car_curves.hpp"
#include "karc/engine/guide/seeded_rrt_connect.hpp"
#include "karc/util/seed.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <random>

namespace karc {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// RRT-Connect iterations of the forward-only search before forward and reverse curves are
/// tried: work, so that the guide does not depend on how busy the machine is. Every
/// forward-only search that succeeded on the car instances did so within 131-1,248
/// iterations; the others ran to their clock (docs/karc.md, "Determinism").
constexpr int kForwardOnlyIterations = 2'000;
/// Wall-clock safety bound of the same search (about 30,000 iterations on a quiet core).
constexpr double kForwardOnlySeconds = 1.0;
/// Longest curve between two waypoints before shortcutting (more waypoints to cut between).
constexpr double kWaypointSpacing = 0.5;

using car::Curves;
using car::getPose;
using car::Piece;
using car::Pose;
using car::setPose;
using guide::SeededRrtConnect;

/// Uniform poses with their own seed, each position drawn again (up to 200 times) until
/// it is valid, as the other guides' sampler does.
class SeededPoseSampler : public ob::StateSampler {
public:
  SeededPoseSampler(const ob::StateSpace *space, std::uint_fast32_t seed, const Curves &c)
      : ob::StateSampler(space), c_(c) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State *state) override {
    const Environment &env = c_.env();
    Pose p;
    for (int t = 0; t < 200; ++t) {
      p.x = rng_.uniformReal(env.min.x(), env.max.x());
      p.y = rng_.uniformReal(env.min.y(), env.max.y());
      if (c_.valid(p))
        break;
    }
    p.yaw = rng_.uniformReal(-std::numbers::pi, std::numbers::pi);
    setPose(state, p);
  }
  // RRT-Connect samples uniformly only.
  void sampleUniformNear(ob::State *state, const ob::State *, double) override { sampleUniform(state); }
  void sampleGaussian(ob::State *state, const ob::State *, double) override { sampleUniform(state); }

private:
  const Curves &c_;
};

class CurveValidator : public ob::MotionValidator {
public:
  CurveValidator(const ob::SpaceInformationPtr &si, const Curves &c) : ob::MotionValidator(si), c_(c) {}
  bool checkMotion(const ob::State *a, const ob::State *b) const override {
    return c_.validMotion(getPose(a), getPose(b));
  }
  bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override {
    std::vector<Pose> poses;
    const size_t ok = c_.validPrefix(getPose(a), getPose(b), poses);
    if (ok == poses.size())
      return true;
    const size_t k = ok == 0 ? 0 : ok - 1;
    last.second = poses.size() > 1 ? static_cast<double>(k) / static_cast<double>(poses.size() - 1) : 0.0;
    if (last.first)
      setPose(last.first, k < poses.size() ? poses[k] : getPose(a));
    return false;
  }

private:
  const Curves &c_;
};

/// RRT-Connect between the poses, for at most maxIterations iterations (0: no limit); the
/// waypoints, or empty.
std::vector<Pose> rrtConnect(const Curves &c, const Pose &start, const Pose &goal, unsigned seed,
                             const Deadline &deadline, int maxIterations) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  const auto &space = c.space();
  auto count = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, count, &c](const ob::StateSpace *s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededPoseSampler>(s, mixSeed(seed, 1 + (*count)++), c);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&c](const ob::State *s) { return c.valid(getPose(s)); });
  si->setMotionValidator(std::make_shared<CurveValidator>(si, c));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), t(space);
  setPose(s.get(), start);
  setPose(t.get(), goal);
  pdef->setStartAndGoalStates(s, t);
  auto planner = std::make_shared<SeededRrtConnect>(si, mixSeed(seed, 0));
  planner->setProblemDefinition(pdef);
  planner->setup();
  planner->solveWithin(deadline, maxIterations);
  std::vector<Pose> path;
  if (!pdef->hasExactSolution())
    return path;
  for (const ob::State *st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    path.push_back(getPose(st));
  path.front() = start;
  path.back() = goal;
  return path;
}

double seconds(const Curves &c, const std::vector<Pose> &path, size_t from, size_t to) {
  double t = 0.0;
  for (size_t k = from; k < to; ++k)
    t += c.seconds(path[k], path[k + 1]);
  return t;
}

/// Waypoints along each curve at most kWaypointSpacing apart.
std::vector<Pose> densify(const Curves &c, const std::vector<Pose> &path) {
  std::vector<Pose> out{path.front()};
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const int n = std::max(1, static_cast<int>(std::ceil(c.length(path[k], path[k + 1]) / kWaypointSpacing)));
    std::vector<double> ts;
    for (int j = 1; j < n; ++j)
      ts.push_back(static_cast<double>(j) / n);
    for (const Pose &p : c.at(path[k], path[k + 1], ts))
      out.push_back(p);
    out.push_back(path[k + 1]);
  }
  return out;
}

/// Seeded shortcutting by driving time: from each kept waypoint to the farthest one a valid
/// curve reaches sooner, then curves between random pairs of waypoints (its own RNG, so the
/// result depends only on the seed).
std::vector<Pose> simplify(const Curves &c, std::vector<Pose> path, unsigned seed, const Deadline &deadline) {
  path = densify(c, path);
  auto cut = [&](size_t i, size_t j) {
    return c.seconds(path[i], path[j]) < seconds(c, path, i, j) - 1e-9 && c.validMotion(path[i], path[j]);
  };
  std::vector<Pose> greedy{path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t j = path.size() - 1;
    while (j > i + 1 && (deadline.expired() || !cut(i, j)))
      --j;
    greedy.push_back(path[j]);
    i = j;
  }
  path = std::move(greedy);
  std::mt19937_64 rng(mixSeed(seed, 2000));
  for (int tries = 0, fails = 0; tries < 200 && fails < 40 && path.size() > 2 && !deadline.expired(); ++tries) {
    std::uniform_int_distribution<size_t> pick(0, path.size() - 1);
    size_t i = pick(rng), j = pick(rng);
    if (i > j)
      std::swap(i, j);
    if (j < i + 2 || !cut(i, j)) {
      ++fails;
      continue;
    }
    fails = 0;
    path.erase(path.begin() + static_cast<long>(i) + 1, path.begin() + static_cast<long>(j));
  }
  return path;
}

int stepsFor(double seconds, double dt) {
  return seconds <= 0.0 ? 0 : std::max(1, static_cast<int>(std::ceil(seconds / dt - 1e-9)));
}

/// Drive the curves: each piece of one direction in whole steps of dt at no more than its
/// speed; headings continuous (no wrap between steps), the other components following
/// the car (Model::followState); the goal last, its angles reached the short way.
GuidePath parameterise(const Curves &c, const RobotQuery &q, const std::vector<Pose> &path, double dt) {
  const Model &m = *q.model;
  GuidePath g;
  g.dim = 2;
  Vec x = q.start;
  double yaw = m.heading(q.start);
  g.states.push_back(x);
  for (size_t e = 0; e + 1 < path.size(); ++e) {
    const double len = c.length(path[e], path[e + 1]);
    g.length += len;
    for (const Piece &p : c.pieces(path[e], path[e + 1])) {
      const double plen = (p.t1 - p.t0) * len;
      const int k = stepsFor(plen / c.speed(p.dir), dt);
      std::vector<double> ts;
      for (int j = 1; j <= k; ++j)
        ts.push_back(p.t0 + (p.t1 - p.t0) * j / k);
      for (const Pose &pose : c.at(path[e], path[e + 1], ts)) {
        yaw += wrapAngle(pose.yaw - yaw);
        x = m.followState(x, pose.position(), yaw, p.dir * plen / k);
        g.states.push_back(x);
      }
    }
  }
  Vec end = q.goal;
  for (int i : m.angleIndices())
    end[i] = x[i] + wrapAngle(q.goal[i] - x[i]);
  if (g.states.size() > 1)
    g.states.back() = end;
  else
    g.states.push_back(end);
  g.states.front() = q.start;
  for (size_t k = 0; k < g.states.size(); ++k)
    g.times.push_back(static_cast<double>(k) * dt);
  return g;
}

/// One curve family: the direct curve when it is valid, else RRT-Connect and shortcutting.
std::optional<GuidePath> planWith(const Curves &c, const RobotQuery &q, const Pose &start, const Pose &goal,
                                  const GuideOptions &opt, const Deadline &deadline, int maxIterations) {
  std::vector<Pose> path;
  if (c.validMotion(start, goal))
    path = {start, goal};
  else {
    path = rrtConnect(c, start, goal, opt.seed, deadline, maxIterations);
    if (path.empty())
      return std::nullopt;
    std::vector<Pose> simple = simplify(c, path, opt.seed, deadline);
    bool ok = true;
    for (size_t k = 0; ok && k + 1 < simple.size(); ++k)
      ok = c.validMotion(simple[k], simple[k + 1]);
    if (ok)
      path = std::move(simple);
  }
  return parameterise(c, q, path, opt.dt);
}

} // namespace

std::optional<GuidePath> planCarGuide(const Environment &env, const RobotQuery &q, const GuideOptions &opt) {
  const Model &m = *q.model;
  if (env.dim != 2 || m.minTurningRadius() <= 0.0)
    return std::nullopt;
  const Pose start{q.start[0], q.start[1], m.heading(q.start)}, goal{q.goal[0], q.goal[1], m.heading(q.goal)};
  // The centre keeps the same clearance as the other guides' (guide.cpp): the cover
  // discs' radius (the disc's for a disc robot) plus opt.clearance, less where a start
  // or goal has less.
  const double tight = std::min(env.obstacleDistance(start.position()), env.obstacleDistance(goal.position()));
  const double r = q.footprint.isDiscOfRadius() ? q.radius : std::min(q.footprint.coverRadius(), tight);
  const double clearance = std::max(r, std::min(r + opt.clearance, tight));
  const double rho = kCarGuideRadiusMargin * m.minTurningRadius();
  const double forward = m.cruiseSpeed(), backward = 0.8 * m.maxReverseSpeed();
  // Forward only first (a trailer is stable only forward), for kForwardOnlyIterations
  // (RRT-Connect spends all it is given where no forward path exists: a car facing a wall
  // closer than its turning circle) within a quarter of the time and at most
  // kForwardOnlySeconds; then forward and reverse, until three quarters of it, leaving the
  // rest for the caller's fallback.
  const double secs = opt.deadline.remaining();
  const Deadline forwardOnly = opt.deadline.sub(std::min(kForwardOnlySeconds, 0.25 * secs));
  const Deadline both = opt.deadline.sub(0.75 * secs);
  const Curves dubins(env, rho, false, clearance, forward, backward);
  if (auto g = planWith(dubins, q, start, goal, opt, forwardOnly, kForwardOnlyIterations))
    return g;
  if (backward <= 0.0)
    return std::nullopt;
  const Curves reeds(env, rho, true, clearance, forward, backward);
  return planWith(reeds, q, start, goal, opt, both, 0);
}

} // namespace karc
