// SVG renderer: the picture's layout (drawn extent, views, title, robots, violation marks,
// legend). Pixel coordinates are computed in svg_draw.cpp (y up in the world, down in SVG),
// so text is never mirrored and strokes keep their width at every scale.
#include "karc/render/svg.hpp"

#include "karc/render/palette.hpp"
#include "karc/render/svg_draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace karc {
namespace {

using namespace svg;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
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
      v.label =
          std::string(k == 0 ? "top view, section z = " : "side view, section y = ") + significant(v.cut, 4) + " m";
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
    info = "planner " + (sol->planner.empty() ? std::string("?") : sol->planner) + " · cost " + significant(cost, 4) +
           " s · makespan " + significant(makespan, 4) + " s";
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
           " obstacles · goal tolerance " + significant(inst.goalTolerance, 4);
  }
  o << "<text x=\"" << num(margin) << "\" y=\"26\" font-size=\"18\" font-weight=\"bold\" fill=\"#222\">"
    << escapeXml(inst.name.empty() ? "unnamed instance" : inst.name) << "</text>\n";
  o << "<text class=\"info\" x=\"" << num(margin) << "\" y=\"46\" font-size=\"13\" fill=\""
    << (report && !report->valid() ? "#c00" : "#444") << "\">" << escapeXml(info) << "</text>\n";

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
      << escapeXml(r.type) << ")</title>\n";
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
  o << "<text x=\"" << num(margin) << "\" y=\"" << num(legendTop) << "\">" << (mixed ? "" : escapeXml(models) + " · ")
    << (boxes ? "footprint and arrow: start · dashed footprint: goal" : "disc and arrow: start · dashed ring: goal")
    << (sol ? " · line: trajectory" : " · dotted: start to goal") << (sol && report ? " · red cross: violation" : "")
    << (dim == 3 ? " · dark grey: obstacle in the section, light: beyond it" : " · grey: obstacle") << "</text>\n";
  for (int i = 0; i < n; ++i) {
    const double ex = margin + (i % cols) * entryW, ey = legendTop + 22 + (i / cols) * entryH;
    o << "<circle cx=\"" << num(ex + 6) << "\" cy=\"" << num(ey - 4) << "\" r=\"5.5\" fill=\"" << robotColor(i)
      << "\"/><text x=\"" << num(ex + 16) << "\" y=\"" << num(ey) << "\">" << i
      << (mixed ? " " + escapeXml(inst.robots[i].type) : "") << "</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

} // namespace karc
