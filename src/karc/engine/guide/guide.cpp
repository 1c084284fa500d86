// Kinematic guide paths (K-ARC Alg. 1 lines 2-5): the footprint centres' path in the
// workspace box (one robot, or several in the product of their position spaces) from the
// geometric search of joint_path.hpp, and its time-parameterisation in whole steps of
// opt.dt so that the sampled states move exactly along the validated straight segments.
//
// RRT-Connect rather than PRM: a guide is a single query, and the bidirectional tree
// answers it without building a roadmap first, in well under a millisecond in open
// workspaces and still quickly in narrow passages.
#include "karc/engine/guide/guide.hpp"

#include "karc/engine/guide/car_guide.hpp"
#include "karc/engine/guide/joint_path.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace karc {

namespace {

using guide::Config;
using guide::Group;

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
    path = guide::rrtConnect(g, start, goal, opt.seed, opt.deadline, opt.maxIterations);
    if (path.empty())
      return std::nullopt;
    path = guide::simplify(g, std::move(path), opt.seed, opt.deadline);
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
