#include "karc/engine/guide/static_corridor.hpp"

#include "karc/engine/guide/search_keys.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc::corridor {

namespace {

/// Below the room at the start or goal, so that the spot itself counts as clear (m).
constexpr double kFunnelSlack = 1e-6;
/// Clearance asked for per metre away from a start or goal with less room than the disc's.
constexpr double kFunnelSlope = 0.5;

} // namespace

std::unordered_map<std::int64_t, int> staticDistances(const Environment &env, const Grid &grid, const GoalRegion &goal,
                                                      const std::vector<Eigen::Vector3d> &path, double width,
                                                      double clearance, const std::vector<Eigen::Vector3i> &moves,
                                                      int maxSteps, const Deadline &deadline) {
  // A box may start or rest nearer an obstacle than its cover disc and the margin allow (the
  // box itself clear of it): there the clearance asked for starts from what the spot has
  // and grows half as fast as the distance from it, up to `clearance`, so that the search
  // can leave the start (or reach the goal) moving away from the obstacle.
  const double startRoom = env.obstacleDistance(grid.origin), goalRoom = env.obstacleDistance(goal.centre);
  const auto needed = [&](const Eigen::Vector3d &q) {
    double c = clearance;
    if (startRoom < clearance)
      c = std::min(c, startRoom - kFunnelSlack + kFunnelSlope * (q - grid.origin).norm());
    if (goalRoom < clearance)
      c = std::min(c, goalRoom - kFunnelSlack + kFunnelSlope * (q - goal.centre).norm());
    return std::max(0.0, c);
  };
  std::unordered_map<std::int64_t, bool> valid;
  const auto ok = [&](const Eigen::Vector3i &c) {
    const std::int64_t key = pack(c);
    if (auto it = valid.find(key); it != valid.end())
      return it->second;
    const Eigen::Vector3d q = grid.at(c);
    bool in = env.inside(q) && env.collidingObstacle(q, needed(q)) < 0;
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
