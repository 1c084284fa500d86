// SVG renderer: pixel coordinates are computed here (y up in the world, down in SVG), so
// text is never mirrored and strokes keep their width at every scale.
#include "karc/render/svg.hpp"

#include "karc/render/palette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace karc {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string escape(const std::string &s) {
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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// Grid spacing of at least 30 px from 0.5, 1, 2, 5, 10, ... m.
double gridStep(double scale) {
  for (double s = 0.5;; s *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (s * m * scale >= 30 || !std::isfinite(s * m))
        return s * m;
}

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
               << "\" text-anchor=\"middle\">" << fmt(t) << "</text>\n";
      else
        labels << "<text x=\"" << num(v.left - 4) << "\" y=\"" << num(v.py(a) + 3) << "\" text-anchor=\"end\">"
               << fmt(t) << "</text>\n";
    }
  }
  o << "</g>\n<g class=\"ticks\" font-size=\"10\" fill=\"#777\">\n" << labels.str() << "</g>\n";
  const char *names = "xyz";
  o << "<text x=\"" << num(v.left + v.width() / 2) << "\" y=\"" << num(v.top + v.height() + 27)
    << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#444\">" << names[v.ax] << " (m) — " << escape(v.label)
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

/// Start heading: an arrow sticking out of the footprint (top views only).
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

/// A footprint that is not a single disc at state x: each box part as a polygon turned with
/// its angle (the car's box and its trailer's), each disc as a circle. `style` is appended.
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

/// Goal heading: a hand from near the centre to the dashed goal ring, unlike the start's arrow.
void drawGoalHeading(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double ringPx,
                     const std::string &color) {
  const double cx = v.px(p), cy = v.py(p), dx = std::cos(yaw), dy = -std::sin(yaw);
  o << "<line x1=\"" << num(cx + dx * 0.65 * ringPx) << "\" y1=\"" << num(cy + dy * 0.65 * ringPx) << "\" x2=\""
    << num(cx + dx * ringPx) << "\" y2=\"" << num(cy + dy * ringPx) << "\" stroke=\"" << color
    << "\" stroke-width=\"2\"/>\n";
}

/// Goal of a box robot, as the HTML viewer marks it inside the dashed goal footprint: a small
/// cross at the centre and a line from it along the goal heading out to the covering radius.
void drawGoalMark(std::ostream &o, const View &v, const Eigen::Vector3d &p, double yaw, double radiusPx,
                  const std::string &color) {
  const double cx = v.px(p), cy = v.py(p), dx = std::cos(yaw), dy = -std::sin(yaw);
  o << "<path class=\"goal-mark\" d=\"M" << num(cx - 3) << "," << num(cy) << "H" << num(cx + 3) << "M" << num(cx) << ","
    << num(cy - 3) << "V" << num(cy + 3) << "M" << num(cx) << "," << num(cy) << "L" << num(cx + dx * radiusPx) << ","
    << num(cy + dy * radiusPx) << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.5\"/>\n";
}

/// Indices of at most kSvgMaxPolylinePoints states, evenly spread, first and last kept.
std::vector<size_t> decimate(size_t n) {
  std::vector<size_t> idx;
  const size_t m = std::min<size_t>(n, kSvgMaxPolylinePoints);
  for (size_t k = 0; k < m; ++k)
    idx.push_back(m == 1 ? 0 : static_cast<size_t>(std::llround(static_cast<double>(k) * (n - 1) / (m - 1))));
  return idx;
}

/// States of trajectory i that can be drawn: the leading run of finite states of the right size.
size_t drawableStates(const RobotSpec &r, const Trajectory &t) {
  size_t n = 0;
  while (n < t.states.size() && t.states[n].size() == r.model->stateDim() && t.states[n].allFinite())
    ++n;
  return n;
}

