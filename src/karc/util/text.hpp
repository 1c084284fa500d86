// Numbers and strings as text, one way each for every message, picture and report: the
// shortest round-trip form (files), a number of significant digits (messages), a number of
// decimals (pictures, tables), and escaping for XML/HTML (SVG and the benchmark report).
#pragma once

#include <string>

namespace karc {

/// Shortest text that reads back to exactly the same double.
std::string formatDouble(double v);
/// At most `digits` significant digits (printf "%.*g").
std::string significant(double v, int digits);
/// Fixed-point with `decimals` decimals (printf "%.*f").
std::string fixed(double v, int decimals);
/// `s` with & < > " as XML entities, for text and attribute values.
std::string escapeXml(const std::string &s);

} // namespace karc
