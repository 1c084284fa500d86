#include "karc/engine/sipp/sipp.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <stdexcept>

namespace karc {

namespace {

using sipp::blockedDepartures;
using sipp::earliestFree;
using sipp::grow;
using sipp::Grown;
using sipp::ownDiscs;
using sipp::OwnDiscs;
using sipp::safeAt;

constexpr double kInf = std::numeric_limits<double>::infinity();

int stepsFor(double total) { return std::max(1, static_cast<int>(std::ceil(total / kMaxStepDuration - 1e-9))); }

struct Node {
  int v, interval;
  double g;      ///< arrival time
  double depart; ///< departure time from the parent
  int parent;
  int chain, length; ///< the edges from the parent: chains[chain, chain + length)
};

struct Open {
  double f, g;
  int node;
  bool operator<(const Open &o) const { // std::priority_queue pops the largest
    if (f != o.f)
      return f > o.f;
    if (g != o.g)
      return g < o.g;
    return node > o.node;
  }
};

} // namespace

std::vector<double> timeToGoal(const Roadmap &rm, const RobotQuery &q) {
  const int nv = static_cast<int>(rm.numVertices());
  std::vector<std::vector<int>> in(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v)
    for (int e : rm.outEdges(v))
      in[static_cast<size_t>(rm.edge(e).to)].push_back(e);
  std::vector<double> t(static_cast<size_t>(nv), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int v = 0; v < nv; ++v)
    if (rm.model().distance(rm.vertex(v), q.goal) <= q.goalTolerance) {
      t[static_cast<size_t>(v)] = 0.0;
      open.push({0.0, v});
    }
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > t[static_cast<size_t>(v)])
      continue;
    for (int e : in[static_cast<size_t>(v)]) {
      const RoadmapEdge &edge = rm.edge(e);
      if (const double c = d + edge.duration; c < t[static_cast<size_t>(edge.from)]) {
        t[static_cast<size_t>(edge.from)] = c;
        open.push({c, edge.from});
      }
    }
  }
  return t;
}

