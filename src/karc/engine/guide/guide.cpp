// Kinematic guide paths (K-ARC Alg. 1 lines 2-5): OMPL's RRT-Connect (Kuffner & LaValle 2000)
// for the footprint centres in the workspace box (one robot, or several in the product of
// their position spaces), exact segment validation, seeded shortcutting, and a
// time-parameterisation in whole steps of opt.dt so that the sampled states move exactly
// along the validated straight segments.
//
// RRT-Connect rather than PRM: a guide is a single query, and the bidirectional tree
// answers it without building a roadmap first, in well under a millisecond in open
// workspaces and still quickly in narrow passages.
#include "karc/engine/guide/guide.hpp"

#include "karc/engine/guide/car_guide.hpp"

#include "karc/util/parallel.hpp"
#include "karc/util/seed.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

namespace karc {

std::vector<Eigen::Vector3d> GuidePath::positions() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(states.size());
  for (const auto &x : states) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p.head(dim) = x.head(dim);
    out.push_back(p);
  }
  return out;
}

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Config = std::vector<Eigen::Vector3d>; ///< one footprint centre per robot

/// Validity of joint configurations and straight joint motions.
struct Group {
  const Environment *env = nullptr;
  int dim = 2;
  std::vector<double> radius;   ///< against each other (passRadius)
  std::vector<double> obstacle; ///< required obstacle clearance per robot (radius + margin)
  double pairMargin = 0.0;      ///< extra robot-robot clearance

  size_t size() const { return radius.size(); }
  double pairLimit(size_t i, size_t j) const { return radius[i] + radius[j] + pairMargin; }

  bool valid(const Config &c) const {
    for (size_t i = 0; i < size(); ++i)
      if (!env->inside(c[i]) || env->collidingObstacle(c[i], obstacle[i]) >= 0)
        return false;
    for (size_t i = 0; i < size(); ++i)
      for (size_t j = i + 1; j < size(); ++j)
        if ((c[i] - c[j]).norm() < pairLimit(i, j))
          return false;
    return true;
  }

  /// Both ends inside (the workspace box is convex), every footprint clear of the obstacles
  /// along its segment, every pair apart along the simultaneous linear motion.
  bool validMotion(const Config &a, const Config &b) const {
    for (size_t i = 0; i < size(); ++i)
      if (!env->inside(a[i]) || !env->inside(b[i]) || env->collidingObstacle(a[i], b[i], obstacle[i]) >= 0)
        return false;
    for (size_t i = 0; i < size(); ++i)
      for (size_t j = i + 1; j < size(); ++j)
        if (closestApproach(a[j] - a[i], b[j] - b[i], pairLimit(i, j)).firstBelow >= 0)
          return false;
    return true;
  }
};

Config lerp(const Config &a, const Config &b, double s) {
  Config c(a.size());
  for (size_t i = 0; i < a.size(); ++i)
    c[i] = a[i] + s * (b[i] - a[i]);
  return c;
}

/// Sum over robots of the distance their centres travel.
double cost(const Config &a, const Config &b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    d += (b[i] - a[i]).norm();
  return d;
}

Config toConfig(const ob::State *s, const Group &g) {
  const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  Config c(g.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < g.size(); ++i)
    for (int k = 0; k < g.dim; ++k)
      c[i][k] = v[static_cast<int>(i) * g.dim + k];
  return c;
}

void fromConfig(const Config &c, const Group &g, ob::State *s) {
  double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (size_t i = 0; i < g.size(); ++i)
    for (int k = 0; k < g.dim; ++k)
      v[static_cast<int>(i) * g.dim + k] = c[i][k];
}

