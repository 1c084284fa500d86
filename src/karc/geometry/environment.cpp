#include "karc/geometry/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc {

double pointSegmentDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

double Obstacle::signedDistance(const Eigen::Vector3d &p) const {
  if (type == Type::Sphere)
    return (p - center).norm() - radius;
  const Eigen::Vector3d q = (p - center).cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

double Obstacle::segmentDistance(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const {
  if (type == Type::Sphere) {
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((center - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return std::max(0.0, (a + s * ab - center).norm() - radius);
  }
  // The distance to a convex set is convex along a line: golden-section search on [0, 1].
  auto dist = [&](double s) { return std::max(0.0, signedDistance(a + s * (b - a))); };
  constexpr double g = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = dist(x1), f2 = dist(x2);
  for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = dist(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = dist(x2);
    }
  }
  return std::min({dist(0.0), dist(1.0), f1, f2});
}

bool Environment::inside(const Eigen::Vector3d &p) const {
  for (int i = 0; i < dim; ++i)
    if (p[i] < min[i] || p[i] > max[i])
      return false;
  return true;
}

double Environment::obstacleDistance(const Eigen::Vector3d &p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto &o : obstacles)
    d = std::min(d, o.signedDistance(p));
  return d;
}

int Environment::collidingObstacle(const Eigen::Vector3d &p, double r) const {
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].signedDistance(p) < r)
      return static_cast<int>(i);
  return -1;
}

int Environment::collidingObstacle(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double r) const {
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const auto &o = obstacles[i];
    // Distance is 1-Lipschitz and every point of the segment is within |ab|/2 of an end.
    if (std::min(o.signedDistance(a), o.signedDistance(b)) - (a - b).norm() / 2 >= r)
      continue;
    if (o.segmentDistance(a, b) < r)
      return static_cast<int>(i);
  }
  return -1;
}

Approach closestApproach(const Eigen::Vector3d &d0, const Eigen::Vector3d &d1, double limit) {
  // |d0 + s v|^2 = a s^2 + 2 b s + c on s in [0, 1].
  const Eigen::Vector3d v = d1 - d0;
  const double a = v.squaredNorm(), b = d0.dot(v), c = d0.squaredNorm();
  double smin = a > 0 ? std::clamp(-b / a, 0.0, 1.0) : 0.0;
  const double dmin = std::sqrt(std::max(0.0, a * smin * smin + 2 * b * smin + c));
  double first = -1.0;
  const double l2 = limit * limit;
  if (c < l2) {
    first = 0.0;
  } else if (dmin < limit) {
    // First root of a s^2 + 2 b s + (c - l2) = 0 in [0, smin].
    const double disc = std::max(0.0, b * b - a * (c - l2));
    first = std::clamp((-b - std::sqrt(disc)) / a, 0.0, smin);
  }
  return {dmin, first};
}

} // namespace karc
