// The paper's four benchmark scenarios (docs/scenarios.md): robots swapping ends of
// crossing lanes in an open or cluttered square, the same in 3D for quadrotors, and two
// quadrotors swapping through a corridor with a side inlet; and `pocket`, robots swapping
// ends of a 1 m corridor that they can pass in only by stepping into side pockets, and
// `maze`, two teams crossing a maze of 1 m corridors.
#pragma once

#include "karc/io/instance.hpp"

#include <string>
#include <vector>

namespace karc {

/// Largest team makeScenario builds.
inline constexpr int kMaxScenarioRobots = 1024;
/// Largest team of the pocket scenario (its corridor grows with the team).
inline constexpr int kMaxPocketRobots = 20;
/// Largest team of the maze scenario (its maze grows with the team).
inline constexpr int kMaxMazeRobots = 20;

/// The scenario `name` with `robots` robots of `model` ("" = the scenario's default).
/// Throws InputError for an unknown name, an unsupported model or robot count; the
/// result has passed validateInstance.
Instance makeScenario(const std::string &name, int robots, const std::string &model = "");

/// open-cross, cluttered-cross, quadrotor-cross, quadrotor-inlet, pocket, maze.
std::vector<std::string> scenarioNames();

} // namespace karc
