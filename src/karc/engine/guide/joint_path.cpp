// The guide's geometric search (joint_path.hpp): OMPL's RRT-Connect (Kuffner & LaValle 2000)
// with local seeds, so that concurrent planners are deterministic, and exact motion checks.
#include "karc/engine/guide/joint_path.hpp"

#include "karc/engine/guide/seeded_rrt_connect.hpp"
#include "karc/util/seed.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <mutex>
#include <random>

namespace karc::guide {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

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

} // namespace

std::vector<Config> rrtConnect(const Group &g, const Config &start, const Config &goal, unsigned seed,
                               const Deadline &deadline, int maxIterations) {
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
  planner->solveWithin(deadline, maxIterations);
  std::vector<Config> path;
  if (!pdef->hasExactSolution())
    return path;
  for (const ob::State *st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    path.push_back(toConfig(st, g));
  path.front() = start;
  path.back() = goal;
  return path;
}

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

} // namespace karc::guide
