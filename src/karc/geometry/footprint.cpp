#include "karc/geometry/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc {

FootprintPart FootprintPart::disc(double radius) {
  FootprintPart p;
  p.radius = radius;
  return p;
}

FootprintPart FootprintPart::box(const Eigen::Vector2d &half, int angle, const Eigen::Vector2d &offset) {
  FootprintPart p;
  p.shape = Shape::Box;
  p.half = half;
  p.angle = angle;
  p.offset = offset;
  return p;
}

double FootprintPart::reach() const {
  if (shape == Shape::Disc)
    return offset.norm() + radius;
  // The box turns with the offset's frame: its farthest point is a corner.
  double r = 0.0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      r = std::max(r, (offset + Eigen::Vector2d(sx * half.x(), sy * half.y())).norm());
  return r;
}

Footprint Footprint::disc(double radius) { return {{FootprintPart::disc(radius)}}; }

Footprint Footprint::box(double halfLength, double halfWidth, int angle) {
  return {{FootprintPart::box({halfLength, halfWidth}, angle, Eigen::Vector2d::Zero())}};
}

bool Footprint::isDisc() const {
  return parts.size() == 1 && parts[0].shape == FootprintPart::Shape::Disc && parts[0].offset.isZero(0.0);
}

bool Footprint::isDiscOfRadius() const { return parts.empty() || isDisc(); }

double Footprint::coveringRadius() const {
  double r = 0.0;
  for (const auto &p : parts)
    r = std::max(r, p.reach());
  return r;
}

Footprint Footprint::cover() const {
  Footprint out;
  for (const auto &p : parts) {
    if (p.shape == FootprintPart::Shape::Disc) {
      out.parts.push_back(p);
      continue;
    }
    const double length = 2.0 * p.half.x(), width = 2.0 * p.half.y();
    const int n = static_cast<int>(std::ceil(length / width)) + 1;
    const double cell = length / n, radius = std::hypot(0.5 * cell, 0.5 * width);
    for (int i = 0; i < n; ++i) {
      FootprintPart d = FootprintPart::disc(radius);
      d.angle = p.angle;
      d.offset = p.offset + Eigen::Vector2d(-p.half.x() + (i + 0.5) * cell, 0.0);
      out.parts.push_back(d);
    }
  }
  return out;
}

double Footprint::coverRadius() const {
  double r = 0.0;
  for (const auto &p : cover().parts)
    r = std::max(r, p.radius);
  return r;
}

double passRadius(const Footprint &footprint, double radius) {
  return footprint.isDiscOfRadius() ? radius : footprint.coverRadius();
}

PartPose partPose(const FootprintPart &part, const Eigen::Vector3d &position, double angle) {
  PartPose pose;
  pose.angle = part.angle >= 0 ? angle : 0.0;
  const double c = std::cos(pose.angle), s = std::sin(pose.angle);
  pose.centre = position;
  pose.centre.x() += c * part.offset.x() - s * part.offset.y();
  pose.centre.y() += s * part.offset.x() + c * part.offset.y();
  return pose;
}

namespace {

using V2 = Eigen::Vector2d;

/// A placed box as a convex quadrilateral (counter-clockwise corners) with its two axes.
struct Quad {
  std::array<V2, 4> corner;
  std::array<V2, 2> axis;
};

Quad quadOf(const V2 &centre, const V2 &half, double angle) {
  const V2 ex(std::cos(angle), std::sin(angle)), ey(-ex.y(), ex.x());
  const V2 a = half.x() * ex, b = half.y() * ey;
  return {{centre + a + b, centre - a + b, centre - a - b, centre + a - b}, {ex, ey}};
}

double pointSegment(const V2 &p, const V2 &a, const V2 &b) {
  const V2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Separating-axis test on the four edge normals; when every axis overlaps the boxes
/// intersect and the smallest overlap is their penetration depth (negated). Apart, the
/// distance of two convex polygons is attained between a corner of one and an edge of the other.
double quadSeparation(const Quad &p, const Quad &q) {
  double overlap = std::numeric_limits<double>::infinity();
  bool apart = false;
  for (const Quad *owner : {&p, &q})
    for (const V2 &ax : owner->axis) {
      double plo = 1e300, phi = -1e300, qlo = 1e300, qhi = -1e300;
      for (const V2 &c : p.corner) {
        plo = std::min(plo, c.dot(ax));
        phi = std::max(phi, c.dot(ax));
      }
      for (const V2 &c : q.corner) {
        qlo = std::min(qlo, c.dot(ax));
        qhi = std::max(qhi, c.dot(ax));
      }
      const double o = std::min(phi, qhi) - std::max(plo, qlo);
      apart |= o <= 0.0;
      overlap = std::min(overlap, o);
    }
  if (!apart)
    return -overlap;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, pointSegment(p.corner[static_cast<size_t>(i)], q.corner[static_cast<size_t>(j)],
                                   q.corner[static_cast<size_t>((j + 1) % 4)]));
      d = std::min(d, pointSegment(q.corner[static_cast<size_t>(i)], p.corner[static_cast<size_t>(j)],
                                   p.corner[static_cast<size_t>((j + 1) % 4)]));
    }
  return d;
}

/// Signed distance from point p to a box (exact outside, minus the depth inside).
double pointQuad(const V2 &p, const V2 &centre, const V2 &half, double angle) {
  const V2 ex(std::cos(angle), std::sin(angle)), ey(-ex.y(), ex.x());
  const V2 d = p - centre;
  const V2 q = V2(std::abs(d.dot(ex)), std::abs(d.dot(ey))) - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

} // namespace

double separation(const FootprintPart &a, const PartPose &pa, const FootprintPart &b, const PartPose &pb) {
  using S = FootprintPart::Shape;
  if (a.shape == S::Disc && b.shape == S::Disc)
    return (pa.centre - pb.centre).norm() - a.radius - b.radius;
  if (a.shape == S::Disc)
    return pointQuad(pa.centre.head<2>(), pb.centre.head<2>(), b.half, pb.angle) - a.radius;
  if (b.shape == S::Disc)
    return pointQuad(pb.centre.head<2>(), pa.centre.head<2>(), a.half, pa.angle) - b.radius;
  return quadSeparation(quadOf(pa.centre.head<2>(), a.half, pa.angle), quadOf(pb.centre.head<2>(), b.half, pb.angle));
}

double separation(const FootprintPart &a, const PartPose &pa, const Obstacle &o) {
  if (a.shape == FootprintPart::Shape::Disc)
    return o.signedDistance(pa.centre) - a.radius;
  if (o.type == Obstacle::Type::Sphere)
    return pointQuad(o.center.head<2>(), pa.centre.head<2>(), a.half, pa.angle) - o.radius;
  return quadSeparation(quadOf(pa.centre.head<2>(), a.half, pa.angle),
                        quadOf(o.center.head<2>(), o.half.head<2>(), 0.0));
}

} // namespace karc