/// Uniform sampler with its own seed (OMPL's global seed cannot make concurrent planners
/// deterministic) that draws each robot's position again, up to kFreeTries times, until it
/// is clear of the obstacles: in a corridor barely wider than a robot, uniform joint
/// samples almost never have every robot in free space, and RRT-Connect stalls.
class SeededSampler : public ob::RealVectorStateSampler {
public:
  SeededSampler(const ob::StateSpace *space, std::uint_fast32_t seed, const Group &g)
      : ob::RealVectorStateSampler(space), g_(g) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State *state) override {
    static constexpr int kFreeTries = 200;
    const ob::RealVectorBounds &b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < g_.size(); ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int t = 0; t < kFreeTries; ++t) {
        for (int k = 0; k < g_.dim; ++k) {
          const auto d = static_cast<unsigned>(static_cast<int>(i) * g_.dim + k);
          p[k] = v[d] = rng_.uniformReal(b.low[d], b.high[d]);
        }
        if (g_.env->collidingObstacle(p, g_.obstacle[i]) < 0)
          break;
      }
    }
  }

private:
  const Group &g_;
};

class SeededRrtConnect : public og::RRTConnect {
public:
  SeededRrtConnect(const ob::SpaceInformationPtr &si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class ExactMotionValidator : public ob::MotionValidator {
public:
  ExactMotionValidator(const ob::SpaceInformationPtr &si, const Group &g) : ob::MotionValidator(si), g_(g) {}
  bool checkMotion(const ob::State *a, const ob::State *b) const override {
    return g_.validMotion(toConfig(a, g_), toConfig(b, g_));
  }
  bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override {
    const Config ca = toConfig(a, g_), cb = toConfig(b, g_);
    if (g_.validMotion(ca, cb))
      return true;
    // Validity of the prefix a-(a + s(b - a)) is monotone in s: bisect for the last valid s.
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g_.validMotion(ca, lerp(ca, cb, mid)) ? lo : hi) = mid;
    }
    last.second = lo;
    if (last.first)
      fromConfig(lerp(ca, cb, lo), g_, last.first);
    return false;
  }

private:
  const Group &g_;
};

/// RRT-Connect in the product of the robots' position spaces; the waypoints, or empty.
std::vector<Config> rrtConnect(const Group &g, const Config &start, const Config &goal, unsigned seed,
                               const Deadline &deadline) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  const int n = static_cast<int>(g.size()) * g.dim;
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, g.env->min[i % g.dim]);
    bounds.setHigh(i, g.env->max[i % g.dim]);
  }
  space->setBounds(bounds);
  // Every sampler OMPL allocates gets a seed derived from ours, in allocation order.
  auto count = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, count, &g](const ob::StateSpace *s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, mixSeed(seed, 1 + (*count)++), g);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&g](const ob::State *s) { return g.valid(toConfig(s, g)); });
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, g));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), t(space);
  fromConfig(start, g, s.get());
  fromConfig(goal, g, t.get());
  pdef->setStartAndGoalStates(s, t);
  auto planner = std::make_shared<SeededRrtConnect>(si, mixSeed(seed, 0));
  planner->setProblemDefinition(pdef);
  planner->setup();
  planner->solve(ob::PlannerTerminationCondition([&deadline] { return deadline.expired(); }));
  std::vector<Config> path;
  if (!pdef->hasExactSolution())
    return path;
  for (const ob::State *st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    path.push_back(toConfig(st, g));
  path.front() = start;
  path.back() = goal;
  return path;
}

/// Keep only waypoints that cannot be skipped: from each kept waypoint jump to the farthest visible one.
std::vector<Config> skipVisible(const Group &g, const std::vector<Config> &path) {
  std::vector<Config> out{path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !g.validMotion(path[i], path[j]))
      --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

/// Seeded shortcutting: greedy waypoint skipping, then straight connections between random
/// points along the path (its own RNG, so the result depends only on the seed).
std::vector<Config> simplify(const Group &g, std::vector<Config> path, unsigned seed, const Deadline &deadline) {
  path = skipVisible(g, path);
  std::mt19937_64 rng(mixSeed(seed, 1000));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int tries = 0, fails = 0; tries < 200 && fails < 40 && path.size() > 2 && !deadline.expired(); ++tries) {
    std::vector<double> cum{0.0};
    for (size_t k = 0; k + 1 < path.size(); ++k)
      cum.push_back(cum.back() + cost(path[k], path[k + 1]));
    auto pointAt = [&](double s, size_t &seg) {
      seg =
          std::min(static_cast<size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1, path.size() - 2);
      const double len = cum[seg + 1] - cum[seg];
      return lerp(path[seg], path[seg + 1], len > 0 ? (s - cum[seg]) / len : 0.0);
    };
    double s1 = uni(rng) * cum.back(), s2 = uni(rng) * cum.back();
    if (s1 > s2)
      std::swap(s1, s2);
    size_t k1 = 0, k2 = 0;
    const Config a = pointAt(s1, k1), b = pointAt(s2, k2);
    // Only worth it when a corner lies between the two points and the straight line is shorter.
    if (k1 == k2 || cost(a, b) >= s2 - s1 - 1e-9 || !g.validMotion(a, b)) {
      ++fails;
      continue;
    }
    fails = 0;
    std::vector<Config> next(path.begin(), path.begin() + static_cast<long>(k1) + 1);
    next.push_back(a);
    next.push_back(b);
    next.insert(next.end(), path.begin() + static_cast<long>(k2) + 1, path.end());
    path = std::move(next);
  }
  return skipVisible(g, path);
}

