// The numeric range karc accepts in problem and solution files (docs/formats.md,
// "Numeric range"): inside it every computation of the readers, the checker, the
// planners and the renderers stays finite; outside it a file is refused at load.
#pragma once

#include <cstddef>
#include <cstdint>

namespace karc {

/// Workspace bounds, obstacle centres and the positions of starts and goals (m).
inline constexpr double kMaxCoordinate = 1e4;
/// Obstacle sizes, robot radii and the goal tolerance lie in [kMinLength, kMaxLength] (m).
inline constexpr double kMinLength = 1e-6;
inline constexpr double kMaxLength = 1e4;
/// Every other number of a file (state components, controls, durations): |v| <= this.
inline constexpr double kMaxMagnitude = 1e6;
/// Counts: the checker's work grows with robots^2 x states and states x obstacles.
inline constexpr size_t kMaxRobots = 1024;
inline constexpr size_t kMaxObstacles = 10000;
/// States of all trajectories of a solution together.
inline constexpr size_t kMaxSolutionStates = 200000;
/// YAML nodes (scalars, lists, maps) of a file: about 1 GB once yaml-cpp has built the tree.
inline constexpr size_t kMaxYamlNodes = 2000000;
/// Files larger than this are not read.
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{32} << 20;

} // namespace karc
