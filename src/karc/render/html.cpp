#include "karc/render/html.hpp"

#include "karc/render/assets.hpp"
#include "karc/render/palette.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

namespace karc {

namespace {

/// Fixed-point scale of the embedded numbers: 4 decimals.
constexpr double kScale = 1e4;
/// Larger magnitudes are not drawable (and would overflow the fixed-point integers).
constexpr double kDrawable = 1e9;

bool drawable(const Vec &v, Eigen::Index dim) {
  if (v.size() != dim)
    return false;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(std::abs(v[i]) < kDrawable))
      return false;
  return true;
}

/// The longest well-formed prefix of `traj` (or just `start` when it has none): what
/// can be drawn of a trajectory the checker may reject.
Trajectory drawablePrefix(const Model &m, const Trajectory *traj, const Vec &start) {
  Trajectory out;
  if (!traj || traj->states.empty() || !drawable(traj->states.front(), m.stateDim())) {
    out.states.push_back(start);
    return out;
  }
  out.states.push_back(traj->states.front());
  for (size_t k = 0; k + 1 < traj->states.size() && k < traj->actions.size() && k < traj->durations.size(); ++k) {
    const double dt = traj->durations[k];
    if (!drawable(traj->actions[k], m.controlDim()) || !drawable(traj->states[k + 1], m.stateDim()) ||
        !(dt >= 0.0 && dt < kDrawable))
      break;
    out.states.push_back(traj->states[k + 1]);
    out.actions.push_back(traj->actions[k]);
    out.durations.push_back(dt);
  }
  return out;
}

void number(std::string &out, double v) {
  if (!std::isfinite(v)) { // a broken solution's cost or times
    out += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4f", std::round(v * kScale) / kScale);
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.')
    s.pop_back();
  out += s == "-0" ? "0" : s;
}

void point(std::string &out, const Eigen::Vector3d &p, int dim) {
  out += '[';
  for (int c = 0; c < dim; ++c) {
    if (c)
      out += ',';
    number(out, p[c]);
  }
  out += ']';
}

/// Rows of `dim` values as fixed-point integers, each the difference to the same
/// component one row earlier: smooth motions give short numbers (docs/viewer.md).
class DeltaArray {
public:
  DeltaArray(std::string &out, int dim) : out_(out), last_(static_cast<size_t>(dim), 0) { out_ += '['; }
  void row(const double *v) {
    for (size_t c = 0; c < last_.size(); ++c) {
      const long long q = std::llround(v[c] * kScale);
      if (!first_)
        out_ += ',';
      first_ = false;
      out_ += std::to_string(q - last_[c]);
      last_[c] = q;
    }
  }
  void close() { out_ += ']'; }

private:
  std::string &out_;
  std::vector<long long> last_;
  bool first_ = true;
};

/// A JSON string that is also safe inside a <script> element.
std::string jsonString(const std::string &s) {
  const std::string j = nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  for (char ch : j)
    out += ch == '<' ? std::string("\\u003c") : std::string(1, ch);
  return out;
}

std::string dataJson(const Instance &inst, const Solution &sol, const CheckReport &report) {
  int dim = inst.env.dim;
  for (const auto &r : inst.robots)
    dim = std::max(dim, r.model->workspaceDim());

  std::vector<Motion> motions;
  std::string name = inst.name;
  if (name.empty() && inst.source != Instance{}.source)
    name = std::filesystem::path(inst.source).stem().string();
  std::string o = "{\"name\":" + jsonString(name) + ",\"planner\":" + jsonString(sol.planner);
  o += ",\"solved\":" + std::string(sol.solved ? "true" : "false");
  o += ",\"valid\":" + std::string(report.valid() ? "true" : "false");
  o += ",\"cost\":";
  number(o, report.cost);
  o += ",\"makespan\":";
  number(o, report.makespan);
  o += ",\"dim\":" + std::to_string(dim) + ",\"scale\":";
  number(o, kScale);

  o += ",\"env\":{\"min\":";
  point(o, inst.env.min, dim);
  o += ",\"max\":";
  point(o, inst.env.max, dim);
  o += ",\"obstacles\":[";
  for (size_t i = 0; i < inst.env.obstacles.size(); ++i) {
    const Obstacle &ob = inst.env.obstacles[i];
    o += i ? ",{" : "{";
    o += "\"c\":";
    point(o, ob.center, dim);
    if (ob.type == Obstacle::Type::Box) {
      o += ",\"h\":";
      point(o, ob.half, dim);
    } else {
      o += ",\"r\":";
      number(o, ob.radius);
    }
    o += '}';
  }
  o += "]}";

  o += ",\"robots\":[";
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    const RobotSpec &spec = inst.robots[i];
    const Model &m = *spec.model;
    const Trajectory traj = drawablePrefix(m, i < sol.result.size() ? &sol.result[i] : nullptr, spec.start);
    motions.push_back(motionOf(m, traj, spec.radius));
    const Motion &mo = motions.back();
    const bool heading = !m.angleIndices().empty();
    o += i ? ",{" : "{";
    o += "\"type\":" + jsonString(spec.type) + ",\"r\":";
    number(o, spec.radius);
    o += ",\"color\":" + jsonString(robotColor(static_cast<int>(i)));
    o += ",\"heading\":" + std::string(heading ? "true" : "false");
    o += ",\"ang\":[";
    for (size_t a = 0; a < m.angleIndices().size(); ++a) {
      if (a)
        o += ',';
      o += std::to_string(m.angleIndices()[a]);
    }
    o += "],\"sd\":" + std::to_string(m.stateDim()) + ",\"cd\":" + std::to_string(m.controlDim());
    // A footprint that is not one disc: its parts (box half sides or disc radius, the state
    // component that turns it, the centre's offset in that angle's frame), drawn as the SVG does.
    if (const Footprint shape = spec.shape(); !shape.isDisc()) {
      o += ",\"parts\":[";
      for (size_t j = 0; j < shape.parts.size(); ++j) {
        const FootprintPart &part = shape.parts[j];
        o += j ? ",{" : "{";
        if (part.shape == FootprintPart::Shape::Box) {
          o += "\"b\":[";
          number(o, part.half.x());
          o += ',';
          number(o, part.half.y());
          o += ']';
        } else {
          o += "\"r\":";
          number(o, part.radius);
        }
        o += ",\"a\":" + std::to_string(part.angle) + ",\"o\":[";
        number(o, part.offset.x());
        o += ',';
        number(o, part.offset.y());
        o += "]}";
      }
      o += ']';
    }
    o += ",\"goal\":";
    point(o, m.position(spec.goal), dim);
    o += ",\"gh\":";
    number(o, m.heading(spec.goal));
    o += ",\"gs\":[";
    for (int c = 0; c < m.stateDim(); ++c) {
      if (c)
        o += ',';
      number(o, spec.goal[c]);
    }
    o += ']';
    o += ",\"n\":" + std::to_string(mo.times.size());

    o += ",\"t\":";
    DeltaArray t(o, 1);
    for (double v : mo.times)
      t.row(&v);
    t.close();
    o += ",\"p\":";
    DeltaArray p(o, dim);
    for (const auto &v : mo.pos)
      p.row(v.data());
    p.close();
    if (heading) {
      o += ",\"h\":";
      DeltaArray h(o, 1);
      for (const auto &x : traj.states) {
        const double v = m.heading(x);
        h.row(&v);
      }
      h.close();
    }
    o += ",\"x\":";
    DeltaArray x(o, m.stateDim());
    for (const auto &v : traj.states)
      x.row(v.data());
    x.close();
    o += ",\"u\":";
    DeltaArray u(o, m.controlDim());
    for (const auto &v : traj.actions)
      u.row(v.data());
    u.close();
    o += '}';
  }
  o += ']';

  o += ",\"violations\":[";
  const int nrobots = static_cast<int>(motions.size());
  for (size_t i = 0; i < report.violations.size(); ++i) {
    const Violation &v = report.violations[i];
    o += i ? ",{" : "{";
    o += "\"kind\":" + jsonString(kindName(v.kind)) + ",\"robot\":" + std::to_string(v.robot) +
         ",\"other\":" + std::to_string(v.other) + ",\"step\":" + std::to_string(v.step) + ",\"time\":";
    number(o, v.time);
    o += ",\"msg\":" + jsonString(describe(v));
    if (v.robot >= 0 && v.robot < nrobots && std::isfinite(v.time)) {
      const Motion &mo = motions[static_cast<size_t>(v.robot)];
      o += ",\"a\":";
      point(o, mo.at(v.time), dim);
      // The whole offending motion, so the place is visible even between knots.
      if (v.kind == ViolationKind::Obstacle && v.step >= 0 && static_cast<size_t>(v.step) + 1 < mo.pos.size()) {
        o += ",\"b\":";
        point(o, mo.pos[static_cast<size_t>(v.step) + 1], dim);
      }
      if (v.kind == ViolationKind::Collision && v.other >= 0 && v.other < nrobots) {
        o += ",\"o\":";
        point(o, motions[static_cast<size_t>(v.other)].at(v.time), dim);
      }
    }
    o += '}';
  }
  o += "]}";
  return o;
}

/// `marker` in `page` replaced by `text` (each marker is in the page exactly once).
void fill(std::string &page, std::string_view marker, std::string_view text) {
  const size_t at = page.find(marker);
  if (at == std::string::npos)
    throw std::logic_error("viewer.html: no " + std::string(marker));
  page.replace(at, marker.size(), text);
}

/// The page from src/karc/render/assets (embedded at build time): markup, style and
/// player; the data goes where viewer.html has @KARC_DATA@.
const std::string &page() {
  static const std::string p = [] {
    std::string html(embeddedAsset("viewer.html"));
    fill(html, "@KARC_STYLE@", embeddedAsset("viewer.css"));
    fill(html, "@KARC_PLAYER@", embeddedAsset("viewer.js"));
    return html;
  }();
  return p;
}

} // namespace

std::string renderHtml(const Instance &inst, const Solution &sol, const CheckReport &report) {
  std::string html = page();
  fill(html, "@KARC_DATA@", dataJson(inst, sol, report));
  return html;
}

} // namespace karc
