// The SVG renderer's drawing pieces (svg.cpp): one orthographic view of the world in
// pixels (y up in the world, down in SVG) and what is drawn in it (frame and grid,
// obstacles, footprints, headings, violation crosses), numbers and text as SVG wants them.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/util/text.hpp"

#include <Eigen/Core>
#include <ostream>
#include <string>

namespace karc::svg {

/// A pixel coordinate (one decimal); labels use significant(v, 4), text escapeXml (util/text.hpp).
inline std::string num(double v) { return fixed(v, 1); }

/// One orthographic view: world axes `ax` (right) and `ay` (up) drawn at `scale` px/m.
struct View {
  int ax = 0, ay = 1;
  double left = 0, top = 0, scale = 1;
  Eigen::Vector3d lo, hi;     ///< drawn extent: the workspace, widened for motions leaving it
  Eigen::Vector3d wsLo, wsHi; ///< the workspace
  std::string clip;           ///< id of the clipPath of the drawn extent
  int cutAxis = -1;           ///< 3D: the axis the view looks along, cut at `cut`
  double cut = 0;
  std::string label;

  double width() const { return (hi[ax] - lo[ax]) * scale; }
  double height() const { return (hi[ay] - lo[ay]) * scale; }
  double px(const Eigen::Vector3d &p) const { return left + (p[ax] - lo[ax]) * scale; }
  double py(const Eigen::Vector3d &p) const { return top + (hi[ay] - p[ay]) * scale; }
  std::string xy(const Eigen::Vector3d &p) const { return num(px(p)) + "," + num(py(p)); }
};

/// The attributes x, y, width and height of the rectangle from corner a to corner b.
std::string rect(const View &v, const Eigen::Vector3d &a, const Eigen::Vector3d &b);
/// The view's clip path, background, workspace, grid with labelled ticks and axis names.
void drawFrame(std::ostream &o, const View &v);
/// An obstacle: in 3D `section` draws its cut by the view's section (nothing when it misses
/// it), otherwise its outline beyond.
void drawObstacle(std::ostream &o, const View &v, const Obstacle &ob, bool section);
/// A cross of half size `size` px at p (a violation).
void drawCross(std::ostream &o, const View &v, const Eigen::Vector3d &p, double size);
/// Start heading: an arrow sticking out of the footprint (top views only).
void drawHeading(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double r,
                 const std::string &color);
/// A footprint that is not a single disc at state x: each box part as a polygon turned with
/// its angle (the car's box and its trailer's), each disc as a circle. `style` is appended.
void drawParts(std::ostream &o, const View &v, const RobotSpec &r, const Vec &x, const std::string &cls,
               const std::string &style);
/// Goal heading: a hand from near the centre to the dashed goal ring, unlike the start's arrow.
void drawGoalHeading(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double ringPx,
                     const std::string &color);
/// Goal of a box robot, as the HTML viewer marks it inside the dashed goal footprint: a small
/// cross at the centre and a line from it along the goal heading out to the covering radius.
void drawGoalMark(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double radiusPx,
                  const std::string &color);

} // namespace karc::svg
