#include "karc/model/model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace karc {

Vec vec(std::initializer_list<double> v) {
  Vec r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v)
    r[i++] = d;
  return r;
}

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

Eigen::Vector3d Model::position(const Vec &x) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p.head(workspaceDim()) = x.head(workspaceDim());
  return p;
}

Vec Model::difference(const Vec &x, const Vec &y) const {
  Vec d = x - y;
  for (int i : angles_)
    d[i] = wrapAngle(d[i]);
  return d;
}

bool Model::withinBounds(const Vec &x) const {
  for (Eigen::Index k = 0; k < x.size(); ++k)
    if (!(x[k] >= xlo_[k] && x[k] <= xhi_[k]))
      return false;
  for (const AngleLimit &l : angleLimits())
    if (!(std::abs(wrapAngle(x[l.a] - x[l.b])) <= l.limit))
      return false;
  return true;
}

PlacedFootprint place(const Footprint &f, const Model &m, const Vec &x) {
  PlacedFootprint pf;
  pf.footprint = &f;
  const Eigen::Vector3d p = m.position(x);
  for (const auto &part : f.parts)
    pf.poses.push_back(partPose(part, p, part.angle >= 0 ? x[part.angle] : 0.0));
  return pf;
}

double PlacedFootprint::separation(const PlacedFootprint &other) const {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poses.size(); ++i)
    for (size_t j = 0; j < other.poses.size(); ++j)
      d = std::min(d, karc::separation(footprint->parts[i], poses[i], other.footprint->parts[j], other.poses[j]));
  return d;
}

double PlacedFootprint::separation(const Obstacle &o) const {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poses.size(); ++i)
    d = std::min(d, karc::separation(footprint->parts[i], poses[i], o));
  return d;
}

int PlacedFootprint::collidingObstacle(const Environment &env) const {
  for (size_t i = 0; i < env.obstacles.size(); ++i)
    if (separation(env.obstacles[i]) < 0.0)
      return static_cast<int>(i);
  return -1;
}

std::string describeFootprint(const Footprint &f) {
  std::string s;
  char b[64];
  for (const auto &p : f.parts) {
    if (p.shape == FootprintPart::Shape::Disc)
      std::snprintf(b, sizeof b, "radius %g", p.radius);
    else
      std::snprintf(b, sizeof b, "%g x %g box", 2 * p.half.x(), 2 * p.half.y());
    s += (s.empty() ? "" : " + ") + std::string(b);
  }
  return s;
}

} // namespace karc
