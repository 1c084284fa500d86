// The paper's four benchmark scenarios (docs/scenarios.md): robots swapping ends of
// crossing lanes in an open or cluttered square, the same in 3D for quadrotors, and two
// quadrotors swapping through a corridor with a side inlet.
#pragma once

#include "karc/io/instance.hpp"

#include <string>
#include <vector>

namespace karc {

/// Largest team makeScenario builds.
inline constexpr int kMaxScenarioRobots = 1024;

/// The scenario `name` with `robots` robots of `model` ("" = the scenario's default).
/// Throws InputError for an unknown name, an unsupported model or robot count; the
/// result has passed validateInstance.
Instance makeScenario(const std::string &name, int robots, const std::string &model = "");

/// open-cross, cluttered-cross, quadrotor-cross, quadrotor-inlet.
std::vector<std::string> scenarioNames();

} // namespace karc
