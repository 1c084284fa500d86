// The benchmark report's numbers (report.cpp, report_chart.cpp): HTML escaping, numbers as
// text ("-" for a missing one) and the statistics of a sample of trials (kNone when empty).
#pragma once

#include "karc/util/text.hpp"

#include <string>
#include <vector>

namespace karc::bench::report {

/// Fixed-point with `prec` decimals (util/text.hpp fixed), "-" for NaN; HTML text is
/// escaped with escapeXml.
std::string fix(double v, int prec = 2);
/// Three significant digits, for values from milliseconds to thousands.
std::string sig(double v);

double median(std::vector<double> v);
double mean(const std::vector<double> &v);
/// Sample standard deviation (n - 1); 0 for one value.
double stddev(const std::vector<double> &v);
double lo(const std::vector<double> &v);
double hi(const std::vector<double> &v);

} // namespace karc::bench::report
