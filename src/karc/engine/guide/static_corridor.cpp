#include "karc/engine/guide/static_corridor.hpp"

#include "karc/engine/guide/search_keys.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc::corridor {

std::unordered_map<std::int64_t, int> staticDistances(const Environment &env, const Grid &grid, const GoalRegion &goal,
                                                      const std::vector<Eigen::Vector3d> &path, double width,
                                                      double clearance, const std::vector<Eigen::Vector3i> &moves,
                                                      int maxSteps, const Deadline &deadline) {
  std::unordered_map<std::int64_t, bool> valid;
  const auto ok = [&](const Eigen::Vector3i &c) {
    const std::int64_t key = pack(c);
    if (auto it = valid.find(key); it != valid.end())
      return it->second;
    const Eigen::Vector3d q = grid.at(c);
    bool in = env.inside(q) && env.collidingObstacle(q, clearance) < 0;
    if (in) {
      double d = std::numeric_limits<double>::infinity();
      for (size_t i = 1; i < path.size() && d > width; ++i)
        d = std::min(d, pointSegmentDistance(q, path[i - 1], path[i]));
      in = d <= width;
    }
    valid.emplace(key, in);
    return in;
  };
  std::unordered_map<std::int64_t, int> dist;
  std::vector<Eigen::Vector3i> frontier;
  const int span = static_cast<int>(std::ceil(goal.reach / grid.cell));
  const Eigen::Vector3i g = ((goal.centre - grid.origin) / grid.cell).array().round().cast<int>();
  const int sz = env.dim == 3 ? span : 0;
  for (int x = -span; x <= span; ++x)
    for (int y = -span; y <= span; ++y)
      for (int z = -sz; z <= sz; ++z) {
        const Eigen::Vector3i c = g + Eigen::Vector3i(x, y, z);
        if (goal.contains(grid.at(c)) && ok(c) && dist.emplace(pack(c), 0).second)
          frontier.push_back(c);
      }
  // Cells farther than maxSteps from the goal region cannot be on any path within the horizon.
  for (int d = 1; !frontier.empty() && d <= maxSteps && !deadline.expired(); ++d) {
    std::vector<Eigen::Vector3i> next;
    for (const auto &c : frontier)
      for (const auto &mv : moves) {
        const Eigen::Vector3i e = c + mv;
        if (ok(e) && dist.emplace(pack(e), d).second)
          next.push_back(e);
      }
    frontier = std::move(next);
  }
  return dist;
}

} // namespace karc::corridor
