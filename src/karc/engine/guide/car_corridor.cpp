#include "karc/engine/guide/car_corridor.hpp"

#include "karc/engine/guide/car_guide.hpp"
#include "karc/engine/guide/cell_clock.hpp"
#include "karc/engine/guide/search_keys.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

namespace karc {
namespace {

using corridor::StateKey;
using corridor::StateKeyHash;

/// Guide samples a step may advance by: two samples of dt / 2 are the guide's own speed.
constexpr int kMaxAdvance = 2;
constexpr int kMaxExpansions = 150'000;

struct Node {
  int i;  ///< sample of the curve
  int k;  ///< arrival step
  int iv; ///< index of the sample's safe interval (-1: the start, not clear)
  int parent;
  bool done;
};

} // namespace

CorridorResult planCarCorridor(const CorridorProblem &p, const GoalRegion &goal) {
  CorridorResult res;
  const Model &model = *p.query.model;
  GuideOptions go;
  go.dt = 0.5 * p.dt;
  go.deadline = p.deadline.sub(kCarCorridorCurveSeconds);
  const double r = passRadius(p.query.footprint, p.query.radius);
  // A keep-out that comes to rest for good is an obstacle to the curve (waiting on the
  // curve cannot get the car past it), unless it rests too near the start or the goal
  // for the curve to keep clear of it: there the timing decides.
  Environment world = *p.env;
  const Eigen::Vector3d from = model.position(p.query.start), to = model.position(p.query.goal);
  for (const Motion &k : p.keepOuts) {
    const double need = r + k.radius + p.margin;
    if ((k.pos.back() - from).norm() < need || (k.pos.back() - to).norm() < need + goal.reach)
      continue;
    Obstacle o;
    o.type = Obstacle::Type::Sphere;
    o.center = k.pos.back();
    o.radius = k.radius;
    world.obstacles.push_back(o);
  }
  const std::optional<GuidePath> curve = planCarGuide(world, p.query, go);
  if (!curve)
    return res;
  const std::vector<Vec> &xs = curve->states;
  const int n = static_cast<int>(xs.size());
  std::vector<Eigen::Vector3d> pos;
  for (const Vec &x : xs)
    pos.push_back(model.position(x));
  Eigen::AlignedBox3d box;
  for (const auto &q : pos)
    box.extend(q);
  CellClock clock(keepOutsNear(p.keepOuts, p.passing, box, r + p.margin), p.t0, p.dt, p.maxSteps, r, p.margin, goal);
  // Samples in the goal region, and the first step any of them is free for good.
  int firstGoal = n;
  double firstFree = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    if (goal.contains(pos[static_cast<size_t>(i)])) {
      firstGoal = std::min(firstGoal, i);
      firstFree = std::min(firstFree, clock.freeAfter(i, pos[static_cast<size_t>(i)]));
    }
  if (firstFree == std::numeric_limits<double>::infinity()) {
    res.status = firstGoal < n ? CorridorStatus::GoalTaken : CorridorStatus::NoPath;
    return res;
  }
  if ((firstGoal + kMaxAdvance - 1) / kMaxAdvance > p.maxSteps) {
    res.status = CorridorStatus::BeyondHorizon;
    return res;
  }
  // The first step at or after time t, at least 0 (+inf: beyond any step), clamped before
  // the cast (a float to int cast out of range is undefined).
  const auto firstStepFrom = [&](double t) {
    return static_cast<int>(std::clamp(std::ceil((t - p.t0) / p.dt - 1e-9), 0.0, 1e9));
  };
  const int waitUntil = firstStepFrom(firstFree);
  clock.box();
  const auto h = [&](int i) { return std::max(0, (firstGoal - i + kMaxAdvance - 1) / kMaxAdvance); };
  std::vector<Node> nodes;
  using Entry = std::pair<std::pair<int, int>, int>; // ((f, -g), node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  std::unordered_map<StateKey, int, StateKeyHash> best;
  const auto push = [&](int i, int k, int iv, int parent, bool done) {
    if (!done) {
      auto [it, fresh] = best.emplace(StateKey{i, iv}, k);
      if (!fresh && it->second <= k)
        return;
      it->second = k;
    }
    nodes.push_back({i, k, iv, parent, done});
    open.push({{std::max(k + h(i), waitUntil), -k}, static_cast<int>(nodes.size()) - 1});
  };
  {
    const auto &ivs = clock.intervals(0, pos.front());
    push(0, 0, !ivs.empty() && ivs.front().lo == 0 ? 0 : -1, -1, false);
  }
  while (!open.empty()) {
    const int ni = open.top().second;
    open.pop();
    const Node nd = nodes[static_cast<size_t>(ni)];
    if (nd.done) {
      std::vector<int> chain;
      for (int c = ni; c >= 0; c = nodes[static_cast<size_t>(c)].parent)
        chain.push_back(c);
      std::reverse(chain.begin(), chain.end());
      // One state a step: a node's sample from its arrival until its successor's.
      res.states.push_back(p.query.start);
      for (size_t c = 1; c < chain.size(); ++c) {
        const Node &a = nodes[static_cast<size_t>(chain[c - 1])], &b = nodes[static_cast<size_t>(chain[c])];
        for (int k = a.k + 1; k < b.k; ++k)
          res.states.push_back(xs[static_cast<size_t>(a.i)]);
        if (b.k > a.k)
          res.states.push_back(xs[static_cast<size_t>(b.i)]);
      }
      if (res.states.size() < 2)
        res.states.push_back(xs[static_cast<size_t>(nd.i)]);
      res.success = true;
      res.status = CorridorStatus::Solved;
      return res;
    }
    if (nd.iv >= 0 && best.at(StateKey{nd.i, nd.iv}) < nd.k)
      continue;
    const Eigen::Vector3d &q = pos[static_cast<size_t>(nd.i)];
    const int hi = nd.iv >= 0 ? clock.intervals(nd.i, q)[static_cast<size_t>(nd.iv)].hi : 0;
    if (goal.contains(q)) {
      const double free = clock.freeAfter(nd.i, q);
      const int kf = std::max(nd.k, firstStepFrom(free));
      if (kf == nd.k || (nd.iv >= 0 && kf <= hi))
        push(nd.i, kf, nd.iv, ni, true);
    }
    if (++res.expansions > kMaxExpansions || ((res.expansions & 1023) == 0 && p.deadline.expired())) {
      res.status = CorridorStatus::Deadline;
      return res;
    }
    for (int a = 1; a <= kMaxAdvance && nd.i + a < n; ++a) {
      const int j = nd.i + a;
      const Eigen::Vector3d &qj = pos[static_cast<size_t>(j)];
      const Eigen::Vector3d mid = a % 2 == 0 ? pos[static_cast<size_t>(nd.i + a / 2)] : 0.5 * (q + qj);
      const auto &ivs = clock.intervals(j, qj);
      for (size_t v = 0; v < ivs.size(); ++v) {
        const StepInterval &J = ivs[v];
        if (J.hi < nd.k + 1)
          continue;
        if (J.lo > hi + 1)
          break;
        const int last = std::min({hi, J.hi - 1, p.maxSteps - 1});
        for (int dep = std::max(nd.k, J.lo - 1); dep <= last; ++dep)
          if (clock.clearAt(mid, 2 * dep + 1)) {
            push(j, dep + 1, static_cast<int>(v), ni, false);
            break;
          }
      }
    }
  }
  res.status = CorridorStatus::NoPath;
  return res;
}

} // namespace karc
