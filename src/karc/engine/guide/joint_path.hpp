// The geometric search under the guide paths (guide.hpp): straight-line validity of joint
// configurations of one or several robots (footprint centres against the obstacles and each
// other), OMPL's RRT-Connect in the product of their position spaces with a seeded sampler
// and an exact motion validator, and seeded shortcutting of the waypoints.
#pragma once

#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <vector>

namespace karc::guide {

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

/// RRT-Connect in the product of the robots' position spaces, for at most maxIterations
/// iterations (0: no limit); the waypoints, or empty.
std::vector<Config> rrtConnect(const Group &g, const Config &start, const Config &goal, unsigned seed,
                               const Deadline &deadline, int maxIterations = 0);

/// Seeded shortcutting: greedy waypoint skipping, then straight connections between random
/// points along the path (its own RNG, so the result depends only on the seed).
std::vector<Config> simplify(const Group &g, std::vector<Config> path, unsigned seed, const Deadline &deadline);

} // namespace karc::guide