/// Where violation v happened, for each robot it involves. Only kinds with a meaningful
/// place are marked (collision, obstacle, workspace, start, goal); the rest are counted
/// in the title.
std::vector<Eigen::Vector3d> violationPlaces(const Instance &inst, const Solution &sol, const Violation &v) {
  std::vector<Eigen::Vector3d> out;
  const int n = static_cast<int>(std::min(inst.robots.size(), sol.result.size()));
  auto wellFormed = [&](int i) {
    if (i < 0 || i >= n)
      return false;
    const Trajectory &t = sol.result[static_cast<size_t>(i)];
    return !t.states.empty() && drawableStates(inst.robots[i], t) == t.states.size() &&
           t.actions.size() + 1 == t.states.size() && t.durations.size() == t.actions.size();
  };
  if (v.kind == ViolationKind::Collision) {
    for (int i : {v.robot, v.other})
      if (wellFormed(i))
        out.push_back(motionOf(*inst.robots[i].model, sol.result[i], inst.robots[i].radius).at(v.time));
  } else if ((v.kind == ViolationKind::Obstacle || v.kind == ViolationKind::Workspace ||
              v.kind == ViolationKind::Start || v.kind == ViolationKind::Goal) &&
             v.robot >= 0 && v.robot < n && v.step >= 0) {
    const auto &r = inst.robots[v.robot];
    const Trajectory &t = sol.result[v.robot];
    if (static_cast<size_t>(v.step) < drawableStates(r, t))
      out.push_back(r.model->position(t.states[v.step]));
  }
  return out;
}

} // namespace

