// Timed corridor guides for car-like robots (Model::minTurningRadius() > 0): the timing of
// a curve the car can drive (car_guide.hpp) around the keep-outs, path-velocity
// decomposition (Kant & Zucker 1986) searched with safe intervals (Phillips & Likhachev
// 2011): the car advances along the curve or waits on it, never turns on the spot.
#pragma once

#include "karc/engine/guide/cell_clock.hpp"
#include "karc/engine/guide/corridor.hpp"

namespace karc {

/// Longest the car corridor search spends planning its curve (planCarGuide) (s).
inline constexpr double kCarCorridorCurveSeconds = 0.5;

/// The car's curve from query.start to query.goal (planCarGuide, its own deadline at most
/// kCarCorridorCurveSeconds; the reference path is not used), timed in steps of p.dt: each
/// step the car advances by up to two guide samples of dt / 2 at its guide speeds (cruise
/// forward, slower reversing) or waits, clear of every keep-out at the end and half way
/// through every step; it stops in the goal region (p's margins, GoalRegion) at a sample
/// that stays clear for good. Each state is the curve's own (trailer dragged by the car,
/// Model::followState), the last one that sample's. Fails (status as planCorridor's) when
/// no curve is found or no timing along it clears the keep-outs.
CorridorResult planCarCorridor(const CorridorProblem &p, const GoalRegion &goal);

} // namespace karc
