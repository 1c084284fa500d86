// Kinematic guides for car-like models (Model::minTurningRadius() > 0): the footprint
// centre's path through SE(2) made of Dubins curves (Dubins 1957: forward only) or, where
// no such path is found, Reeds-Shepp curves (Reeds & Shepp 1990: forward and reverse),
// both of a turning radius kCarGuideRadiusMargin times the model's, so that the car never
// turns on the spot and never tighter than it can drive for good; OMPL's state spaces and
// RRT-Connect, seeded shortcutting, and the same time-parameterisation as the other
// guides (whole steps of opt.dt, the trailer's angle dragged by the car).
#pragma once

#include "karc/engine/guide/guide.hpp"

namespace karc {

/// The guide's turning radius over Model::minTurningRadius(): the car with its trailer
/// then settles at a hitch angle of asin(d / (1.1 * 0.71 m)) = 40 degrees, 5 below its limit.
inline constexpr double kCarGuideRadiusMargin = 1.1;

/// One car-like robot in a planar workspace, ignoring the others: forward speed the
/// model's cruise speed, reverse speed 0.8 times its largest reverse speed (no reverse
/// pieces where it has none). nullopt when neither curve family gives a path in time.
std::optional<GuidePath> planCarGuide(const Environment &env, const RobotQuery &q, const GuideOptions &opt);

} // namespace karc
