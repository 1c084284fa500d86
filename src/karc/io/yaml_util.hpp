// Checked access to yaml-cpp nodes: every failure becomes an InputError with file, line and field.
#pragma once

#include "karc/io/error.hpp"
#include "karc/io/limits.hpp"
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
  /// A finite number.
  double finite(const YAML::Node &n, const std::string &field) const;
  /// A finite number in [lo, hi]; `unit` follows the interval in the message.
  double within(const YAML::Node &n, const std::string &field, double lo, double hi, const std::string &unit) const;
  /// A finite number within +-kMaxMagnitude.
  double number(const YAML::Node &n, const std::string &field) const;
  /// A size, radius or tolerance: within [kMinLength, kMaxLength].
  double length(const YAML::Node &n, const std::string &field) const;
  /// A list of numbers each within +-kMaxCoordinate (workspace bounds, obstacle centres).
  Vec coordinates(const YAML::Node &n, const std::string &field) const;
  Vec vector(const YAML::Node &n, const std::string &field) const;
  std::string string(const YAML::Node &n, const std::string &field) const;
  bool boolean(const YAML::Node &n, const std::string &field) const;
};

/// Parse YAML text, turning syntax errors into InputError; refuses a second document,
/// duplicate keys and quoted strings that are never closed.
YAML::Node parse(const std::string &text, const std::string &file);
/// Read a whole regular file of at most kMaxFileBytes (InputError otherwise).
std::string readFile(const std::string &path);

/// A scalar quoted in a message, shortened when long.
std::string excerpt(const std::string &s);

/// A string as a double-quoted YAML scalar that reads back unchanged.
std::string quote(const std::string &s);
/// Emit a vector in flow style with round-trip precision.
std::string flow(const Vec &v);

} // namespace karc::yaml
