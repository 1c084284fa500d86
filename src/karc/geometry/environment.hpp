// Workspace geometry: an axis-aligned workspace box with box and sphere obstacles,
// and the exact distances from points and straight motions to them. Planar problems
// use z = 0 throughout (boxes have zero half-height), so one 3D code path serves both.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace karc {

/// Distance from p to the segment [a, b] (a point when a == b).
double pointSegmentDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b);

struct Obstacle {
  enum class Type { Box, Sphere };
  Type type = Type::Box;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero(); ///< box half side lengths
  double radius = 0.0;                            ///< sphere radius
  int line = 0;                                   ///< line in the problem file (0: generated)

  /// Signed Euclidean distance from p to the obstacle (negative inside).
  double signedDistance(const Eigen::Vector3d &p) const;
  /// Smallest distance (0 when touching or inside) from the segment a-b to the obstacle.
  double segmentDistance(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
};

struct Environment {
  int dim = 2;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::vector<Obstacle> obstacles;

  bool inside(const Eigen::Vector3d &p) const;
  /// Signed distance from p to the nearest obstacle (+inf without obstacles).
  double obstacleDistance(const Eigen::Vector3d &p) const;
  /// Index of the first obstacle a disc/sphere of radius r at p overlaps, or -1.
  int collidingObstacle(const Eigen::Vector3d &p, double r) const;
  /// Index of the first obstacle the footprint overlaps while moving a-b, or -1.
  int collidingObstacle(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double r) const;
};

/// Squared distance between two points that move linearly over a common interval:
/// returns the minimum over s in [0, 1] of |d0 + s (d1 - d0)| and the first s at which
/// the distance drops below `limit` (or -1 when it never does).
struct Approach {
  double minDistance;
  double firstBelow;
};
Approach closestApproach(const Eigen::Vector3d &d0, const Eigen::Vector3d &d1, double limit);

} // namespace karc
