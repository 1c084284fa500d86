// The animated viewer (docs/viewer.md): one self-contained HTML page that plays a
// solution in real time on a <canvas>. Positions are the checker's (motionOf: linear
// inside each Euler step, finished robots stay put), computed here and embedded as
// data; the page only interpolates between knots. Violations of the report are listed
// and marked at the robots, the instant and the place.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"

#include <string>

namespace karc {

/// The viewer page. Deterministic: the same inputs give the same bytes.
/// Malformed trajectories are shown up to their last well-formed state (the report
/// says what is wrong with the rest).
std::string renderHtml(const Instance &inst, const Solution &sol, const CheckReport &report);

} // namespace karc
