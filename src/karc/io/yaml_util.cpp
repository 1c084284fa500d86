#include "karc/io/yaml_util.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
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
    fail(n, field, "expected a number, got '" + excerpt(n.Scalar()) + "'");
  }
  if (!std::isfinite(v))
    fail(n, field, "must be a finite number, got '" + excerpt(n.Scalar()) + "'");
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
  } catch (const YAML::Exception &e) {
    inputError(file, e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
}

std::string excerpt(const std::string &s) {
  constexpr size_t kMax = 40;
  return s.size() <= kMax ? s : s.substr(0, kMax) + "...";
}

std::string readFile(const std::string &path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    inputError(path, 0, "", "no such file");
  if (st.type() == fs::file_type::directory)
    inputError(path, 0, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    inputError(path, 0, "", "cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string &s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      out += b;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string flow(const Vec &v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + formatDouble(v[i]);
  return s + "]";
}

} // namespace karc::yaml