std::string renderSvg(const Instance &inst, const Solution *sol, const CheckReport *report) {
  const int dim = inst.env.dim;
  const int n = static_cast<int>(inst.robots.size());
  const double margin = 52, titleH = 58;

  // Drawn extent: the workspace plus whatever of the motions leaves it, at most a quarter
  // of the workspace on each side (the rest is clipped).
  const Eigen::Vector3d ext = inst.env.max - inst.env.min;
  Eigen::Vector3d lo = inst.env.min, hi = inst.env.max;
  std::vector<double> ys, zs;
  for (int i = 0; i < n; ++i) {
    const RobotSpec &r = inst.robots[i];
    auto include = [&](const Eigen::Vector3d &p) {
      lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(r.radius));
      hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(r.radius));
    };
    for (const Vec *x : {&r.start, &r.goal}) {
      const Eigen::Vector3d p = r.model->position(*x);
      ys.push_back(p.y());
      zs.push_back(p.z());
      include(p);
    }
    if (sol && static_cast<size_t>(i) < sol->result.size()) {
      const Trajectory &t = sol->result[static_cast<size_t>(i)];
      for (size_t k = 0, m = drawableStates(r, t); k < m; ++k)
        include(r.model->position(t.states[k]));
    }
  }
  lo = lo.cwiseMax(inst.env.min - 0.25 * ext);
  hi = hi.cwiseMin(inst.env.max + 0.25 * ext);
  if (dim == 2)
    lo.z() = hi.z() = 0;
  const Eigen::Vector3d shown = hi - lo;

  // Views and scale: the longest side gets about 800 px (640 per view in 3D).
  std::vector<View> views(dim == 3 ? 2 : 1);
  const double longest = std::max({shown.x(), shown.y(), shown.z()});
  const double scale = std::min((dim == 3 ? 640.0 : 800.0) / longest, 400.0);
  double x = margin;
  for (size_t k = 0; k < views.size(); ++k) {
    View &v = views[k];
    v.ay = k == 0 ? 1 : 2;
    v.lo = lo;
    v.hi = hi;
    v.wsLo = inst.env.min;
    v.wsHi = inst.env.max;
    v.scale = scale;
    v.left = x;
    v.top = titleH + 10;
    v.clip = "view" + std::to_string(k);
    if (dim == 3) {
      v.cutAxis = k == 0 ? 2 : 1;
      v.cut = median(k == 0 ? zs : ys);
      v.label = std::string(k == 0 ? "top view, section z = " : "side view, section y = ") + fmt(v.cut) + " m";
    } else {
      v.label = "top view";
    }
    x += v.width() + margin + 16;
  }
  double viewsH = 0;
  for (const auto &v : views)
    viewsH = std::max(viewsH, v.height());
  const double width = std::max(x - 16, 600.0);

  // Legend: one entry per robot in as many columns as fit; the model only when they differ.
  std::vector<std::string> types;
  for (const auto &r : inst.robots)
    if (std::find(types.begin(), types.end(), r.type) == types.end())
      types.push_back(r.type);
  std::string models;
  for (const auto &t : types)
    models += (models.empty() ? "" : ", ") + t;
  const bool mixed = types.size() > 1;
  const bool boxes =
      std::any_of(inst.robots.begin(), inst.robots.end(), [](const RobotSpec &r) { return !r.shape().isDisc(); });
  const double entryW = mixed ? 150 : 44, entryH = 18;
  const int cols = std::max(1, static_cast<int>((width - 2 * margin) / entryW));
  const int rows = (n + cols - 1) / cols;
  const double legendTop = views[0].top + viewsH + 46;
  const double height = legendTop + 26 + rows * entryH + 16;

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width)
    << "\" height=\"" << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"#f7f7f7\"/>\n";

  // Title: name, then either the solution's numbers and verdict or the instance's contents.
  std::string info;
  if (sol) {
    const double cost = report ? report->cost : sol->cost, makespan = report ? report->makespan : sol->makespan;
    info = "planner " + (sol->planner.empty() ? std::string("?") : sol->planner) + " · cost " + fmt(cost) +
           " s · makespan " + fmt(makespan) + " s";
    if (report && report->valid()) {
      info += " · valid";
    } else if (report) {
      std::map<std::string, int> kinds;
      for (const auto &v : report->violations)
        ++kinds[kindName(v.kind)];
      std::string list;
      for (const auto &[k, c] : kinds)
        list += (list.empty() ? "" : ", ") + std::to_string(c) + " " + k;
      info += " · INVALID: " + std::to_string(report->violations.size()) + " violations (" + list + ")";
    }
  } else {
    info = std::to_string(n) + " robots (" + models + ") · " + std::to_string(inst.env.obstacles.size()) +
           " obstacles · goal tolerance " + fmt(inst.goalTolerance);
  }
  o << "<text x=\"" << num(margin) << "\" y=\"26\" font-size=\"18\" font-weight=\"bold\" fill=\"#222\">"
    << escape(inst.name.empty() ? "unnamed instance" : inst.name) << "</text>\n";
  o << "<text class=\"info\" x=\"" << num(margin) << "\" y=\"46\" font-size=\"13\" fill=\""
    << (report && !report->valid() ? "#c00" : "#444") << "\">" << escape(info) << "</text>\n";

  for (const auto &v : views) {
    drawFrame(o, v);
    o << "<g class=\"obstacles\" stroke-width=\"1\" clip-path=\"url(#" << v.clip << ")\">\n";
    if (v.cutAxis >= 0)
      for (const auto &ob : inst.env.obstacles)
        drawObstacle(o, v, ob, false);
    for (const auto &ob : inst.env.obstacles)
      drawObstacle(o, v, ob, true);
    o << "</g>\n<rect " << rect(v, v.wsLo, v.wsHi) << " fill=\"none\" stroke=\"#222\" stroke-width=\"1.5\"/>\n";
  }

  // Robots, one group each: trajectory first so that the footprints stay on top of it.
  for (int i = 0; i < n; ++i) {
    const RobotSpec &r = inst.robots[i];
    const std::string color = robotColor(i);
    const bool heading = !r.model->angleIndices().empty();
    o << "<g class=\"robot\" id=\"robot-" << i << "\" data-robot=\"" << i << "\">\n<title>robot " << i << " ("
      << escape(r.type) << ")</title>\n";
    const Trajectory *t = sol && static_cast<size_t>(i) < sol->result.size() ? &sol->result[i] : nullptr;
    const size_t m = t ? drawableStates(r, *t) : 0;
    for (const auto &v : views) {
      o << "<g clip-path=\"url(#" << v.clip << ")\">\n";
      const Eigen::Vector3d s = r.model->position(r.start), g = r.model->position(r.goal);
      const double rp = r.radius * v.scale, ring = rp + 2.5; // the goal ring just outside a footprint there
      const bool box = !r.shape().isDisc() && v.ay == 1;
      if (m > 0) {
        o << "<polyline fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.8\" stroke-opacity=\"0.85\" stroke-linejoin=\"round\" points=\"";
        for (size_t k : decimate(m))
          o << v.xy(r.model->position(t->states[k])) << " ";
        o << "\"/>\n";
      } else if (!sol) {
        o << "<line x1=\"" << num(v.px(s)) << "\" y1=\"" << num(v.py(s)) << "\" x2=\"" << num(v.px(g)) << "\" y2=\""
          << num(v.py(g)) << "\" stroke=\"" << color << "\" stroke-width=\"1\" stroke-dasharray=\"1 3\"/>\n";
      }
      if (box) {
        // Boxes (and a trailer) drawn as they are, at the goal dashed, at the start filled.
        drawParts(o, v, r, r.goal, "goal",
                  "fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"");
        drawParts(o, v, r, r.start, "start",
                  "fill=\"" + color + "\" fill-opacity=\"0.18\" stroke=\"" + color + "\" stroke-width=\"2\"");
      } else {
        o << "<circle class=\"goal\" cx=\"" << num(v.px(g)) << "\" cy=\"" << num(v.py(g)) << "\" r=\"" << num(ring)
          << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
        o << "<circle class=\"start\" cx=\"" << num(v.px(s)) << "\" cy=\"" << num(v.py(s)) << "\" r=\"" << num(rp)
          << "\" fill=\"" << color << "\" fill-opacity=\"0.18\" stroke=\"" << color << "\" stroke-width=\"2\"/>\n";
      }
      // Headings and labels in the top view only: in a side view robots of one height overlap.
      if (v.ay == 1) {
        if (heading && box)
          drawGoalMark(o, v, g, r.model->heading(r.goal), rp, color);
        else if (heading)
          drawGoalHeading(o, v, g, r.model->heading(r.goal), ring, color);
        if (heading)
          drawHeading(o, v, s, r.model->heading(r.start), r.radius, color);
        const double fs = std::clamp(rp, 6.0, 12.0);
        o << "<text x=\"" << num(v.px(s)) << "\" y=\"" << num(v.py(s) + 0.35 * fs) << "\" text-anchor=\"middle\" "
          << "font-size=\"" << num(fs) << "\" fill=\"#222\">" << i << "</text>\n";
      }
      o << "</g>\n";
    }
    o << "</g>\n";
  }

  if (sol && report && !report->valid()) {
    o << "<g class=\"violations\" stroke=\"#e00\" stroke-width=\"2.5\" stroke-linecap=\"round\">\n";
    for (const auto &v : views) {
      o << "<g clip-path=\"url(#" << v.clip << ")\">\n";
      std::set<std::pair<long, long>> drawn; // one cross per pixel
      for (const auto &viol : report->violations)
        for (const auto &p : violationPlaces(inst, *sol, viol))
          if (drawn.emplace(std::lround(v.px(p)), std::lround(v.py(p))).second)
            drawCross(o, v, p, 6);
      o << "</g>\n";
    }
    o << "</g>\n";
  }

  o << "<g class=\"legend\" font-size=\"12\" fill=\"#333\">\n";
  o << "<text x=\"" << num(margin) << "\" y=\"" << num(legendTop) << "\">" << (mixed ? "" : escape(models) + " · ")
    << (boxes ? "footprint and arrow: start · dashed footprint: goal" : "disc and arrow: start · dashed ring: goal")
    << (sol ? " · line: trajectory" : " · dotted: start to goal") << (sol && report ? " · red cross: violation" : "")
    << (dim == 3 ? " · dark grey: obstacle in the section, light: beyond it" : " · grey: obstacle") << "</text>\n";
  for (int i = 0; i < n; ++i) {
    const double ex = margin + (i % cols) * entryW, ey = legendTop + 22 + (i / cols) * entryH;
    o << "<circle cx=\"" << num(ex + 6) << "\" cy=\"" << num(ey - 4) << "\" r=\"5.5\" fill=\"" << robotColor(i)
      << "\"/><text x=\"" << num(ex + 16) << "\" y=\"" << num(ey) << "\">" << i
      << (mixed ? " " + escape(inst.robots[i].type) : "") << "</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

} // namespace karc
