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

/// What saveSolutionOrRescue did.
struct SolutionSave {
  bool saved = false; ///< written to the path asked for
  std::string error;  ///< otherwise why not
  std::string rescue; ///< and where it was written instead ("": nowhere, that failed too)
};

/// saveSolution(sol, path); should that fail (the disk filled up, the directory went away
/// since the outputs were checked), the solution is written to
/// $TMPDIR/karc-solution-PID.yaml instead (std::filesystem::temp_directory_path), so that a
/// computed solution is never thrown away.
SolutionSave saveSolutionOrRescue(const Solution &sol, const std::string &path);

} // namespace karc