SippResult planSipp(const SippProblem &problem) {
  const Stopwatch clock;
  SippResult res;
  const Roadmap &rm = *problem.roadmap;
  const Model &model = rm.model();
  const RobotQuery &q = problem.query;
  const OwnDiscs own = ownDiscs(model, q.footprint, q.radius);
  const std::vector<Grown> keepOuts = grow(problem.keepOuts, own);
  const int nv = static_cast<int>(rm.numVertices());
  auto finish = [&](std::string status) {
    res.status = std::move(status);
    res.seconds = clock.seconds();
    return res;
  };

  int start = -1;
  for (int v = 0; v < nv && start < 0; ++v)
    if (model.distance(rm.vertex(v), q.start) <= 1e-9)
      start = v;
  if (start < 0)
    return finish("start not on the roadmap");

  // Per-vertex safe intervals, per-edge blocked departures: computed on first use.
  std::vector<std::optional<std::vector<TimeInterval>>> intervals(static_cast<size_t>(nv));
  std::vector<std::vector<double>> best(static_cast<size_t>(nv));
  auto intervalsOf = [&](int v) -> const std::vector<TimeInterval> & {
    auto &iv = intervals[static_cast<size_t>(v)];
    if (!iv) {
      iv = safeAt(own.at(rm.vertex(v)), keepOuts);
      best[static_cast<size_t>(v)].assign(iv->size(), kInf);
    }
    return *iv;
  };
  std::vector<std::optional<std::vector<TimeInterval>>> blocked(rm.numEdges());
  auto blockedOf = [&](int e) -> const std::vector<TimeInterval> & {
    auto &b = blocked[static_cast<size_t>(e)];
    if (!b)
      b = blockedDepartures(own, rm.edge(e), keepOuts);
    return *b;
  };

  const Eigen::Vector3d goalPos = model.position(q.goal);
  const double vmax = model.maxSpeed();
  const std::vector<double> *toGoal = problem.timeToGoal;
  if (toGoal && toGoal->size() != rm.numVertices())
    throw std::invalid_argument("planSipp: timeToGoal needs one entry per roadmap vertex");
  auto heuristic = [&](int v) {
    const double line = std::max(0.0, (model.position(rm.vertex(v)) - goalPos).norm() - q.goalTolerance) / vmax;
    return toGoal ? std::max(line, (*toGoal)[static_cast<size_t>(v)]) : line;
  };
  auto leadsToGoal = [&](int v) { return !toGoal || (*toGoal)[static_cast<size_t>(v)] < kInf; };
  // Per vertex, computed on first use (a query of a large tree visits few of its vertices):
  // whether it is a goal vertex, and whether the robot can hold still there.
  std::vector<char> goalFlag(static_cast<size_t>(nv)), waitFlag(static_cast<size_t>(nv));
  auto isGoal = [&](int v) {
    char &f = goalFlag[static_cast<size_t>(v)];
    if (!f)
      f = model.distance(rm.vertex(v), q.goal) <= q.goalTolerance ? 2 : 1;
    return f == 2;
  };
  // Vertices where the robot can hold still are SIPP's decision points. Through the others
  // it drives on without waiting, so an expansion follows chains of edges through them (up
  // to problem.maxChain edges, none of them twice) as if each chain were one edge: its blocked
  // departures are the union of its edges' shifted by their offsets in the chain.
  auto canWait = [&](int v) {
    char &f = waitFlag[static_cast<size_t>(v)];
    if (!f)
      f = model.holdControl(rm.vertex(v)).has_value() ? 2 : 1;
    return f == 2;
  };

  std::vector<Node> nodes;
  std::vector<int> chains; // node i's edges: chains[nodes[i].chain, + nodes[i].length)
  std::priority_queue<Open> open;
  {
    const auto &iv = intervalsOf(start);
    const auto it = std::find_if(iv.begin(), iv.end(),
                                 [&](const TimeInterval &s) { return s.lo <= problem.t0 && problem.t0 <= s.hi; });
    if (it == iv.end())
      return finish("start blocked");
    if (!leadsToGoal(start))
      return finish("no path");
    const int si = static_cast<int>(it - iv.begin());
    best[static_cast<size_t>(start)][static_cast<size_t>(si)] = problem.t0;
    nodes.push_back({start, si, problem.t0, problem.t0, -1, 0, 0});
    open.push({problem.t0 + heuristic(start), problem.t0, 0});
  }

  std::vector<int> path;                 // the chain being followed
  std::vector<TimeInterval> pathBlocked; // its blocked departures, unsorted
  std::vector<char> onPath(static_cast<size_t>(nv));
  // Successors at vertex y reached by `path`, departing from node `from` no later than windowHi.
  auto emit = [&](int from, double windowHi, int y, double offset) {
    const double g = nodes[static_cast<size_t>(from)].g; // nodes grows below
    std::vector<TimeInterval> sorted;
    const std::vector<TimeInterval> *blockedSet = &blockedOf(path.front());
    if (path.size() > 1) {
      sorted = pathBlocked;
      std::sort(sorted.begin(), sorted.end(), [](const TimeInterval &a, const TimeInterval &b) { return a.lo < b.lo; });
      blockedSet = &sorted;
    }
    const auto &targets = intervalsOf(y);
    for (size_t j = 0; j < targets.size(); ++j) {
      const TimeInterval &J = targets[j];
      if (J.hi < g + offset)
        continue;
      const double lo = std::max(g, J.lo - offset), hi = std::min(windowHi, J.hi - offset);
      if (lo > hi) {
        if (J.lo - offset > windowHi)
          break; // later intervals start later still
        continue;
      }
      const double t = earliestFree(*blockedSet, lo);
      if (t > hi)
        continue;
      const double arrive = t + offset;
      double &b = best[static_cast<size_t>(y)][j];
      if (!(arrive < b)) // also false once expanded (NaN)
        continue;
      b = arrive;
      nodes.push_back(
          {y, static_cast<int>(j), arrive, t, from, static_cast<int>(chains.size()), static_cast<int>(path.size())});
      chains.insert(chains.end(), path.begin(), path.end());
      open.push({arrive + heuristic(y), arrive, static_cast<int>(nodes.size()) - 1});
    }
  };
  // One expansion of a robot that cannot wait follows every chain from its vertex (on a
  // tree, possibly the whole tree), so the deadline is also checked along the chains.
  long chained = 0;
  bool late = false;
  auto extend = [&](auto &self, int from, double windowHi, int x, double offset) -> void {
    for (int e : rm.outEdges(x)) {
      if ((++chained & 1023) == 0 && problem.deadline.expired())
        late = true;
      if (late)
        return;
      const RoadmapEdge &edge = rm.edge(e);
      const int y = edge.to;
      if ((!canWait(y) && onPath[static_cast<size_t>(y)]) || !leadsToGoal(y))
        continue;
      const size_t mark = pathBlocked.size();
      // Only departures from `from` within [g, windowHi] are asked about: an interval
      // that ends by g or starts at windowHi or later changes no answer of earliestFree
      // that emit accepts, and a chain through many edges among many keep-outs (K-CBS's
      // queries clear of the other robots) would otherwise carry and sort all of them.
      const double g = nodes[static_cast<size_t>(from)].g;
      for (const auto &b : blockedOf(e))
        if (b.hi - offset > g && b.lo - offset < windowHi)
          pathBlocked.push_back({b.lo - offset, b.hi - offset});
      path.push_back(e);
      const double reach = offset + edge.duration;
      if (canWait(y) || isGoal(y))
        emit(from, windowHi, y, reach);
      if (!canWait(y) && path.size() < problem.maxChain) {
        onPath[static_cast<size_t>(y)] = 1;
        self(self, from, windowHi, y, reach);
        onPath[static_cast<size_t>(y)] = 0;
      }
      path.pop_back();
      pathBlocked.resize(mark);
    }
  };

  int goalNode = -1;
  while (!open.empty()) {
    if ((res.expansions & 63) == 0 && problem.deadline.expired())
      return finish("deadline");
    const Open top = open.top();
    open.pop();
    const Node n = nodes[static_cast<size_t>(top.node)];
    double &bestHere = best[static_cast<size_t>(n.v)][static_cast<size_t>(n.interval)];
    if (n.g > bestHere || std::isnan(bestHere))
      continue; // superseded, or already expanded
    bestHere = std::numeric_limits<double>::quiet_NaN();
    ++res.expansions;
    const TimeInterval here = (*intervals[static_cast<size_t>(n.v)])[static_cast<size_t>(n.interval)];
    if (isGoal(n.v) && here.hi == kInf) {
      goalNode = top.node;
      break;
    }
    const bool wait = canWait(n.v);
    onPath[static_cast<size_t>(n.v)] = !wait;
    extend(extend, top.node, wait ? here.hi : n.g, n.v, 0.0);
    onPath[static_cast<size_t>(n.v)] = 0;
    if (late)
      return finish("deadline");
  }
  if (goalNode < 0)
    return finish("no path");

  // The trajectory: hold still until each departure, then the edges' own states, with the
  // knot between edges being the roadmap vertex itself.
  std::vector<int> chain;
  for (int i = goalNode; nodes[static_cast<size_t>(i)].parent >= 0; i = nodes[static_cast<size_t>(i)].parent)
    chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  Trajectory &traj = res.traj;
  traj.states.push_back(rm.vertex(start));
  double t = problem.t0;
  for (int i : chain) {
    const Node &n = nodes[static_cast<size_t>(i)];
    const double wait = n.depart - t;
    if (wait > 1e-9) { // shorter gaps are rounding between the search's and the trajectory's sums
      const Vec u = *model.holdControl(traj.states.back());
      const int steps = stepsFor(wait);
      for (int k = 0; k < steps; ++k) {
        traj.push(model, u, wait / steps);
        t += wait / steps;
      }
    }
    for (int c = n.chain; c < n.chain + n.length; ++c) {
      const RoadmapEdge &edge = rm.edge(chains[static_cast<size_t>(c)]);
      for (size_t k = 0; k < edge.motion.actions.size(); ++k) {
        traj.actions.push_back(edge.motion.actions[k]);
        traj.durations.push_back(edge.motion.durations[k]);
        traj.states.push_back(edge.motion.states[k + 1]);
        t += edge.motion.durations[k];
      }
      traj.states.back() = rm.vertex(edge.to);
    }
  }
  res.goalVertex = nodes[static_cast<size_t>(goalNode)].v;
  res.arrival = t;

  if (const auto v = checkTrajectory(*problem.env, q, traj, 0, problem.t0); !v.empty())
    return finish("verification failed: " + describe(v.front()));
  if (const int k = keepOutViolated(model, q.footprint, q.radius, traj, problem.t0, problem.keepOuts); k >= 0)
    return finish("verification failed: keep-out " + std::to_string(k));
  res.success = true;
  return finish("solved");
}

} // namespace karc
