// Car-like guides (car_guide.hpp): RRT-Connect (Kuffner & LaValle 2000) in OMPL's Dubins
// or Reeds-Shepp SE(2) space, motions validated along the curve, seeded shortcutting by
// driving time, and a parameterisation that drives each curve piece in whole steps.
#include "karc/engine/guide/car_guide.hpp"

#include "karc/util/seed.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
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

/// Arc length between the samples a motion is validated at.
constexpr double kValidationStep = 0.05;
/// Longest time the forward-only search may take before forward and reverse curves are tried.
constexpr double kForwardOnlySeconds = 1.0;
/// Longest curve between two waypoints before shortcutting (more waypoints to cut between).
constexpr double kWaypointSpacing = 0.5;

struct Pose {
  double x = 0.0, y = 0.0, yaw = 0.0;
  Eigen::Vector3d position() const { return {x, y, 0.0}; }
};

void setPose(ob::State *s, const Pose &p) {
  auto *se = s->as<ob::SE2StateSpace::StateType>();
  se->setXY(p.x, p.y);
  // OMPL's SO(2) bounds are [-pi, pi): pi itself counts as out of bounds.
  const double yaw = wrapAngle(p.yaw);
  se->setYaw(yaw >= std::numbers::pi ? yaw - 2.0 * std::numbers::pi : yaw);
}

Pose getPose(const ob::State *s) {
  const auto *se = s->as<ob::SE2StateSpace::StateType>();
  return {se->getX(), se->getY(), se->getYaw()};
}

/// Part of a curve driven in one direction: curve parameters t0 to t1, dir +1 forward, -1 reverse.
struct Piece {
  double t0 = 0.0, t1 = 1.0;
  int dir = 1;
};

/// One curve family of one turning radius and the guide's validity rule: the footprint
/// centre inside the workspace and `clearance` away from every obstacle along the curve.
class Curves {
public:
  Curves(const Environment &env, double rho, bool reverse, double clearance, double forward, double backward)
      : env_(env), rho_(rho), reverse_(reverse), clearance_(clearance), forward_(forward), backward_(backward) {
    if (reverse)
      space_ = reeds_ = std::make_shared<ob::ReedsSheppStateSpace>(rho);
    else
      space_ = dubins_ = std::make_shared<ob::DubinsStateSpace>(rho);
    ob::RealVectorBounds b(2);
    for (unsigned k = 0; k < 2; ++k) {
      b.setLow(k, env.min[k]);
      b.setHigh(k, env.max[k]);
    }
    space_->setBounds(b);
  }

  const std::shared_ptr<ob::SE2StateSpace> &space() const { return space_; }
  const Environment &env() const { return env_; }

  double length(const Pose &a, const Pose &b) const {
    ob::ScopedState<> sa(space_), sb(space_);
    setPose(sa.get(), a);
    setPose(sb.get(), b);
    return space_->distance(sa.get(), sb.get());
  }

  /// Poses at the curve parameters ts (in [0, 1]) of the curve from a to b.
  std::vector<Pose> at(const Pose &a, const Pose &b, const std::vector<double> &ts) const {
    ob::ScopedState<> sa(space_), sb(space_), out(space_);
    setPose(sa.get(), a);
    setPose(sb.get(), b);
    std::vector<Pose> poses;
    poses.reserve(ts.size());
    bool first = true;
    ob::ReedsSheppStateSpace::ReedsSheppPath rs;
    ob::DubinsStateSpace::DubinsPath dubins;
    for (double t : ts) {
      if (reverse_)
        reeds_->interpolate(sa.get(), sb.get(), t, first, rs, out.get());
      else
        dubins_->interpolate(sa.get(), sb.get(), t, first, dubins, out.get());
      poses.push_back(getPose(out.get()));
    }
    return poses;
  }

  /// The curve's pieces of one driving direction (one forward piece for Dubins curves).
  std::vector<Piece> pieces(const Pose &a, const Pose &b) const {
    if (!reverse_)
      return {Piece{}};
    ob::ScopedState<> sa(space_), sb(space_);
    setPose(sa.get(), a);
    setPose(sb.get(), b);
    const auto path = reeds_->reedsShepp(sa.get(), sb.get());
    std::vector<Piece> out;
    double s = 0.0;
    for (double l : path.length_) {
      if (std::abs(l) < 1e-12)
        continue;
      const int dir = l > 0 ? 1 : -1;
      const double t0 = s / path.totalLength_, t1 = (s + std::abs(l)) / path.totalLength_;
      if (!out.empty() && out.back().dir == dir)
        out.back().t1 = t1;
      else
        out.push_back({t0, t1, dir});
      s += std::abs(l);
    }
    if (out.empty())
      out.push_back(Piece{});
    out.back().t1 = 1.0;
    return out;
  }

