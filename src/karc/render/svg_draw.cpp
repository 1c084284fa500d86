// The SVG renderer's drawing pieces (svg_draw.hpp).
#include "karc/render/svg_draw.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace karc::svg {

namespace {

/// Grid spacing of at least 30 px from 0.5, 1, 2, 5, 10, ... m.
double gridStep(double scale) {
  for (double s = 0.5;; s *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (s * m * scale >= 30 || !std::isfinite(s * m))
        return s * m;
}
} // namespace

std::string rect(const View &v, const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  return "x=\"" + num(v.px(a)) + "\" y=\"" + num(v.py(b)) + "\" width=\"" + num((b[v.ax] - a[v.ax]) * v.scale) +
         "\" height=\"" + num((b[v.ay] - a[v.ay]) * v.scale) + "\"";
}

void drawFrame(std::ostream &o, const View &v) {
  o << "<clipPath id=\"" << v.clip << "\"><rect " << rect(v, v.lo, v.hi) << "/></clipPath>\n";
  o << "<rect " << rect(v, v.lo, v.hi) << " fill=\"#e9e9e9\"/>\n";
  o << "<rect class=\"workspace\" " << rect(v, v.wsLo, v.wsHi) << " fill=\"#fff\"/>\n";
  const double step = gridStep(v.scale);
  o << "<g class=\"grid\" stroke=\"#e8e8e8\" stroke-width=\"1\">\n";
  std::ostringstream labels;
  for (int axis : {v.ax, v.ay}) {
    // Counted lines, at least 30 px apart: the drawing work follows the picture's size.
    const double first = std::ceil(v.lo[axis] / step), last = std::floor((v.hi[axis] + 1e-9) / step);
    for (double i = first; i <= last && i - first < 1000; ++i) {
      const double t = i * step;
      Eigen::Vector3d a = v.lo, b = v.hi;
      a[axis] = b[axis] = t;
      o << "<line x1=\"" << num(v.px(a)) << "\" y1=\"" << num(v.py(a)) << "\" x2=\"" << num(v.px(b)) << "\" y2=\""
        << num(v.py(b)) << "\"/>\n";
      if (axis == v.ax)
        labels << "<text x=\"" << num(v.px(a)) << "\" y=\"" << num(v.top + v.height() + 12)
               << "\" text-anchor=\"middle\">" << significant(t, 4) << "</text>\n";
      else
        labels << "<text x=\"" << num(v.left - 4) << "\" y=\"" << num(v.py(a) + 3) << "\" text-anchor=\"end\">"
               << significant(t, 4) << "</text>\n";
    }
  }
  o << "</g>\n<g class=\"ticks\" font-size=\"10\" fill=\"#777\">\n" << labels.str() << "</g>\n";
  const char *names = "xyz";
  o << "<text x=\"" << num(v.left + v.width() / 2) << "\" y=\"" << num(v.top + v.height() + 27)
    << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#444\">" << names[v.ax] << " (m) — " << escapeXml(v.label)
    << "</text>\n<text x=\"" << num(v.left - 34) << "\" y=\"" << num(v.top + v.height() / 2)
    << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#444\">" << names[v.ay] << "</text>\n";
}

void drawObstacle(std::ostream &o, const View &v, const Obstacle &ob, bool section) {
  const char *style = section ? " fill=\"#8c8c8c\" stroke=\"#555\"" : " fill=\"#e4e4e4\" stroke=\"#c4c4c4\"";
  double r = ob.radius;
  if (section && v.cutAxis >= 0) {
    const double d = std::abs(v.cut - ob.center[v.cutAxis]);
    if (ob.type == Obstacle::Type::Sphere ? d >= ob.radius : d > ob.half[v.cutAxis])
      return;
    if (ob.type == Obstacle::Type::Sphere)
      r = std::sqrt(ob.radius * ob.radius - d * d);
  }
  if (ob.type == Obstacle::Type::Sphere) {
    o << "<circle cx=\"" << num(v.px(ob.center)) << "\" cy=\"" << num(v.py(ob.center)) << "\" r=\"" << num(r * v.scale)
      << "\"" << style << "/>\n";
    return;
  }
  const Eigen::Vector3d a = ob.center - ob.half, b = ob.center + ob.half;
  // Keep zero-size (planar) or sub-pixel boxes visible.
  const double w = std::max(1.0, (b[v.ax] - a[v.ax]) * v.scale), h = std::max(1.0, (b[v.ay] - a[v.ay]) * v.scale);
  o << "<rect x=\"" << num(v.px(a)) << "\" y=\"" << num(v.py(b)) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
    << "\"" << style << "/>\n";
}

void drawCross(std::ostream &o, const View &v, const Eigen::Vector3d &p, double size) {
  const double x = v.px(p), y = v.py(p);
  o << "<path d=\"M" << num(x - size) << "," << num(y - size) << "L" << num(x + size) << "," << num(y + size) << "M"
    << num(x - size) << "," << num(y + size) << "L" << num(x + size) << "," << num(y - size) << "\"/>\n";
}

void drawHeading(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double r,
                 const std::string &color) {
  const double cx = v.px(p), cy = v.py(p), dx = std::cos(yaw), dy = -std::sin(yaw);
  const double rp = r * v.scale, len = std::max(6.0, 0.7 * rp), head = std::max(4.0, 0.35 * rp);
  const double tx = cx + dx * (rp + len), ty = cy + dy * (rp + len);
  const double bx = tx - dx * head, by = ty - dy * head;
  o << "<path d=\"M" << num(cx + dx * rp) << "," << num(cy + dy * rp) << "L" << num(bx) << "," << num(by) << "M"
    << num(tx) << "," << num(ty) << "L" << num(bx - dy * head * 0.6) << "," << num(by + dx * head * 0.6) << "L"
    << num(bx + dy * head * 0.6) << "," << num(by - dx * head * 0.6) << "Z\" stroke=\"" << color << "\" fill=\""
    << color << "\"/>\n";
}

void drawParts(std::ostream &o, const View &v, const RobotSpec &r, const Vec &x, const std::string &cls,
               const std::string &style) {
  const Footprint shape = r.shape();
  const PlacedFootprint at = place(shape, *r.model, x);
  for (size_t i = 0; i < shape.parts.size(); ++i) {
    const FootprintPart &part = shape.parts[i];
    const PartPose &pose = at.poses[i];
    if (part.shape == FootprintPart::Shape::Disc) {
      o << "<circle class=\"" << cls << "\" cx=\"" << num(v.px(pose.centre)) << "\" cy=\"" << num(v.py(pose.centre))
        << "\" r=\"" << num(part.radius * v.scale) << "\" " << style << "/>\n";
      continue;
    }
    const Eigen::Vector3d ex(std::cos(pose.angle), std::sin(pose.angle), 0), ey(-ex.y(), ex.x(), 0);
    o << "<polygon class=\"" << cls << "\" points=\"";
    for (const auto &[sx, sy] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}})
      o << v.xy(pose.centre + sx * part.half.x() * ex + sy * part.half.y() * ey) << " ";
    o << "\" " << style << "/>\n";
  }
}

void drawGoalHeading(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double ringPx,
                     const std::string &color) {
  const double cx = v.px(p), cy = v.py(p), dx = std::cos(yaw), dy = -std::sin(yaw);
  o << "<line x1=\"" << num(cx + dx * 0.65 * ringPx) << "\" y1=\"" << num(cy + dy * 0.65 * ringPx) << "\" x2=\""
    << num(cx + dx * ringPx) << "\" y2=\"" << num(cy + dy * ringPx) << "\" stroke=\"" << color
    << "\" stroke-width=\"2\"/>\n";
}

void drawGoalMark(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double radiusPx,
                  const std::string &color) {
  const double cx = v.px(p), cy = v.py(p), dx = std::cos(yaw), dy = -std::sin(yaw);
  o << "<path class=\"goal-mark\" d=\"M" << num(cx - 3) << "," << num(cy) << "H" << num(cx + 3) << "M" << num(cx) << ","
    << num(cy - 3) << "V" << num(cy + 3) << "M" << num(cx) << "," << num(cy) << "L" << num(cx + dx * radiusPx) << ","
    << num(cy + dy * radiusPx) << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.5\"/>\n";
}

} // namespace karc::svg
