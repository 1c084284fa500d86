#include "karc/util/text.hpp"

#include <charconv>
#include <cstdio>

namespace karc {

std::string formatDouble(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string significant(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string fixed(double v, int decimals) {
  char b[512]; // %.2f of 1e300 has 303 digits
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string escapeXml(const std::string &s) {
  std::string r;
  for (char c : s)
    switch (c) {
    case '&':
      r += "&amp;";
      break;
    case '<':
      r += "&lt;";
      break;
    case '>':
      r += "&gt;";
      break;
    case '"':
      r += "&quot;";
      break;
    default:
      r += c;
    }
  return r;
}

} // namespace karc