int stepsFor(double seconds, double dt) {
  return seconds <= 0.0 ? 0 : std::max(1, static_cast<int>(std::ceil(seconds / dt - 1e-9)));
}

/// A stretch of the common clock: every robot moves linearly from `from` to `to` (or stands)
/// while its heading turns linearly from yaw0 to yaw1, in `steps` steps.
struct Phase {
  int steps = 0;
  Config from, to;
  std::vector<double> yaw0, yaw1;
};

/// Time-parameterise joint waypoints: turn in place where a robot's travel direction changes
/// (unicycles), translate at cruise speed (each edge takes its slowest robot's time), turn to
/// the goal headings at the end. Durations are rounded up to whole steps so that the sampled
/// states lie exactly on the validated straight joint motions.
std::vector<GuidePath> parameterise(const std::vector<RobotQuery> &qs, const std::vector<Config> &path, double dt) {
  const size_t n = qs.size();
  std::vector<double> yaw(n);
  for (size_t i = 0; i < n; ++i)
    yaw[i] = qs[i].model->heading(qs[i].start);
  std::vector<Phase> phases;
  auto turnTo = [&](const Config &at, const std::vector<double> &target) {
    double secs = 0.0;
    for (size_t i = 0; i < n; ++i)
      if (target[i] != yaw[i])
        secs = std::max(secs, std::abs(target[i] - yaw[i]) / qs[i].model->maxTurnRate());
    if (const int k = stepsFor(secs, dt); k > 0)
      phases.push_back({k, at, at, yaw, target});
    yaw = target;
  };
  for (size_t e = 0; e + 1 < path.size(); ++e) {
    std::vector<double> target = yaw;
    double secs = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const Model &m = *qs[i].model;
      const Eigen::Vector3d d = path[e + 1][i] - path[e][i];
      secs = std::max(secs, d.norm() / m.cruiseSpeed());
      if (m.workspaceDim() == 2 && m.maxTurnRate() > 0 && d.norm() > 1e-12)
        target[i] = yaw[i] + wrapAngle(std::atan2(d.y(), d.x()) - yaw[i]);
    }
    turnTo(path[e], target);
    if (const int k = stepsFor(secs, dt); k > 0)
      phases.push_back({k, path[e], path[e + 1], yaw, yaw});
  }
  std::vector<double> target = yaw;
  for (size_t i = 0; i < n; ++i)
    if (qs[i].model->maxTurnRate() > 0)
      target[i] = yaw[i] + wrapAngle(qs[i].model->heading(qs[i].goal) - yaw[i]);
  turnTo(path.back(), target);

  std::vector<GuidePath> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Model &m = *qs[i].model;
    GuidePath &g = out[i];
    g.dim = m.workspaceDim();
    for (size_t e = 0; e + 1 < path.size(); ++e)
      g.length += (path[e + 1][i] - path[e][i]).norm();
    for (const Phase &ph : phases) {
      const double secs = ph.steps * dt;
      const Eigen::Vector3d v = (ph.to[i] - ph.from[i]) / secs;
      const double w = (ph.yaw1[i] - ph.yaw0[i]) / secs;
      for (int k = 0; k < ph.steps; ++k) {
        const double s = static_cast<double>(k) / ph.steps;
        g.states.push_back(
            m.movingState(ph.from[i] + s * (ph.to[i] - ph.from[i]), ph.yaw0[i] + s * (ph.yaw1[i] - ph.yaw0[i]), v, w));
      }
    }
    // The goal, unless its heading differs from the continuous one by whole turns.
    const double last = yaw[i];
    g.states.push_back(std::abs(last - m.heading(qs[i].goal)) < 1e-12 ? qs[i].goal
                                                                      : m.restState(m.position(qs[i].goal), last));
    g.states.front() = qs[i].start;
    for (size_t k = 0; k < g.states.size(); ++k)
      g.times.push_back(static_cast<double>(k) * dt);
  }
  return out;
}

