// Validators for numeric options whose messages name the real problem: NaN is refused
// (CLI::Range lets it through) and bounds are printed as written, not as 309 digits.
#include "commands.hpp"
#include "karc/io/error.hpp"

#include <charconv>
#include <cmath>

namespace karc::cli {

namespace {

template <class T> std::optional<T> parseWhole(const std::string &s) {
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    return std::nullopt;
  return v;
}

} // namespace

CLI::Validator numberIn(double lo, double hi) {
  const std::string range = formatDouble(lo) + " to " + formatDouble(hi);
  return CLI::Validator(
      [=](std::string &s) -> std::string {
        const auto v = parseWhole<double>(s);
        if (!v || !std::isfinite(*v))
          return "expected a number from " + range + ", got '" + s + "'";
        if (*v < lo || *v > hi)
          return "must be from " + range + ", got " + s;
        return "";
      },
      "NUMBER in [" + formatDouble(lo) + ", " + formatDouble(hi) + "]");
}

CLI::Validator integerIn(long lo, long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [=](std::string &s) -> std::string {
        const auto v = parseWhole<long>(s);
        if (!v)
          return "expected a whole number from " + range + ", got '" + s + "'";
        if (*v < lo || *v > hi)
          return "must be from " + range + ", got " + s;
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

} // namespace karc::cli
