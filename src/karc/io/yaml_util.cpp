#include "karc/io/yaml_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace karc::yaml {

YAML::Node Ctx::require(const YAML::Node &map, const std::string &key, const std::string &field) const {
  if (!map.IsMap())
    fail(map, field.substr(0, field.rfind('.')), "expected a map");
  YAML::Node n = map[key];
  if (!n)
    fail(map, field, "missing key");
  return n;
}

double Ctx::number(const YAML::Node &n, const std::string &field) const {
  if (!n.IsScalar())
    fail(n, field, "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception &) {
    fail(n, field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v))
    fail(n, field, "must be a finite number, got '" + n.Scalar() + "'");
  return v;
}

Vec Ctx::vector(const YAML::Node &n, const std::string &field) const {
  if (!n.IsSequence())
    fail(n, field, "expected a list of numbers");
  Vec v(static_cast<Eigen::Index>(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = number(n[i], field + "[" + std::to_string(i) + "]");
  return v;
}

std::string Ctx::string(const YAML::Node &n, const std::string &field) const {
  if (!n.IsScalar())
    fail(n, field, "expected a string");
  return n.Scalar();
}

bool Ctx::boolean(const YAML::Node &n, const std::string &field) const {
  try {
    if (n.IsScalar())
      return n.as<bool>();
  } catch (const YAML::Exception &) {
  }
  fail(n, field, "expected true or false");
}

YAML::Node parse(const std::string &text, const std::string &file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException &e) {
    inputError(file, e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
}

std::string readFile(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    inputError(path, 0, "", "cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string flow(const Vec &v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + formatDouble(v[i]);
  return s + "]";
}

} // namespace karc::yaml
