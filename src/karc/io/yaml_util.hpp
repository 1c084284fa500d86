// Checked access to yaml-cpp nodes: every failure becomes an InputError with file, line and field.
#pragma once

#include "karc/io/error.hpp"
#include "karc/model/model.hpp"

#include <yaml-cpp/yaml.h>

namespace karc::yaml {

struct Ctx {
  const std::string &file;
  int line(const YAML::Node &n) const { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }
  [[noreturn]] void fail(const YAML::Node &n, const std::string &field, const std::string &msg) const {
    inputError(file, line(n), field, msg);
  }
  /// A required key of a map.
  YAML::Node require(const YAML::Node &map, const std::string &key, const std::string &field) const;
  double number(const YAML::Node &n, const std::string &field) const;
  Vec vector(const YAML::Node &n, const std::string &field) const;
  std::string string(const YAML::Node &n, const std::string &field) const;
  bool boolean(const YAML::Node &n, const std::string &field) const;
};

/// Parse YAML text, turning syntax errors into InputError.
YAML::Node parse(const std::string &text, const std::string &file);
/// Read a whole file (InputError when it cannot be read).
std::string readFile(const std::string &path);

/// A scalar quoted in a message, shortened when long.
std::string excerpt(const std::string &s);

/// A string as a double-quoted YAML scalar that reads back unchanged.
std::string quote(const std::string &s);
/// Emit a vector in flow style with round-trip precision.
std::string flow(const Vec &v);

} // namespace karc::yaml
