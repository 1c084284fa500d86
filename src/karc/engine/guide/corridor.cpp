#include "karc/engine/guide/corridor.hpp"

#include "karc/engine/guide/car_corridor.hpp"
#include "karc/engine/guide/cell_clock.hpp"
#include "karc/engine/guide/search_keys.hpp"
#include "karc/engine/guide/static_corridor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>

namespace karc {
namespace {

using corridor::kBias;
using corridor::pack;
using corridor::StateKey;
using corridor::StateKeyHash;
using corridor::unpack;

/// The search's goal region is at most this many cells wide (a large goal tolerance
/// would otherwise make the goal cells, and their loop, as large as the tolerance).
constexpr int kMaxReachCells = 16;
constexpr int kMaxExpansions = 150'000;
/// Speeds the search uses are reached from rest within this time (s).
constexpr double kReachTime = 1.6;
/// Move directions in the plane (the axes and diagonals): the headings of timed turns.
constexpr int kHeadings = 8;
constexpr double kHeadingStep = 2 * M_PI / kHeadings;

/// A robot that arrived in a cell at step k, within the cell's safe interval iv.
struct Node {
  std::int64_t cell; ///< packed grid coordinates
  int k;             ///< arrival step
  int iv;            ///< index of the cell's safe interval
  int h;             ///< heading: a move direction (in kHeadings-ths of a turn), -1 the start's
  int parent;
  bool done; ///< waited in its goal cell until the cell stays clear for good
};

class Search {
public:
  explicit Search(const CorridorProblem &p)
      : p_(p), model_(*p.query.model), dim_(p.env->dim), r_(passRadius(p.query.footprint, p.query.radius)),
        start_(model_.position(p.query.start)), goal_(model_.position(p.query.goal)) {
    // Top speed, but no more than twice the cruise speed (the quadrotor's bound is far
    // above what its optimiser can follow), and no more than the robot reaches from rest
    // within kReachTime: grid moves change speed at once, and after every wait a slowly
    // accelerating robot (unicycle2: 0.25 m/s^2) lags behind the timed path, into the
    // keep-outs it was timed around (docs/engines.md).
    const double vcap =
        std::min({model_.maxSpeed(), 2.0 * model_.cruiseSpeed(), kReachTime * model_.maxAcceleration()});
    // Moves of up to two cells (Euclidean) per step: full speed along the axes.
    cell_ = 0.5 * vcap * p.dt;
    const int dz = dim_ == 3 ? 2 : 0;
    for (int x = -2; x <= 2; ++x)
      for (int y = -2; y <= 2; ++y)
        for (int z = -dz; z <= dz; ++z)
          if (x * x + y * y + z * z <= 4)
            moves_.emplace_back(x, y, z);
    // A unicycle moves along its heading: a move in another direction waits for the turn.
    turns_ = p.timeTurns && dim_ == 2 && model_.turnsOnTheSpot() && model_.maxTurnRate() > 0;
    if (turns_) {
      turnStep_ = model_.maxTurnRate() * p.dt;
      backs_ = model_.maxReverseSpeed() > 0;
      for (const Eigen::Vector3i &mv : moves_) {
        const int d = static_cast<int>(std::lround(std::atan2(mv.y(), mv.x()) / kHeadingStep) + kHeadings) % kHeadings;
        moveDirections_.push_back(mv.isZero() ? -1 : d);
      }
    }
    // Thin the reference path to points about a cell apart for the corridor test.
    path_.push_back(start_);
    for (const auto &q : p.path)
      if ((q - path_.back()).norm() >= cell_)
        path_.push_back(q);
    path_.push_back(goal_);
    Eigen::AlignedBox3d box;
    for (const auto &q : path_)
      box.extend(q);
    std::vector<ClockKeepOut> near = keepOutsNear(p.keepOuts, p.passing, box, p.width + r_ + p.margin);
    goalRegion_ = {goal_, std::min(std::max(2 * cell_, 0.5 * p.query.goalTolerance), kMaxReachCells * cell_),
                   p.restMargin};
    // Every cell the search may enter is within the corridor around the path's bounding
    // box; it must fit the packed grid coordinates.
    const double extent = (box.max() - start_).cwiseAbs().cwiseMax((box.min() - start_).cwiseAbs()).maxCoeff();
    fits_ = (extent + p.width + goalRegion_.reach) / cell_ + 4 < kBias;
    for (const ClockKeepOut &k : near)
      if (!k.spanOnly)
        standing_.push_back(k.motion);
    clock_ = CellClock(std::move(near), p.t0, p.dt, p.maxSteps, r_, p.margin, goalRegion_);
  }

