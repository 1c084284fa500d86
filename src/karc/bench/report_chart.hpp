// The benchmark report's charts (report.cpp): one inline SVG per measure, robot counts
// along x, per planner the median joined by a line and the spread as a whisker.
#pragma once

#include "karc/bench/database.hpp"

#include <string>
#include <vector>

namespace karc::bench::report {

struct Point {
  size_t x = 0; ///< index of the robot count
  double med = kNone, lo = kNone, hi = kNone;
  std::string tip;
};
struct Series {
  std::string name, color;
  std::vector<Point> points;
};

/// One chart: categorical x (robot counts), y linear from 0 or logarithmic; per series the
/// median as a marker joined by a line, the spread as a whisker, a tooltip per point.
std::string chart(const std::string &title, const std::string &yLabel, const std::vector<int> &xs,
                  const std::vector<Series> &series, bool logY, double fixedTop = kNone);

} // namespace karc::bench::report