std::optional<std::vector<GuidePath>> plan(const Environment &env, const std::vector<RobotQuery> &qs,
                                           const GuideOptions &opt) {
  if (qs.empty())
    return std::vector<GuidePath>{};
  Group g;
  g.env = &env;
  g.dim = env.dim;
  Config start, goal;
  for (const auto &q : qs) {
    start.push_back(q.model->position(q.start));
    goal.push_back(q.model->position(q.goal));
    // The margin shrinks where a start or goal is closer than that to an obstacle.
    const double tight = std::min(env.obstacleDistance(start.back()), env.obstacleDistance(goal.back()));
    g.radius.push_back(passRadius(q.footprint, q.radius));
    // A box footprint's centre path keeps its cover discs' radius from the obstacles (the
    // optimiser then keeps each cover disc clear), or less where a start or goal has less.
    const bool disc = q.footprint.isDiscOfRadius();
    const double r = disc ? q.radius : std::min(q.footprint.coverRadius(), tight);
    g.obstacle.push_back(std::max(r, std::min(r + opt.clearance, tight)));
  }
  g.pairMargin = opt.clearance;
  for (size_t i = 0; i < qs.size(); ++i)
    for (size_t j = i + 1; j < qs.size(); ++j) {
      const double r = g.radius[i] + g.radius[j];
      g.pairMargin = std::min({g.pairMargin, (start[i] - start[j]).norm() - r, (goal[i] - goal[j]).norm() - r});
    }
  g.pairMargin = std::max(0.0, g.pairMargin);
  if (!g.valid(start) || !g.valid(goal))
    return std::nullopt;
  std::vector<Config> path;
  if (g.validMotion(start, goal))
    path = {start, goal};
  else {
    path = rrtConnect(g, start, goal, opt.seed, opt.deadline);
    if (path.empty())
      return std::nullopt;
    path = simplify(g, std::move(path), opt.seed, opt.deadline);
  }
  return parameterise(qs, path, opt.dt);
}

} // namespace

std::optional<GuidePath> planGuide(const Environment &env, const RobotQuery &q, const GuideOptions &opt) {
  // A car-like robot follows curves it can drive; straight pieces and turns on the spot
  // where none is found in time.
  if (q.model->minTurningRadius() > 0.0)
    if (auto c = planCarGuide(env, q, opt))
      return c;
  auto r = plan(env, {q}, opt);
  if (!r)
    return std::nullopt;
  return std::move(r->front());
}

std::optional<std::vector<GuidePath>> planGroupGuide(const Environment &env, const std::vector<RobotQuery> &qs,
                                                     const GuideOptions &opt) {
  return plan(env, qs, opt);
}

std::vector<std::optional<GuidePath>> planGuides(const Instance &inst, unsigned seed, const Deadline &deadline,
                                                 int threads) {
  const int n = static_cast<int>(inst.robots.size());
  std::vector<std::optional<GuidePath>> out(static_cast<size_t>(n));
  parallelFor(n, resolveThreads(threads), [&](int i) {
    GuideOptions g;
    g.seed = seed * 7919u + static_cast<unsigned>(i);
    g.deadline = deadline;
    out[static_cast<size_t>(i)] = planGuide(inst.env, queryOf(inst, i), g);
  });
  return out;
}

} // namespace karc
