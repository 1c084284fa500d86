// Problem files in the db-CBS / dynobench YAML format (docs/formats.md).
#pragma once

#include "karc/geometry/environment.hpp"
#include "karc/model/model.hpp"

#include <string>
#include <vector>

namespace karc {

struct RobotSpec {
  std::string type; ///< the model name as written in the file
  ModelPtr model;
  Vec start, goal;
  double radius = 0.0; ///< footprint radius (the model's unless overridden)
  int line = 0;        ///< line of the robot entry in the problem file (0: generated)
};

struct Instance {
  std::string name;
  Environment env;
  std::vector<RobotSpec> robots;
  double goalTolerance = 0.2;
  std::string source = "<instance>"; ///< file name used in error messages
};

/// Read and validate a problem file; throws InputError naming file, line and field.
Instance loadInstance(const std::string &path);
/// Same from YAML text; `source` names it in errors.
Instance parseInstance(const std::string &yaml, const std::string &source);
/// Starts and goals within bounds and workspace, free of obstacles and apart from each other.
void validateInstance(const Instance &inst);
/// The instance as YAML (the format loadInstance reads).
std::string instanceToYaml(const Instance &inst);

} // namespace karc
