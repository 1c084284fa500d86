// The benchmark report's numbers as text and its sample statistics (report_text.hpp).
#include "karc/bench/report_text.hpp"

#include "karc/bench/database.hpp"

#include <algorithm>
#include <cmath>

namespace karc::bench::report {

std::string fix(double v, int prec) {
  if (std::isnan(v))
    return "-";
  return fixed(v, prec);
}

std::string sig(double v) {
  if (std::isnan(v))
    return "-";
  const double a = std::fabs(v);
  return fix(v, a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3);
}

double median(std::vector<double> v) {
  if (v.empty())
    return kNone;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double mean(const std::vector<double> &v) {
  if (v.empty())
    return kNone;
  double s = 0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}
double stddev(const std::vector<double> &v) {
  if (v.size() < 2)
    return v.empty() ? kNone : 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
double lo(const std::vector<double> &v) { return v.empty() ? kNone : *std::min_element(v.begin(), v.end()); }
double hi(const std::vector<double> &v) { return v.empty() ? kNone : *std::max_element(v.begin(), v.end()); }

} // namespace karc::bench::report