  CorridorResult run() {
    CorridorResult res;
    // A keep-out resting too near every point of the goal region.
    for (const Motion *m : standing_) {
      const Motion &mo = *m;
      if ((mo.pos.back() - goal_).norm() < r_ + mo.radius + goalRegion_.restMargin - goalRegion_.reach) {
        res.status = CorridorStatus::GoalTaken;
        return res;
      }
    }
    // Moves cover at most two cells a step: a goal farther than maxSteps such moves away
    // is out of reach, whatever the corridor.
    if (!fits_ || (goal_ - start_).norm() - goalRegion_.reach > 2 * cell_ * p_.maxSteps) {
      res.status = CorridorStatus::BeyondHorizon;
      return res;
    }
    dist_ = corridor::staticDistances(*p_.env, {start_, cell_}, goalRegion_, path_, p_.width, r_ + p_.margin, moves_,
                                      p_.maxSteps, p_.deadline);
    if (!dist_.count(pack({0, 0, 0}))) {
      res.status = CorridorStatus::NoPath;
      res.detail = "no path clear of the obstacles in the corridor from the start";
      return res;
    }
    // No goal cell is free for good before this step: a bound for the heuristic.
    double firstFree = std::numeric_limits<double>::infinity();
    for (const auto &[key, d] : dist_)
      if (d == 0)
        firstFree = std::min(firstFree, clock_.freeAfter(key, at(unpack(key))));
    if (firstFree == std::numeric_limits<double>::infinity()) {
      res.status = CorridorStatus::GoalTaken;
      return res;
    }
    waitUntil_ = firstStepFrom(firstFree);
    if (waitUntil_ > p_.maxSteps) {
      // Every goal cell is crossed by a keep-out after the horizon: the search could only
      // exhaust its expansions finding that out (the 64-robot open cross: 150,000 in
      // 0.3 s, again and again, where a crossing robot passes the goal 130 s later).
      res.status = CorridorStatus::BeyondHorizon;
      return res;
    }
    clock_.box();
    // ((f, unclamped f, -g), node): where waiting for the goal to clear makes f the same for
    // every node, the nearest to the goal first, else the search wanders depth-first and
    // reaches each cell again and again at earlier steps.
    using Entry = std::pair<std::array<int, 3>, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    // Earliest arrival pushed per (cell, safe interval): a later one in the same interval
    // can do nothing the earlier cannot (it may wait).
    std::unordered_map<StateKey, int, StateKeyHash> best;
    const auto push = [&](std::int64_t cell, int k, int iv, int h, int parent, bool done) {
      if (!done) {
        auto [it, fresh] = best.emplace(StateKey{cell, stateIndex(iv, h)}, k);
        if (!fresh && it->second <= k)
          return;
        it->second = k;
      }
      nodes_.push_back({cell, k, iv, h, parent, done});
      const int f = k + dist_.at(cell);
      open.push({{std::max(f, waitUntil_), f, -k}, static_cast<int>(nodes_.size()) - 1});
    };
    {
      // The start need not be clear (a keep-out may start touching it): then it leaves at once.
      const std::int64_t s0 = pack({0, 0, 0});
      const auto &ivs = clock_.intervals(s0, start_);
      push(s0, 0, !ivs.empty() && ivs.front().lo == 0 ? 0 : -1, -1, -1, false);
    }
    while (!open.empty()) {
      const int ni = open.top().second;
      open.pop();
      const Node n = nodes_[static_cast<size_t>(ni)];
      if (n.done) {
        res.success = true;
        res.status = CorridorStatus::Solved;
        res.states = states(ni);
        return res;
      }
      if (n.iv >= 0 && best.at(StateKey{n.cell, stateIndex(n.iv, n.h)}) < n.k)
        continue; // superseded by an earlier arrival
      const Eigen::Vector3i c = unpack(n.cell);
      const Eigen::Vector3d pos = at(c);
      const int hi = n.iv >= 0 ? clock_.intervals(n.cell, pos)[static_cast<size_t>(n.iv)].hi : 0;
      if (goalRegion_.contains(pos)) {
        // Done once the cell stays clear for good and the robot has turned to the goal's
        // heading; wait for that here if the cell allows.
        const double free = clock_.freeAfter(n.cell, pos);
        const int ready = n.k + (n.iv >= 0 ? turnSteps(yawOf(n.h), model_.heading(p_.query.goal)) : 0);
        const int kf = std::max(ready, firstStepFrom(free));
        if (ready == n.k && p_.t0 + n.k * p_.dt >= free) {
          push(n.cell, n.k, n.iv, n.h, ni, true);
          continue;
        }
        if (n.iv >= 0 && kf <= hi)
          push(n.cell, kf, n.iv, n.h, ni, true);
      }
      if (++res.expansions > kMaxExpansions || ((res.expansions & 1023) == 0 && p_.deadline.expired())) {
        res.status = CorridorStatus::Deadline;
        return res;
      }
      for (size_t m = 0; m < moves_.size(); ++m) {
        const Eigen::Vector3i &mv = moves_[m];
        if (mv.isZero())
          continue; // waiting is within the safe interval
        const Eigen::Vector3i d = c + mv;
        const std::int64_t key = pack(d);
        if (!dist_.count(key))
          continue;
        const Eigen::Vector3d q = at(d);
        const Eigen::Vector3d mid = 0.5 * (pos + q);
        const auto &ivs = clock_.intervals(key, q);
        for (size_t j = 0; j < ivs.size(); ++j) {
          const StepInterval &J = ivs[j];
          if (J.hi < n.k + 1)
            continue;
          if (J.lo > hi + 1)
            break;
          // Leave, turned, at the first step after which the robot is in J and clear half
          // way (a robot whose start is not clear leaves at once).
          const int last = std::min({hi, J.hi - 1, p_.maxSteps - 1});
          const int h = turns_ ? heading(n.h, moveDirections_[m]) : -1;
          const int turn = n.iv >= 0 && h >= 0 ? turnSteps(yawOf(n.h), yawOf(h)) : 0;
          for (int dep = std::max(n.k + turn, J.lo - 1); dep <= last; ++dep)
            if (clock_.clearAt(mid, 2 * dep + 1)) {
              push(key, dep + 1, static_cast<int>(j), h, ni, false);
              break;
            }
        }
      }
    }
    res.status = CorridorStatus::NoPath;
    res.detail = exhausted();
    return res;
  }

