// The benchmark report's SVG charts (report_chart.hpp).
#include "karc/bench/report_chart.hpp"

#include "karc/bench/report_text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace karc::bench::report {

namespace {

/// An axis label: whole numbers without decimals, others with up to three significant digits.
std::string tickLabel(double v) {
  if (std::fabs(v - std::round(v)) < 1e-9 * std::max(1.0, std::fabs(v)))
    return std::to_string(std::llround(v));
  std::string s = sig(v);
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.')
      s.pop_back();
  }
  return s;
}

/// Round step for about `n` ticks over [0, top].
double niceStep(double top, int n) {
  const double raw = top / n, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw)
      return m * mag;
  return 10 * mag;
}

} // namespace

std::string chart(const std::string &title, const std::string &yLabel, const std::vector<int> &xs,
                  const std::vector<Series> &series, bool logY, double fixedTop) {
  constexpr double W = 320, H = 230, L = 54, R = 10, T = 26, B = 38;
  const double pw = W - L - R, ph = H - T - B;
  double ymin = INFINITY, ymax = -INFINITY;
  for (const Series &s : series)
    for (const Point &p : s.points)
      for (double v : {p.med, p.lo, p.hi})
        if (!std::isnan(v) && (!logY || v > 0)) {
          ymin = std::min(ymin, v);
          ymax = std::max(ymax, v);
        }
  if (!std::isnan(fixedTop))
    ymax = fixedTop;
  std::ostringstream o;
  o << "<svg class=\"chart\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" role=\"img\"><title>" << escapeXml(title) << "</title>";
  o << "<text x=\"" << L + pw / 2 << "\" y=\"16\" text-anchor=\"middle\" class=\"ct\">" << escapeXml(title)
    << "</text>";
  const bool empty = !(ymax >= ymin);
  std::vector<double> ticks;
  double y0 = 0, y1 = 1;
  if (empty) {
    o << "<text x=\"" << L + pw / 2 << "\" y=\"" << T + ph / 2
      << "\" text-anchor=\"middle\" class=\"na\">no data</text>";
  } else if (logY) {
    y0 = std::floor(std::log10(ymin));
    y1 = std::ceil(std::log10(ymax));
    if (y1 <= y0)
      y1 = y0 + 1;
    for (double e = y0; e <= y1 + 1e-9; ++e)
      ticks.push_back(e);
  } else {
    y0 = 0;
    const double step = niceStep(ymax > 0 ? ymax : 1, 4);
    y1 = std::ceil((ymax > 0 ? ymax : 1) / step - 1e-9) * step;
    for (double v = 0; v <= y1 + 1e-9 * step; v += step)
      ticks.push_back(v);
  }
  auto ypix = [&](double v) {
    const double u = logY ? std::log10(std::max(v, 1e-12)) : v;
    return T + ph - (u - y0) / (y1 - y0) * ph;
  };
  const double slot = pw / static_cast<double>(std::max<size_t>(xs.size(), 1));
  auto xpix = [&](size_t i, size_t s) {
    const double spread = std::min(16.0, slot * 0.5);
    const double off =
        series.size() > 1 ? (static_cast<double>(s) / static_cast<double>(series.size() - 1) - 0.5) * spread : 0.0;
    return L + slot * (static_cast<double>(i) + 0.5) + off;
  };
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw << "\" height=\"" << ph << "\" class=\"pa\"/>";
  for (double t : ticks) {
    const double y = logY ? T + ph - (t - y0) / (y1 - y0) * ph : ypix(t);
    const std::string lab = tickLabel(logY ? std::pow(10.0, t) : t);
    o << "<line x1=\"" << L << "\" x2=\"" << L + pw << "\" y1=\"" << fix(y, 1) << "\" y2=\"" << fix(y, 1)
      << "\" class=\"gr\"/><text x=\"" << L - 4 << "\" y=\"" << fix(y + 4, 1) << "\" text-anchor=\"end\" class=\"tk\">"
      << lab << "</text>";
  }
  for (size_t i = 0; i < xs.size(); ++i)
    o << "<text x=\"" << fix(L + slot * (static_cast<double>(i) + 0.5), 1) << "\" y=\"" << T + ph + 14
      << "\" text-anchor=\"middle\" class=\"tk\">" << xs[i] << "</text>";
  o << "<text x=\"" << L + pw / 2 << "\" y=\"" << H - 6 << "\" text-anchor=\"middle\" class=\"al\">robots</text>";
  o << "<text transform=\"translate(13 " << T + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\" class=\"al\">"
    << escapeXml(yLabel) << "</text>";
  if (!empty)
    for (size_t s = 0; s < series.size(); ++s) {
      const Series &se = series[s];
      std::string line;
      for (const Point &p : se.points)
        if (!std::isnan(p.med) && (!logY || p.med > 0))
          line += fix(xpix(p.x, s), 1) + "," + fix(ypix(p.med), 1) + " ";
      o << "<g class=\"series\" data-planner=\"" << escapeXml(se.name) << "\" stroke=\"" << se.color << "\" fill=\""
        << se.color << "\">";
      if (!line.empty())
        o << "<polyline points=\"" << line << "\" fill=\"none\" stroke-width=\"1.5\"/>";
      for (const Point &p : se.points) {
        if (std::isnan(p.med) || (logY && p.med <= 0))
          continue;
        const double x = xpix(p.x, s);
        o << "<g class=\"pt\"><title>" << escapeXml(p.tip) << "</title>";
        if (!std::isnan(p.lo) && !std::isnan(p.hi) && (!logY || p.lo > 0))
          o << "<line x1=\"" << fix(x, 1) << "\" x2=\"" << fix(x, 1) << "\" y1=\"" << fix(ypix(p.lo), 1) << "\" y2=\""
            << fix(ypix(p.hi), 1) << "\" stroke-width=\"1\"/>";
        o << "<circle cx=\"" << fix(x, 1) << "\" cy=\"" << fix(ypix(p.med), 1) << "\" r=\"3.5\"/></g>";
      }
      o << "</g>";
    }
  o << "</svg>";
  return o.str();
}

} // namespace karc::bench::report
