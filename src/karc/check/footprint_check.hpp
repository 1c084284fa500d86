// The checker's continuous-time tests for footprints that are not a single disc (boxes
// turned by the robot's angles, a trailer hitched behind a car). Between two knots a
// robot's position moves linearly and every angle turns at a constant rate the shorter way
// (the Euler step's own change); before its first knot and after its last it stands still.
// No closed form gives the closest approach of turning boxes, so the tests bisect time
// with a bound on how far any point of a part can move (geometry/footprint.hpp,
// firstContact): sound (a passing motion never overlaps), exact to kFootprintTolerance.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/geometry/footprint.hpp"
#include "karc/model/model.hpp"

#include <optional>
#include <vector>

namespace karc {

/// Index of the first obstacle the footprint overlaps while moving from state x0 to x1, or -1.
int sweptObstacle(const Environment &env, const Footprint &f, const Model &m, const Vec &x0, const Vec &x1);

BodyMotion bodyMotionOf(const Model &model, const Footprint &f, const Trajectory &traj, double t0 = 0.0);

/// First instant in [from, to] at which the two footprints may overlap (see the file
/// comment), if any; distance is the separation found there (negative: overlap proven).
std::optional<Conflict> firstContact(const BodyMotion &a, const BodyMotion &b, double from, double to);

/// firstConflict(a, b, from, to) on the cover discs, except where both carry their bodies
/// (Motion::body: footprints that are not one disc): from the first instant their discs
/// meet, the exact test (firstContact) decides. Sound as the checker is (a conflict
/// is reported whenever the footprints touch), and no stricter than the cover discs.
std::optional<Conflict> firstFootprintConflict(const Motion &a, const Motion &b, double from = -1e300,
                                               double to = 1e300);

} // namespace karc
