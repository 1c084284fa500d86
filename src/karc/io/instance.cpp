#include "karc/io/instance.hpp"

#include "karc/io/yaml_util.hpp"

#include <cmath>
#include <sstream>

namespace karc {

namespace {

Obstacle parseObstacle(const yaml::Ctx &c, const YAML::Node &n, int dim, const std::string &f) {
  Obstacle o;
  o.line = c.line(n);
  const YAML::Node tn = c.require(n, "type", f + ".type");
  const std::string type = c.string(tn, f + ".type");
  const YAML::Node cn = c.require(n, "center", f + ".center");
  const Vec center = c.coordinates(cn, f + ".center");
  if (center.size() != dim)
    c.fail(cn, f + ".center", "expected " + std::to_string(dim) + " numbers, got " + std::to_string(center.size()));
  o.center.head(dim) = center;
  const YAML::Node sn = c.require(n, "size", f + ".size");
  const Vec size = c.vector(sn, f + ".size");
  if (type == "box") {
    o.type = Obstacle::Type::Box;
    if (size.size() != dim)
      c.fail(sn, f + ".size", "expected " + std::to_string(dim) + " numbers, got " + std::to_string(size.size()));
    if ((size.array() <= 0).any())
      c.fail(sn, f + ".size", "side lengths must be positive");
    for (size_t i = 0; i < sn.size(); ++i)
      c.length(sn[i], f + ".size[" + std::to_string(i) + "]");
    o.half.head(dim) = size / 2;
  } else if (type == "sphere") {
    o.type = Obstacle::Type::Sphere;
    if (size.size() < 1)
      c.fail(sn, f + ".size", "expected the radius");
    if (size[0] <= 0)
      c.fail(sn, f + ".size", "radius must be positive");
    o.radius = c.length(sn[0], f + ".size[0]");
  } else {
    c.fail(tn, f + ".type", "unknown obstacle type '" + yaml::excerpt(type) + "' (expected box or sphere)");
  }
  return o;
}

} // namespace

Instance parseInstance(const std::string &text, const std::string &source) {
  const yaml::Ctx c{source};
  Instance inst;
  inst.source = source;
  const YAML::Node root = yaml::parse(text, source);
  if (root.IsNull())
    c.fail(root, "document", "empty file (expected a map with keys environment and robots)");
  if (!root.IsMap())
    c.fail(root, "document", "expected a map with keys environment and robots");
  try {
    if (root["name"])
      inst.name = c.string(root["name"], "name");
    const YAML::Node env = c.require(root, "environment", "environment");
    const YAML::Node mn = c.require(env, "min", "environment.min");
    const YAML::Node mx = c.require(env, "max", "environment.max");
    const Vec lo = c.coordinates(mn, "environment.min"), hi = c.coordinates(mx, "environment.max");
    if (lo.size() != 2 && lo.size() != 3)
      c.fail(mn, "environment.min", "expected 2 or 3 numbers");
    if (hi.size() != lo.size())
      c.fail(mx, "environment.max", "expected " + std::to_string(lo.size()) + " numbers like environment.min");
    if ((hi.array() <= lo.array()).any())
      c.fail(mx, "environment.max", "must be greater than environment.min");
    inst.env.dim = static_cast<int>(lo.size());
    inst.env.min.head(inst.env.dim) = lo;
    inst.env.max.head(inst.env.dim) = hi;
    if (const YAML::Node obs = env["obstacles"]; obs && !obs.IsNull()) {
      if (!obs.IsSequence())
        c.fail(obs, "environment.obstacles", "expected a list");
      if (obs.size() > kMaxObstacles)
        c.fail(obs, "environment.obstacles",
               std::to_string(obs.size()) + " obstacles, at most " + std::to_string(kMaxObstacles) + " are accepted");
      for (size_t i = 0; i < obs.size(); ++i)
        inst.env.obstacles.push_back(
            parseObstacle(c, obs[i], inst.env.dim, "environment.obstacles[" + std::to_string(i) + "]"));
    }
    if (root["goal_tolerance"]) {
      inst.goalTolerance = c.length(root["goal_tolerance"], "goal_tolerance");
    }
    const YAML::Node robots = c.require(root, "robots", "robots");
    if (!robots.IsSequence() || robots.size() == 0)
      c.fail(robots, "robots", "expected a non-empty list");
    if (robots.size() > kMaxRobots)
      c.fail(robots, "robots",
             std::to_string(robots.size()) + " robots, at most " + std::to_string(kMaxRobots) + " are accepted");
    for (size_t i = 0; i < robots.size(); ++i) {
      const std::string f = "robots[" + std::to_string(i) + "]";
      const YAML::Node r = robots[i];
      RobotSpec spec;
      spec.line = c.line(r);
      const YAML::Node tn = c.require(r, "type", f + ".type");
      spec.type = c.string(tn, f + ".type");
      spec.model = makeModel(spec.type);
      if (!spec.model) {
        std::string known;
        for (const auto &m : modelNames())
          known += (known.empty() ? "" : ", ") + m;
        c.fail(tn, f + ".type", "unknown model '" + yaml::excerpt(spec.type) + "' (known: " + known + ")");
      }
      if (spec.model->workspaceDim() != inst.env.dim)
        c.fail(tn, f + ".type",
               "model '" + spec.type + "' is " + std::to_string(spec.model->workspaceDim()) +
                   "D but the environment is " + std::to_string(inst.env.dim) + "D");
      for (const char *key : {"start", "goal"}) {
        const YAML::Node sn = c.require(r, key, f + "." + key);
        Vec v = c.vector(sn, f + "." + key);
        if (v.size() != spec.model->stateDim())
          c.fail(sn, f + "." + key,
                 "expected " + std::to_string(spec.model->stateDim()) + " numbers for model '" + spec.type + "', got " +
                     std::to_string(v.size()));
        (std::string(key) == "start" ? spec.start : spec.goal) = v;
      }
      spec.radius = spec.model->radius();
      spec.footprint = spec.model->footprint();
      if (r["radius"]) {
        spec.radius = c.length(r["radius"], f + ".radius");
        spec.footprint = Footprint::disc(spec.radius);
      }
      inst.robots.push_back(std::move(spec));
    }
  } catch (const YAML::Exception &e) {
    inputError(source, e.mark.line + 1, "", e.msg);
  }
  validateInstance(inst);
  return inst;
}

Instance loadInstance(const std::string &path) { return parseInstance(yaml::readFile(path), path); }

void validateInstance(const Instance &inst) {
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    const auto &r = inst.robots[i];
    for (const char *key : {"start", "goal"}) {
      const bool isStart = std::string(key) == "start";
      const Vec &x = isStart ? r.start : r.goal;
      const std::string f = "robots[" + std::to_string(i) + "]." + key;
      for (Eigen::Index k = 0; k < x.size(); ++k)
        if (x[k] < r.model->stateLower()[k] || x[k] > r.model->stateUpper()[k])
          inputError(inst.source, r.line, f,
                     "component " + std::to_string(k) + " = " + formatDouble(x[k]) + " is outside the model's bounds");
      for (const AngleLimit &l : r.model->angleLimits())
        if (std::abs(wrapAngle(x[l.a] - x[l.b])) > l.limit)
          inputError(inst.source, r.line, f,
                     "components " + std::to_string(l.a) + " and " + std::to_string(l.b) + " differ by more than " +
                         formatDouble(l.limit));
      const Eigen::Vector3d p = r.model->position(x);
      if (!inst.env.inside(p))
        inputError(inst.source, r.line, f, "position is outside the workspace");
      const Footprint shape = r.shape();
      const PlacedFootprint placed = place(shape, *r.model, x);
      if (int o = placed.collidingObstacle(inst.env); o >= 0)
        inputError(inst.source, r.line, f,
                   "robot " + std::to_string(i) + " (" + describeFootprint(shape) + ") collides with obstacle " +
                       std::to_string(o) +
                       (inst.env.obstacles[o].line ? " (environment.obstacles[" + std::to_string(o) + "] at line " +
                                                         std::to_string(inst.env.obstacles[o].line) + ")"
                                                   : ""));
      for (size_t j = 0; j < i; ++j) {
        const auto &q = inst.robots[j];
        const Footprint other = q.shape();
        if (placed.separation(place(other, *q.model, isStart ? q.start : q.goal)) < 0.0)
          inputError(inst.source, r.line, f, "robot " + std::to_string(i) + " overlaps robot " + std::to_string(j));
      }
    }
  }
}