  const GoalRegion &goalRegion() const { return goalRegion_; }

private:
  Eigen::Vector3d at(const Eigen::Vector3i &c) const { return start_ + cell_ * c.cast<double>(); }

  /// Where an exhausted search got: the reached cell nearest the goal and when, and until
  /// when the start stayed clear of the keep-outs.
  std::string exhausted() {
    double nearest = std::numeric_limits<double>::infinity();
    int k = 0;
    for (const Node &n : nodes_)
      if (const double d = (at(unpack(n.cell)) - goal_).norm(); d < nearest) {
        nearest = d;
        k = n.k;
      }
    const auto &ivs = clock_.intervals(pack({0, 0, 0}), start_);
    const auto time = [&](int step) { return std::to_string(p_.t0 + step * p_.dt); };
    std::string out = "came within " + std::to_string(nearest) + " m of the goal, at t = " + time(k) + " s; ";
    if (ivs.empty() || ivs.front().lo > 0)
      return out + "the start is not clear at t = " + time(0) + " s";
    return out + "the start is clear until t = " + time(ivs.front().hi) + " s";
  }

  /// The first step at or after time t, at least 0; checked before the cast (a float to
  /// int cast out of range is undefined). An infinite t gives 0, what the unchecked cast gave
  /// on x86 and the measured answers rest on: a goal cell never free for good (+inf) is then
  /// taken at once, and the optimiser and checker judge the plan.
  int firstStepFrom(double t) const {
    const double k = std::ceil((t - p_.t0) / p_.dt - 1e-9);
    return std::isfinite(k) ? static_cast<int>(std::clamp(k, 0.0, 1e9)) : 0;
  }
  /// Heading h as an angle: a move direction, or the start's heading for -1.
  double yawOf(int h) const { return h < 0 ? model_.heading(p_.query.start) : h * kHeadingStep; }
  /// Steps to turn on the spot from heading a to heading b (none where the model need not).
  int turnSteps(double a, double b) const {
    return turns_ ? static_cast<int>(std::ceil(std::abs(std::remainder(b - a, 2 * M_PI)) / turnStep_ - 1e-9)) : 0;
  }
  /// The heading a robot with heading h makes a move in direction d with: d, or (driving
  /// backwards) its opposite when that is the shorter turn.
  int heading(int h, int d) const {
    const int back = (d + kHeadings / 2) % kHeadings;
    return backs_ && turnSteps(yawOf(h), yawOf(back)) < turnSteps(yawOf(h), yawOf(d)) ? back : d;
  }
  /// The search state's index within a cell: its safe interval and its heading.
  int stateIndex(int iv, int h) const { return turns_ ? iv * (kHeadings + 1) + h + 1 : iv; }

