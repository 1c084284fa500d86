// Robot footprints: the shapes the checker tests, as dynobench defines them per model.
// A footprint is one or more rigid parts, each a disc (a sphere in 3D) or a planar box,
// placed relative to the robot's position and turned by one of its angle components (the
// car's box by theta0, its trailer's box by theta1, hitched behind it). Planners plan with
// the covering disc around the position (coveringRadius); the checker tests the parts.
#pragma once

#include "karc/geometry/environment.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace karc {

struct FootprintPart {
  enum class Shape { Disc, Box };
  Shape shape = Shape::Disc;
  double radius = 0.0;                              ///< disc / sphere radius
  Eigen::Vector2d half = Eigen::Vector2d::Zero();   ///< box half sides: along and across its heading
  int angle = -1;                                   ///< state component that turns the part (-1: none)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero(); ///< centre from the position, in the heading's frame

  static FootprintPart disc(double radius);
  static FootprintPart box(const Eigen::Vector2d &half, int angle, const Eigen::Vector2d &offset);
  /// Largest distance from the robot's position to a point of the part, whatever the heading.
  double reach() const;
};

struct Footprint {
  std::vector<FootprintPart> parts;

  static Footprint disc(double radius);
  /// One box of half sides (halfLength along the heading, halfWidth across) centred on the position.
  static Footprint box(double halfLength, double halfWidth, int angle);
  /// A single disc/sphere centred on the position: the closed-form tests apply.
  bool isDisc() const;
  /// The robot is the disc of its radius (RobotQuery::radius, RobotSpec::radius): no parts
  /// (robots built in code) or a single centred disc. The radius alone then decides every
  /// test; otherwise the planners keep cover() clear and the checker tests the parts.
  bool isDiscOfRadius() const;
  /// Radius of the smallest disc around the position that covers every part at any heading.
  double coveringRadius() const;
  /// Discs that together cover every part at every pose, each turning with its part: a disc
  /// part as it is, a box of length L and width W as n = ceil(L / W) + 1 discs of radius
  /// sqrt((L / 2n)^2 + (W / 2)^2) centred along its length (n cells each covered by its
  /// circumscribed disc). The planners keep these clear; the checker tests the parts.
  Footprint cover() const;
  /// Largest radius of the discs of cover().
  double coverRadius() const;
};

/// The radius the kinematic stand-ins for other robots use (group guides, sub-goal
/// separation, goal clashes), which know positions but no headings: `radius` (the covering
/// disc) for a disc footprint, coverRadius() otherwise, so that box robots may be placed
/// side by side where their boxes fit; the solvers then keep the cover discs apart.
double passRadius(const Footprint &footprint, double radius);

/// Where a part is: its centre (z = 0 in the plane) and the angle its box is turned by.
struct PartPose {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double angle = 0.0;
};
PartPose partPose(const FootprintPart &part, const Eigen::Vector3d &position, double angle);
/// How far the arc of a point `offset` from the position, turned by `turn` (rad) about it,
/// strays from its chord: offset (1 - cos(turn / 2)), the sagitta. A disc that turns with the
/// robot but is tested along the straight line between two states is grown by this; each
/// caller bounds the turn its own way (a rate over a step, or the turn between two states).
inline double turnSagitta(double offset, double turn) { return offset * (1.0 - std::cos(0.5 * turn)); }

/// Separation of two placed parts: their Euclidean distance when apart (0 when touching),
/// minus the depth of the overlap (along the best separating direction) when overlapping.
/// Negative exactly when their interiors intersect.
double separation(const FootprintPart &a, const PartPose &pa, const FootprintPart &b, const PartPose &pb);
/// The same between a placed part and an obstacle.
double separation(const FootprintPart &a, const PartPose &pa, const Obstacle &o);

/// First instant in [t0, t1] at which a separation d(t) (of parts whose points move at
/// most `speed` relative to each other) may be negative: d is evaluated at midpoints of a
/// bisection, an interval is clear once d(mid) >= speed * length / 2 (nothing moved far
/// enough to close the gap), and a point with d < 0 proves contact. Returns -1 when the
/// whole interval is clear; otherwise the start of the first interval that is neither
/// clear nor longer than the tolerance (speed * length / 2 <= tolerance), which is within
/// 2 * tolerance / speed of the first contact when there is one. Sound: a returned -1
/// means d >= 0 throughout. A gap it cannot bound (d or speed not finite) or cannot prove
/// clear within kMaxContactEvaluations evaluations of d (a clearance far below the motion's
/// length, e.g. a step far beyond any model's limits) counts as a possible contact there.
template <class Separation>
double firstContact(const Separation &d, double t0, double t1, double speed, double tolerance);

/// Distance tolerance of the box tests (kFootprintTolerance in docs/formats.md).
inline constexpr double kFootprintTolerance = 1e-6;
/// Work bound of one firstContact call (docs/formats.md): a real plan's step needs a few
/// dozen evaluations; a step of 10 km grazing a box at 1 mm would need 10^7.
inline constexpr int kMaxContactEvaluations = 100000;

template <class Separation>
double firstContact(const Separation &d, double t0, double t1, double speed, double tolerance) {
  // Depth-first, left half first: everything left of the interval on top is clear. Once a
  // contact is proven at `mid`, the first one lies in [a, mid]; only that is refined.
  if (!std::isfinite(speed) || !std::isfinite(t0) || !std::isfinite(t1))
    return t0;
  std::vector<std::array<double, 2>> stack{{t0, t1}};
  double contact = -1.0;
  for (int evaluations = 0; !stack.empty(); ++evaluations) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const double mid = 0.5 * (a + b), reach = 0.5 * speed * (b - a);
    if (evaluations >= kMaxContactEvaluations)
      return a;
    if (reach <= tolerance && (contact >= 0.0 || d(mid) < reach))
      return a;
    const double dm = d(mid);
    if (std::isnan(dm))
      return a;
    if (dm < 0.0) {
      contact = mid;
      stack.clear();
      stack.push_back({a, mid});
      continue;
    }
    if (dm >= reach)
      continue;
    stack.push_back({mid, b});
    stack.push_back({a, mid});
  }
  return contact;
}

} // namespace karc
