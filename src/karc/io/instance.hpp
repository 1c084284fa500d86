// Problem files in the db-CBS / dynobench YAML format (docs/formats.md).
// The types themselves are core/instance.hpp.
#pragma once

#include "karc/core/instance.hpp"

#include <string>

namespace karc {

/// Read and validate a problem file; throws InputError naming file, line and field.
Instance loadInstance(const std::string &path);
/// Same from YAML text; `source` names it in errors.
Instance parseInstance(const std::string &yaml, const std::string &source);
/// Starts and goals within bounds and workspace, free of obstacles and apart from each other.
void validateInstance(const Instance &inst);
/// The instance as YAML (the format loadInstance reads).
std::string instanceToYaml(const Instance &inst);

} // namespace karc
