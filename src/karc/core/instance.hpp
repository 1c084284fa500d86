// The problem definition: a workspace and robots with their models, starts and goals.
// io/instance.hpp reads and writes it in the db-CBS / dynobench YAML format.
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
  /// What the checker tests: the model's footprint, or a disc of `radius` when the file sets
  /// one; left empty (robots built in code), the disc of `radius` (shape()).
  Footprint footprint;
  double radius = 0.0; ///< radius of the disc covering the footprint (Model::radius unless overridden)
  int line = 0;        ///< line of the robot entry in the problem file (0: generated)

  Footprint shape() const { return footprint.parts.empty() ? Footprint::disc(radius) : footprint; }
};

struct Instance {
  std::string name;
  Environment env;
  std::vector<RobotSpec> robots;
  double goalTolerance = 0.2;
  std::string source = "<instance>"; ///< file name used in error messages
};

} // namespace karc
