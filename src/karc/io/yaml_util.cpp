#include "karc/io/yaml_util.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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

double Ctx::finite(const YAML::Node &n, const std::string &field) const {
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

double Ctx::within(const YAML::Node &n, const std::string &field, double lo, double hi, const std::string &unit) const {
  const double v = finite(n, field);
  if (v < lo || v > hi)
    fail(n, field,
         "must be within [" + formatDouble(lo) + ", " + formatDouble(hi) + "]" + unit + ", got '" +
             excerpt(n.Scalar()) + "'");
  return v;
}

double Ctx::number(const YAML::Node &n, const std::string &field) const {
  return within(n, field, -kMaxMagnitude, kMaxMagnitude, "");
}

double Ctx::length(const YAML::Node &n, const std::string &field) const {
  if (finite(n, field) <= 0)
    fail(n, field, "must be positive");
  return within(n, field, kMinLength, kMaxLength, " m");
}

Vec Ctx::coordinates(const YAML::Node &n, const std::string &field) const {
  if (!n.IsSequence())
    fail(n, field, "expected a list of numbers");
  Vec v(static_cast<Eigen::Index>(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v[static_cast<Eigen::Index>(i)] =
        within(n[i], field + "[" + std::to_string(i) + "]", -kMaxCoordinate, kMaxCoordinate, " m");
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

namespace {

/// yaml-cpp 0.7 reads a quoted scalar that is never closed to the end of the file;
/// find where a quoted scalar starting at `pos` (its opening quote) ends, or npos.
size_t quotedEnd(const std::string &text, size_t pos) {
  const char q = text[pos];
  for (size_t i = pos + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\')
      ++i;
    else if (text[i] == q) {
      if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'')
        ++i; // '' is a quote inside a single-quoted scalar
      else
        return i;
    }
  }
  return std::string::npos;
}

/// Refuse what yaml-cpp lets through silently: duplicate keys (it keeps the first) and
/// unterminated quoted scalars.
void audit(const YAML::Node &n, const std::string &text, const Ctx &c, const std::string &field) {
  if (n.IsScalar()) {
    const YAML::Mark m = n.Mark();
    if (m.pos >= 0 && static_cast<size_t>(m.pos) < text.size() && (text[m.pos] == '"' || text[m.pos] == '\'') &&
        quotedEnd(text, static_cast<size_t>(m.pos)) == std::string::npos)
      c.fail(n, field, "quoted string is never closed");
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      audit(n[i], text, c, field + "[" + std::to_string(i) + "]");
  } else if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto &kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const std::string f = field.empty() ? key : field + "." + key;
      audit(kv.first, text, c, f);
      if (kv.first.IsScalar()) {
        if (const auto [it, fresh] = seen.emplace(key, c.line(kv.first)); !fresh)
          c.fail(kv.first, f, "duplicate key (first at line " + std::to_string(it->second) + ")");
      }
      audit(kv.second, text, c, f);
    }
  }
}

/// A first pass over the parser's events, before any tree is built: yaml-cpp needs about
/// 500 bytes per node, so the node count bounds the memory the tree will take; also the
/// documents and aliases, which karc's files never need (an alias can repeat a large
/// subtree any number of times without making the file any larger).
class Census : public YAML::EventHandler {
public:
  explicit Census(const Ctx &c) : c_(c) {}
  void OnDocumentStart(const YAML::Mark &m) override {
    if (++docs_ == 2)
      fail(m, "document", "a second YAML document (karc reads one per file)");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark &m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark &m, YAML::anchor_t) override {
    fail(m, "", "YAML aliases (*name) are not accepted in karc's files");
  }
  void OnScalar(const YAML::Mark &m, const std::string &, YAML::anchor_t, const std::string &) override { node(m); }
  void OnSequenceStart(const YAML::Mark &m, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark &m, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

private:
  void node(const YAML::Mark &m) {
    if (++nodes_ > kMaxYamlNodes)
      fail(m, "document", "more than " + std::to_string(kMaxYamlNodes) + " YAML nodes (values, lists and maps)");
  }
  [[noreturn]] void fail(const YAML::Mark &m, const std::string &field, const std::string &msg) const {
    inputError(c_.file, m.line >= 0 ? m.line + 1 : 0, field, msg);
  }
  const Ctx &c_;
  size_t nodes_ = 0;
  int docs_ = 0;
};

} // namespace

YAML::Node parse(const std::string &text, const std::string &file) {
  const Ctx c{file};
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    Census census(c);
    while (parser.HandleNextDocument(census)) {
    }
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion &e) {
    inputError(file, e.mark.line + 1, "", "malformed YAML: nested too deeply");
  } catch (const YAML::Exception &e) {
    inputError(file, e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  audit(root, text, c, "");
  return root;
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
  // Pipes, devices and sockets could block or never end: only regular files are read.
  if (st.type() != fs::file_type::regular)
    inputError(path, 0, "", ec ? "cannot read file: " + ec.message() : "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    inputError(path, 0, "", "file is larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    inputError(path, 0, "", "cannot read file");
  // In pieces, so that a file that grows while it is read still stops at the limit.
  std::string text;
  std::array<char, 1 << 16> buf;
  while (in.read(buf.data(), buf.size()), in.gcount() > 0) {
    text.append(buf.data(), static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes)
      inputError(path, 0, "", "file is larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB");
  }
  if (in.bad())
    inputError(path, 0, "", "cannot read file");
  return text;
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
