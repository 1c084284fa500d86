// Solution files: the db-CBS result format plus per-step durations (docs/formats.md).
// The types themselves are core/trajectory.hpp.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"

#include <string>

namespace karc {

/// Read a solution; with an instance, also check it has one entry per robot of the right dimensions.
Solution loadSolution(const std::string &path, const Instance *inst = nullptr);
Solution parseSolution(const std::string &yaml, const std::string &source, const Instance *inst = nullptr);
std::string solutionToYaml(const Solution &sol);
/// Write whole or not at all.
void saveSolution(const Solution &sol, const std::string &path);

} // namespace karc