  /// The node chain as model states: positions smoothed by a moving average (the grid
  /// zig-zags), heading along the motion, velocities by central differences.
  std::vector<Vec> states(int last) const {
    std::vector<int> chain;
    for (int i = last; i >= 0; i = nodes_[static_cast<size_t>(i)].parent)
      chain.push_back(i);
    std::reverse(chain.begin(), chain.end());
    // One position a step: a node's cell from its arrival until its successor leaves.
    std::vector<Eigen::Vector3d> raw{at(unpack(nodes_[static_cast<size_t>(chain.front())].cell))};
    for (size_t c = 1; c < chain.size(); ++c) {
      const Node &prev = nodes_[static_cast<size_t>(chain[c - 1])], &n = nodes_[static_cast<size_t>(chain[c])];
      for (int k = prev.k + 1; k < n.k; ++k)
        raw.push_back(at(unpack(prev.cell)));
      if (n.k > prev.k)
        raw.push_back(at(unpack(n.cell)));
    }
    const size_t n = raw.size();
    std::vector<Eigen::Vector3d> pos = raw;
    for (size_t k = 1; k + 1 < n; ++k) {
      const size_t w = std::min<size_t>({2, k, n - 1 - k}); // symmetric: no drift at the ends
      const size_t lo = k - w, hi = k + w;
      Eigen::Vector3d s = Eigen::Vector3d::Zero();
      for (size_t j = lo; j <= hi; ++j)
        s += raw[j];
      pos[k] = s / static_cast<double>(hi - lo + 1);
    }
    std::vector<double> yaw(n, model_.heading(p_.query.start));
    if (turns_)
      turnedYaws(chain, yaw);
    else
      for (size_t k = 1; k < n; ++k) {
        const Eigen::Vector3d d = pos[std::min(n - 1, k + 1)] - pos[k - 1];
        yaw[k] = d.head(2).norm() > 0.25 * cell_ ? std::atan2(d.y(), d.x()) : yaw[k - 1];
      }
    std::vector<Vec> out;
    out.push_back(p_.query.start);
    for (size_t k = 1; k + 1 < n; ++k) {
      const Eigen::Vector3d v = (pos[k + 1] - pos[k - 1]) / (2 * p_.dt);
      const double w = std::remainder(yaw[k + 1] - yaw[k - 1], 2 * M_PI) / (2 * p_.dt);
      const double wmax = model_.maxTurnRate();
      out.push_back(model_.movingState(pos[k], yaw[k], v, wmax > 0 ? std::clamp(w, -wmax, wmax) : 0.0));
    }
    Vec end = p_.query.goal;
    end.head(dim_) = raw.back().head(dim_);
    out.push_back(end);
    return out;
  }