  double speed(int dir) const { return dir > 0 ? forward_ : backward_; }

  /// Time to drive the curve from a to b: its forward length at the forward speed, its
  /// reverse length at the reverse speed.
  double seconds(const Pose &a, const Pose &b) const {
    const double len = length(a, b);
    double t = 0.0;
    for (const Piece &p : pieces(a, b))
      t += (p.t1 - p.t0) * len / speed(p.dir);
    return t;
  }

  bool valid(const Pose &p) const {
    return env_.inside(p.position()) && env_.collidingObstacle(p.position(), clearance_) < 0;
  }

  /// Number of leading samples of the curve a-b (kValidationStep apart) whose chords are
  /// clear, widened by the arc's sagitta so that the arc between two samples is clear too;
  /// the samples in `poses`. All samples: the motion is valid.
  size_t validPrefix(const Pose &a, const Pose &b, std::vector<Pose> &poses) const {
    const double len = length(a, b);
    if (!std::isfinite(len))
      return 0;
    const int n = std::max(1, static_cast<int>(std::ceil(len / kValidationStep)));
    std::vector<double> ts;
    for (int k = 0; k <= n; ++k)
      ts.push_back(static_cast<double>(k) / n);
    poses = at(a, b, ts);
    const double arc = len / n;
    const double sagitta = rho_ * (1.0 - std::cos(std::min(arc / (2.0 * rho_), std::numbers::pi / 2)));
    if (!valid(poses.front()))
      return 0;
    for (size_t k = 0; k + 1 < poses.size(); ++k)
      if (!env_.inside(poses[k + 1].position()) ||
          env_.collidingObstacle(poses[k].position(), poses[k + 1].position(), clearance_ + sagitta) >= 0)
        return k + 1;
    return poses.size();
  }

  bool validMotion(const Pose &a, const Pose &b) const {
    std::vector<Pose> poses;
    return validPrefix(a, b, poses) == poses.size();
  }

private:
  const Environment &env_;
  double rho_;
  bool reverse_;
  double clearance_, forward_, backward_;
  std::shared_ptr<ob::SE2StateSpace> space_;
  std::shared_ptr<ob::ReedsSheppStateSpace> reeds_; ///< space_ when reversing
  std::shared_ptr<ob::DubinsStateSpace> dubins_;    ///< space_ otherwise
};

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

class SeededRrtConnect : public og::RRTConnect {
public:
  SeededRrtConnect(const ob::SpaceInformationPtr &si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

/// RRT-Connect between the poses; the waypoints, or empty.
std::vector<Pose> rrtConnect(const Curves &c, const Pose &start, const Pose &goal, unsigned seed,
                             const Deadline &deadline) {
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
  planner->solve(ob::PlannerTerminationCondition([&deadline] { return deadline.expired(); }));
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
                                  const GuideOptions &opt, const Deadline &deadline) {
  std::vector<Pose> path;
  if (c.validMotion(start, goal))
    path = {start, goal};
  else {
    path = rrtConnect(c, start, goal, opt.seed, deadline);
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
  // Forward only first (a trailer is stable only forward), with a quarter of the time and
  // at most kForwardOnlySeconds (RRT-Connect spends all it is given where no forward path
  // exists: a car facing a wall closer than its turning circle); then forward and reverse,
  // until three quarters of it, leaving the rest for the caller's fallback.
  const double secs = opt.deadline.remaining();
  const Deadline forwardOnly = opt.deadline.sub(std::min(kForwardOnlySeconds, 0.25 * secs));
  const Deadline both = opt.deadline.sub(0.75 * secs);
  const Curves dubins(env, rho, false, clearance, forward, backward);
  if (auto g = planWith(dubins, q, start, goal, opt, forwardOnly))
    return g;
  if (backward <= 0.0)
    return std::nullopt;
  const Curves reeds(env, rho, true, clearance, forward, backward);
  return planWith(reeds, q, start, goal, opt, both);
}

} // namespace karc
