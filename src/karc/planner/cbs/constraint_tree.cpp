#include "karc/planner/cbs/constraint_tree.hpp"

#include "karc/planner/cbs/node.hpp"
#include "karc/util/log.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

namespace karc {

namespace {

using cbs::costOf;
using cbs::earliest;
using cbs::Node;
using cbs::pairConflicts;
using cbs::plannedOf;

constexpr double kScan = 0.02;   ///< step of the scan for the end of an overlap
constexpr double kForever = 1e6; ///< length of a constraint whose robots stand overlapping for ever
/// Relative difference below which two node costs tie (then fewer conflicting pairs first).
constexpr double kCostTie = 1e-9;

/// The piece of m over [a, b]: knots at a, at m's knots inside, and at b (standing after m ends).
Motion slice(const Motion &m, double a, double b) {
  Motion s;
  s.radius = m.radius;
  s.pos.push_back(m.at(a));
  s.times.push_back(a);
  for (size_t k = 0; k < m.times.size(); ++k)
    if (m.times[k] > a && m.times[k] < b) {
      s.pos.push_back(m.pos[k]);
      s.times.push_back(m.times[k]);
    }
  s.pos.push_back(m.at(b));
  s.times.push_back(b);
  for (const Motion &c : m.cover)
    s.cover.push_back(slice(c, a, b));
  return s;
}

/// Whether the discs of a and b (their covers where they have one) overlap at time t.
bool overlapAt(const Motion &a, const Motion &b, double t) {
  if ((a.at(t) - b.at(t)).norm() >= a.radius + b.radius)
    return false;
  if (a.cover.empty() && b.cover.empty())
    return true;
  for (const Motion &da : discMotions(a))
    for (const Motion &db : discMotions(b))
      if ((da.at(t) - db.at(t)).norm() < da.radius + db.radius)
        return true;
  return false;
}

/// First scanned instant after `from` at which the footprints no longer overlap.
double separation(const Motion &a, const Motion &b, double from) {
  const double last = std::max(a.end(), b.end());
  for (double t = from + kScan;; t += kScan) {
    if (!overlapAt(a, b, t))
      return t;
    if (t > last)
      return from + kForever; // both stand still, overlapping
  }
}

} // namespace

Constraint constraintFor(int robot, const Motion &robotMotion, int other, const Motion &otherMotion,
                         const Conflict &c) {
  const double from = std::max(otherMotion.start(), c.time - kConstraintPad);
  const double to = separation(robotMotion, otherMotion, c.time) + kConstraintPad;
  Constraint k;
  k.robot = robot;
  k.other = other;
  k.keepOut = slice(otherMotion, from, to);
  return k;
}

std::vector<KeepOut> constraintDiscs(const Constraint &c) { return spanKeepOuts(c.keepOut); }

nlohmann::json CbsStats::toJson() const {
  return {{"ct_nodes_expanded", expanded},
          {"ct_nodes_generated", generated},
          {"conflicts_found", conflictsFound},
          {"conflicts_resolved", conflictsResolved},
          {"low_level_calls", lowLevelCalls},
          {"low_level_failures", lowLevelFailures},
          {"merges", merges},
          {"bypasses", bypasses},
          {"max_constraints_per_robot", maxConstraints}};
}

CbsResult searchConstraintTree(const Instance &inst, LowLevel &low, const CbsOptions &opt) {
  CbsResult res;
  const int n = static_cast<int>(inst.robots.size());
  std::mutex statsMutex;
  auto callLow = [&](const std::vector<int> &robots, const std::vector<const Constraint *> &cons,
                     const std::vector<const Trajectory *> &current, const std::vector<const Motion *> &others) {
    const Stopwatch sw;
    auto r = low.plan(robots, cons, current, others, opt.deadline);
    const std::lock_guard<std::mutex> lock(statsMutex);
    ++res.stats.lowLevelCalls;
    res.stats.lowLevelFailures += r ? 0 : 1;
    res.stats.lowLevelSeconds += sw.seconds();
    return r;
  };
  // Conflicts of `node`, whose robots `changed` differ from those of `parent` (nullptr: all).
  auto findConflicts = [&](Node &node, const Node *parent, const std::vector<int> &changed) {
    const Stopwatch sw;
    std::vector<char> mark(static_cast<size_t>(n), parent ? 0 : 1);
    for (int r : changed)
      mark[static_cast<size_t>(r)] = 1;
    node.conflicts = pairConflicts(node.paths, mark, parent ? parent->conflicts : std::vector<Conflict>{});
    node.conflict = earliest(node.conflicts);
    const std::lock_guard<std::mutex> lock(statsMutex);
    res.stats.conflictSeconds += sw.seconds();
  };

  std::deque<Node> nodes;
  {
    Node root;
    root.paths.resize(static_cast<size_t>(n));
    root.group.resize(static_cast<size_t>(n));
    std::vector<std::optional<std::vector<Trajectory>>> first(static_cast<size_t>(n));
    parallelFor(n, opt.threads, [&](int i) { first[static_cast<size_t>(i)] = callLow({i}, {}, {}, {}); });
    for (int i = 0; i < n; ++i) {
      auto &t = first[static_cast<size_t>(i)];
      if (!t) {
        res.status = opt.deadline.expired() ? "time limit" : "root: robot " + std::to_string(i) + " has no trajectory";
        return res;
      }
      root.paths[static_cast<size_t>(i)] = plannedOf(inst, i, t->front());
      root.group[static_cast<size_t>(i)] = i;
    }
    root.cost = costOf(root.paths);
    findConflicts(root, nullptr, {});
    nodes.push_back(std::move(root));
    res.stats.generated = 1;
  }

  // The constraints of `robots` at `node` plus `extra`, without those about robots of the group.
  auto constraintsOf = [&](int node, const std::vector<int> &robots, const Constraint *extra) {
    std::vector<const Constraint *> out;
    auto inGroup = [&](int r) { return std::find(robots.begin(), robots.end(), r) != robots.end(); };
    if (extra)
      out.push_back(extra);
    for (int k = node; k >= 0; k = nodes[static_cast<size_t>(k)].parent) {
      const Constraint *c = nodes[static_cast<size_t>(k)].added.get();
      if (c && inGroup(c->robot) && !inGroup(c->other))
        out.push_back(c);
    }
    return out;
  };
  // A child of `parentId` whose group `robots` is replanned with `extra` added (or merged).
  auto makeChild = [&](int parentId, const std::vector<int> &robots, std::shared_ptr<const Constraint> extra,
                       const std::vector<int> &group) -> std::optional<Node> {
    const Node &parent = nodes[static_cast<size_t>(parentId)];
    const auto cons = constraintsOf(parentId, robots, extra.get());
    std::vector<Trajectory> unpacked;
    for (int r : robots)
      unpacked.push_back(parent.paths[static_cast<size_t>(r)]->traj.unpack());
    std::vector<const Trajectory *> current;
    for (const Trajectory &t : unpacked)
      current.push_back(&t);
    std::vector<const Motion *> others;
    for (int r = 0; r < n; ++r)
      if (std::find(robots.begin(), robots.end(), r) == robots.end())
        others.push_back(&parent.paths[static_cast<size_t>(r)]->motion);
    auto trajs = callLow(robots, cons, current, others);
    if (!trajs)
      return std::nullopt;
    Node child;
    child.parent = parentId;
    child.paths = parent.paths;
    child.group = group;
    child.added = std::move(extra);
    child.constraints = static_cast<int>(cons.size());
    for (size_t k = 0; k < robots.size(); ++k)
      child.paths[static_cast<size_t>(robots[k])] = plannedOf(inst, robots[k], (*trajs)[k]);
    child.cost = costOf(child.paths);
    findConflicts(child, &parent, robots);
    return child;
  };
  auto members = [&](const Node &node, int robot) {
    std::vector<int> g;
    for (int r = 0; r < n; ++r)
      if (node.group[static_cast<size_t>(r)] == node.group[static_cast<size_t>(robot)])
        g.push_back(r);
    return g;
  };

  // Open nodes by (cost, creation index). The next node is, among those of cost at most
  // focal times the least, the one with the fewest conflicting pairs (then cost, index).
  std::set<std::pair<double, int>> open{{nodes.front().cost, 0}};
  auto pop = [&] {
    const double bound = open.begin()->first * std::max(opt.focal, 1.0 + kCostTie);
    auto best = open.begin();
    size_t fewest = nodes[static_cast<size_t>(best->second)].conflicts.size();
    for (auto it = std::next(best); it != open.end() && it->first <= bound && fewest > 0; ++it)
      if (const size_t k = nodes[static_cast<size_t>(it->second)].conflicts.size(); k < fewest) {
        best = it;
        fewest = k;
      }
    const int id = best->second;
    open.erase(best);
    return id;
  };
  std::map<std::pair<int, int>, int> pairCounts;
  res.status = "tree exhausted";
  while (!open.empty()) {
    if (opt.deadline.expired()) {
      res.status = "time limit";
      break;
    }
    const int id = pop();
    ++res.stats.expanded;
    const Node &node = nodes[static_cast<size_t>(id)];
    if (!node.conflict) {
      for (const auto &p : node.paths)
        res.trajs.push_back(p->traj.unpack());
      res.success = true;
      res.status = "solved";
      break;
    }
    ++res.stats.conflictsFound;
    const Conflict c = *node.conflict;
    const bool logged = logEnabled(LogLevel::Info) && (res.stats.expanded <= 10 || res.stats.expanded % 100 == 0);
    if (logged || opt.onExpand) {
      std::ostringstream line;
      line << opt.name << ": node " << id << " (expanded " << res.stats.expanded << ", open " << open.size()
           << "): cost " << node.cost << ", " << node.conflicts.size() << " conflicting pairs, first " << c.a << "-"
           << c.b << " at t=" << c.time;
      if (logged)
        logLine(LogLevel::Info, line.str());
      if (opt.onExpand)
        opt.onExpand(line.str());
    }
    if (node.group[static_cast<size_t>(c.a)] == node.group[static_cast<size_t>(c.b)])
      continue; // a merged group's own plan collides: the low level failed it, drop the node
    const int count = ++pairCounts[{c.a, c.b}];
    std::vector<std::optional<Node>> children;
    if (opt.mergeBound > 0 && count >= opt.mergeBound) {
      std::vector<int> group = node.group, robots = members(node, c.a);
      const int into = std::min(group[static_cast<size_t>(c.a)], group[static_cast<size_t>(c.b)]);
      for (int r : members(node, c.b))
        robots.push_back(r);
      std::sort(robots.begin(), robots.end());
      for (int r : robots)
        group[static_cast<size_t>(r)] = into;
      children.push_back(makeChild(id, robots, nullptr, group));
      ++res.stats.merges;
    } else {
      const std::array<std::pair<int, int>, 2> sides{{{c.a, c.b}, {c.b, c.a}}};
      children.resize(2);
      parallelFor(2, opt.threads, [&](int s) {
        const auto [robot, other] = sides[static_cast<size_t>(s)];
        auto k =
            std::make_shared<const Constraint>(constraintFor(robot, node.paths[static_cast<size_t>(robot)]->motion,
                                                             other, node.paths[static_cast<size_t>(other)]->motion, c));
        children[static_cast<size_t>(s)] = makeChild(id, members(node, robot), std::move(k), node.group);
      });
    }
    if (opt.bypass && children.size() == 2) {
      const auto by = std::find_if(children.begin(), children.end(), [&](const std::optional<Node> &k) {
        return k && k->cost <= node.cost * (1.0 + kCostTie) && k->conflicts.size() < node.conflicts.size();
      });
      if (by != children.end()) {
        Node &self = nodes[static_cast<size_t>(id)];
        self.paths = std::move((*by)->paths);
        self.conflicts = std::move((*by)->conflicts);
        self.conflict = (*by)->conflict;
        self.cost = (*by)->cost;
        open.insert({self.cost, id});
        ++res.stats.bypasses;
        continue;
      }
    }
    for (auto &child : children) {
      if (!child)
        continue;
      ++res.stats.generated;
      ++res.stats.conflictsResolved;
      res.stats.maxConstraints = std::max(res.stats.maxConstraints, child->constraints);
      nodes.push_back(std::move(*child));
      open.insert({nodes.back().cost, static_cast<int>(nodes.size()) - 1});
    }
    // A split node is only an ancestor now: its constraint and parent are all that is read.
    Node &split = nodes[static_cast<size_t>(id)];
    split.paths = {};
    split.conflicts = {};
  }
  logLine(LogLevel::Info, opt.name + ": " + res.status + " after " + std::to_string(res.stats.expanded) +
                              " expansions, " + std::to_string(res.stats.generated) + " nodes");
  return res;
}

} // namespace karc