  /// Headings along the node chain, one per step: each node's heading from its arrival on,
  /// turned on the spot (at the turn rate) during the steps before the next move, and to the
  /// goal's heading before the end.
  void turnedYaws(const std::vector<int> &chain, std::vector<double> &yaw) const {
    const auto turnTo = [&](int from, int to, double target) {
      const double a = yaw[static_cast<size_t>(from)];
      const double b = a + std::remainder(target - a, 2 * M_PI);
      const int steps = std::max(1, turnSteps(a, b));
      for (int k = std::max(from, to - steps); k <= to; ++k)
        yaw[static_cast<size_t>(k)] = a + (b - a) * std::min(1.0, static_cast<double>(k - (to - steps)) / steps);
    };
    for (size_t c = 1; c < chain.size(); ++c) {
      const Node &prev = nodes_[static_cast<size_t>(chain[c - 1])], &n = nodes_[static_cast<size_t>(chain[c])];
      for (int k = prev.k + 1; k <= n.k && k < static_cast<int>(yaw.size()); ++k)
        yaw[static_cast<size_t>(k)] = yaw[static_cast<size_t>(prev.k)];
      if (n.done)
        turnTo(prev.k, std::min(n.k, static_cast<int>(yaw.size()) - 1), model_.heading(p_.query.goal));
      else if (n.k > prev.k) {
        turnTo(prev.k, n.k - 1, yawOf(n.h));
        yaw[static_cast<size_t>(n.k)] = yaw[static_cast<size_t>(n.k - 1)];
      }
    }
    for (double &y : yaw)
      y = std::remainder(y, 2 * M_PI);
  }

  const CorridorProblem &p_;
  const Model &model_;
  const int dim_;
  const double r_;
  const Eigen::Vector3d start_, goal_;
  double cell_ = 0.05;
  std::vector<Eigen::Vector3i> moves_;
  GoalRegion goalRegion_;
  bool fits_ = true;    ///< the corridor fits the packed grid
  bool turns_ = false;  ///< moves wait for the robot to turn to their direction
  bool backs_ = false;  ///< the robot may drive backwards (Model::maxReverseSpeed)
  double turnStep_ = 0; ///< angle turned per step
  /// Per move: its direction in eighths of a turn (-1: waiting).
  std::vector<int> moveDirections_;
  std::unordered_map<std::int64_t, int> dist_;
  int waitUntil_ = 0;
  std::vector<Eigen::Vector3d> path_;
  std::vector<const Motion *> standing_; ///< the near keep-outs that stay for good
  std::vector<Node> nodes_;
  CellClock clock_; ///< when the keep-outs leave a cell free
};

} // namespace

const char *statusName(CorridorStatus s) {
  switch (s) {
  case CorridorStatus::Solved:
    return "solved";
  case CorridorStatus::NoPath:
    return "no path";
  case CorridorStatus::BeyondHorizon:
    return "no path: the goal is beyond the search horizon";
  case CorridorStatus::GoalTaken:
    return "goal occupied for ever";
  case CorridorStatus::Deadline:
    return "deadline";
  }
  return "?";
}

std::vector<Vec> refineSteps(const Model &model, const std::vector<Vec> &states, int substeps) {
  std::vector<Vec> out{states.front()};
  for (size_t k = 1; k < states.size(); ++k) {
    const Vec d = model.difference(states[k], states[k - 1]);
    for (int s = 1; s <= substeps; ++s)
      out.push_back(states[k - 1] + d * (static_cast<double>(s) / substeps));
  }
  return out;
}

CorridorResult planCorridor(const CorridorProblem &p) {
  Search grid(p);
  // A car cannot follow the grid's turns on the spot: the timing of a curve it can drive
  // first, the grid's path where that finds none.
  if (p.env->dim == 2 && p.query.model->minTurningRadius() > 0)
    if (CorridorResult r = planCarCorridor(p, grid.goalRegion()); r.success)
      return r;
  return grid.run();
}

CorridorProblem corridorAlong(const Environment &env, const RobotQuery &q, const std::vector<Vec> &states, double t0,
                              const std::vector<Motion> &keepOuts) {
  CorridorProblem cp;
  cp.env = &env;
  cp.query = q;
  for (const Vec &x : states)
    cp.path.push_back(q.model->position(x));
  cp.t0 = t0;
  cp.dt = kCorridorSubsteps * kMaxStepDuration;
  for (const Motion &k : keepOuts)
    for (Motion &d : discMotions(k))
      cp.keepOuts.push_back(std::move(d));
  return cp;
}

std::optional<std::vector<Vec>> timedStates(const CorridorProblem &p, CorridorStatus &why, std::string *what) {
  const CorridorResult r = planCorridor(p);
  why = r.status;
  if (what != nullptr)
    *what = std::string(statusName(r.status)) + (r.detail.empty() ? "" : " (" + r.detail + ")");
  if (!r.success)
    return std::nullopt;
  return refineSteps(*p.query.model, r.states, kCorridorSubsteps);
}

} // namespace karc
