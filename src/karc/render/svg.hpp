// Static SVG picture of an instance and, optionally, a solution and its checker verdict
// (docs/cli.md, karc render): workspace, obstacles, start and goal footprints with
// headings, decimated trajectories, violation marks, legend. 3D instances are drawn as a
// top view (x-y) and a side view (x-z) side by side, each a section through the robots.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"

#include <string>

namespace karc {

/// Most points drawn per robot and view; longer trajectories are subsampled.
inline constexpr int kSvgMaxPolylinePoints = 400;

/// The SVG document. `sol` and `report` may be null; each robot is one <g class="robot">.
std::string renderSvg(const Instance &inst, const Solution *sol = nullptr, const CheckReport *report = nullptr);

} // namespace karc