std::string instanceToYaml(const Instance &inst) {
  std::ostringstream s;
  const int d = inst.env.dim;
  if (!inst.name.empty())
    s << "name: " << yaml::quote(inst.name) << "\n";
  s << "environment:\n  min: " << yaml::flow(inst.env.min.head(d)) << "\n  max: " << yaml::flow(inst.env.max.head(d))
    << "\n  obstacles:";
  if (inst.env.obstacles.empty())
    s << " []";
  s << "\n";
  for (const auto &o : inst.env.obstacles) {
    if (o.type == Obstacle::Type::Box)
      s << "    - {type: box, center: " << yaml::flow(o.center.head(d)) << ", size: " << yaml::flow(2 * o.half.head(d))
        << "}\n";
    else
      s << "    - {type: sphere, center: " << yaml::flow(o.center.head(d)) << ", size: [" << formatDouble(o.radius)
        << "]}\n";
  }
  s << "robots:\n";
  for (const auto &r : inst.robots) {
    s << "  - type: " << r.type << "\n    start: " << yaml::flow(r.start) << "\n    goal: " << yaml::flow(r.goal)
      << "\n";
    if (r.radius != r.model->radius())
      s << "    radius: " << formatDouble(r.radius) << "\n";
  }
  s << "goal_tolerance: " << formatDouble(inst.goalTolerance) << "\n";
  return s.str();
}

} // namespace karc
