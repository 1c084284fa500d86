#include "karc/engine/guide/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace karc {
namespace {

constexpr int kBias = 1 << 20; ///< packed grid coordinates lie in (-kBias, kBias)
/// The search's goal region is at most this many cells wide (a large goal tolerance
/// would otherwise make the goal cells, and their loop, as large as the tolerance).
constexpr int kMaxReachCells = 16;
constexpr int kMaxExpansions = 150'000;
/// Speeds the search uses are reached from rest within this time (s).
constexpr double kReachTime = 1.6;

struct Node {
  std::int64_t cell; ///< packed grid coordinates
  int k;             ///< step
  int parent;
};

std::int64_t pack(const Eigen::Vector3i &c) {
  return (static_cast<std::int64_t>(c.x() + kBias) << 42) | (static_cast<std::int64_t>(c.y() + kBias) << 21) |
         static_cast<std::int64_t>(c.z() + kBias);
}
Eigen::Vector3i unpack(std::int64_t v) {
  const std::int64_t mask = (1 << 21) - 1;
  return {static_cast<int>(((v >> 42) & mask) - kBias), static_cast<int>(((v >> 21) & mask) - kBias),
          static_cast<int>((v & mask) - kBias)};
}

double segmentPointDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

struct StateKey {
  std::int64_t cell;
  int k;
  bool operator==(const StateKey &o) const { return cell == o.cell && k == o.k; }
};
struct StateKeyHash {
  size_t operator()(const StateKey &s) const {
    // Unsigned: the mix wraps around instead of overflowing.
    return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(s.cell) * 1000003u + static_cast<std::uint64_t>(s.k));
  }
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
    // Thin the reference path to points about a cell apart for the corridor test.
    path_.push_back(start_);
    for (const auto &q : p.path)
      if ((q - path_.back()).norm() >= cell_)
        path_.push_back(q);
    path_.push_back(goal_);
    Eigen::AlignedBox3d box;
    for (const auto &q : path_)
      box.extend(q);
    for (size_t m = 0; m < p.keepOuts.size(); ++m) {
      const double grow = p.width + r_ + p.keepOuts[m].radius + p.margin;
      Eigen::AlignedBox3d b = p.keepOuts[m].bounds();
      b.min().array() -= grow;
      b.max().array() += grow;
      if (b.intersects(box))
        near_.push_back(m);
    }
    reach_ = std::min(std::max(2 * cell_, 0.5 * p.query.goalTolerance), kMaxReachCells * cell_);
    // Every cell the search may enter is within the corridor around the path's bounding
    // box; it must fit the packed grid coordinates.
    const double extent = (box.max() - start_).cwiseAbs().cwiseMax((box.min() - start_).cwiseAbs()).maxCoeff();
    fits_ = (extent + p.width + reach_) / cell_ + 4 < kBias;
  }

  CorridorResult run() {
    CorridorResult res;
    for (size_t m : near_) {
      const Motion &mo = p_.keepOuts[m];
      if ((mo.pos.back() - goal_).norm() < r_ + mo.radius + p_.margin - reach_) {
        res.status = CorridorStatus::GoalTaken;
        return res;
      }
    }
    // Moves cover at most two cells a step: a goal farther than maxSteps such moves away
    // is out of reach, whatever the corridor.
    if (!fits_ || (goal_ - start_).norm() - reach_ > 2 * cell_ * p_.maxSteps) {
      res.status = CorridorStatus::BeyondHorizon;
      return res;
    }
    using Entry = std::pair<std::pair<int, int>, int>; // ((f, -g), node)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    std::unordered_set<StateKey, StateKeyHash> seen;
    const auto push = [&](std::int64_t cell, int k, int parent) {
      if (!seen.insert({cell, k}).second)
        return;
      nodes_.push_back({cell, k, parent});
      open.push({{std::max(k + dist_.at(cell), waitUntil_), -k}, static_cast<int>(nodes_.size()) - 1});
    };
    staticDistances();
    if (!dist_.count(pack({0, 0, 0}))) {
      res.status = CorridorStatus::NoPath;
      return res;
    }
    // No goal cell is free for good before this step: a bound for the heuristic.
    double firstFree = std::numeric_limits<double>::infinity();
    for (const auto &[key, d] : dist_)
      if (d == 0)
        firstFree = std::min(firstFree, freeAfter(key, at(unpack(key))));
    if (firstFree == std::numeric_limits<double>::infinity()) {
      res.status = CorridorStatus::GoalTaken;
      return res;
    }
    waitUntil_ = std::max(0, static_cast<int>(std::ceil((firstFree - p_.t0) / p_.dt - 1e-9)));
    push(pack({0, 0, 0}), 0, -1);
    while (!open.empty()) {
      const int ni = open.top().second;
      open.pop();
      const Node n = nodes_[static_cast<size_t>(ni)];
      const Eigen::Vector3i c = unpack(n.cell);
      const Eigen::Vector3d pos = at(c);
      if ((pos - goal_).norm() <= reach_ + 1e-12 && p_.t0 + n.k * p_.dt >= freeAfter(n.cell, pos)) {
        res.success = true;
        res.status = CorridorStatus::Solved;
        res.states = states(ni);
        return res;
      }
      if (++res.expansions > kMaxExpansions || ((res.expansions & 1023) == 0 && p_.deadline.expired())) {
        res.status = CorridorStatus::Deadline;
        return res;
      }
      if (n.k + 1 > p_.maxSteps)
        continue;
      for (const Eigen::Vector3i &mv : moves_) {
        const Eigen::Vector3i d = c + mv;
        const std::int64_t key = pack(d);
        if (!dist_.count(key))
          continue;
        const Eigen::Vector3d q = at(d);
        // At the step's end and half way (keep-outs move between the steps too).
        if (clear(q, 2 * (n.k + 1)) && clear(0.5 * (pos + q), 2 * n.k + 1))
          push(key, n.k + 1, ni);
      }
    }
    res.status = CorridorStatus::NoPath;
    return res;
  }

private:
  Eigen::Vector3d at(const Eigen::Vector3i &c) const { return start_ + cell_ * c.cast<double>(); }

  /// Steps from every cell of the corridor to the goal region ignoring the keep-outs
  /// (breadth-first from the goal cells): an exact heuristic for the static part, and
  /// cells it does not reach are never entered.
  void staticDistances() {
    std::vector<Eigen::Vector3i> frontier;
    const int span = static_cast<int>(std::ceil(reach_ / cell_));
    const Eigen::Vector3i g = ((goal_ - start_) / cell_).array().round().cast<int>();
    const int sz = dim_ == 3 ? span : 0;
    for (int x = -span; x <= span; ++x)
      for (int y = -span; y <= span; ++y)
        for (int z = -sz; z <= sz; ++z) {
          const Eigen::Vector3i c = g + Eigen::Vector3i(x, y, z);
          const Eigen::Vector3d q = at(c);
          if ((q - goal_).norm() <= reach_ + 1e-12 && valid(c, q) && dist_.emplace(pack(c), 0).second)
            frontier.push_back(c);
        }
    // Cells farther than maxSteps from the goal region cannot be on any path within the horizon.
    for (int d = 1; !frontier.empty() && d <= p_.maxSteps && !p_.deadline.expired(); ++d) {
      std::vector<Eigen::Vector3i> next;
      for (const auto &c : frontier)
        for (const auto &mv : moves_) {
          const Eigen::Vector3i e = c + mv;
          if (valid(e, at(e)) && dist_.emplace(pack(e), d).second)
            next.push_back(e);
        }
      frontier = std::move(next);
    }
  }

  /// The instant after which a robot resting at q (cell `key`) stays clear of every
  /// keep-out for good (keep-outs stay at their last position).
  double freeAfter(std::int64_t key, const Eigen::Vector3d &q) {
    if (auto it = freeAfter_.find(key); it != freeAfter_.end())
      return it->second;
    double t = -std::numeric_limits<double>::infinity();
    for (size_t m : near_)
      t = std::max(t, lastTimeNear(p_.keepOuts[m], q, r_ + p_.keepOuts[m].radius + p_.margin));
    freeAfter_.emplace(key, t);
    return t;
  }

  bool valid(const Eigen::Vector3i &c, const Eigen::Vector3d &q) {
    const std::int64_t key = pack(c);
    if (auto it = valid_.find(key); it != valid_.end())
      return it->second;
    bool ok = p_.env->inside(q) && p_.env->collidingObstacle(q, r_ + p_.margin) < 0;
    if (ok) {
      double d = std::numeric_limits<double>::infinity();
      for (size_t i = 1; i < path_.size() && d > p_.width; ++i)
        d = std::min(d, segmentPointDistance(q, path_[i - 1], path_[i]));
      ok = d <= p_.width;
    }
    valid_.emplace(key, ok);
    return ok;
  }

  bool clear(const Eigen::Vector3d &q, int h) {
    const auto &ps = keepOutsAt(h);
    for (size_t a = 0; a < near_.size(); ++a) {
      const double need = r_ + p_.keepOuts[near_[a]].radius + p_.margin;
      if ((ps[a] - q).squaredNorm() < need * need)
        return false;
    }
    return true;
  }

  /// Keep-out positions at half step h (time t0 + h dt / 2).
  const std::vector<Eigen::Vector3d> &keepOutsAt(int h) {
    if (static_cast<size_t>(h) >= kpos_.size())
      kpos_.resize(static_cast<size_t>(h) + 1);
    auto &v = kpos_[static_cast<size_t>(h)];
    if (v.empty() && !near_.empty()) {
      const double t = p_.t0 + 0.5 * h * p_.dt;
      for (size_t m : near_)
        v.push_back(p_.keepOuts[m].at(t));
    }
    return v;
  }

  /// The node chain as model states: positions smoothed by a moving average (the grid
  /// zig-zags), heading along the motion, velocities by central differences.
  std::vector<Vec> states(int last) const {
    std::vector<Eigen::Vector3d> raw;
    for (int i = last; i >= 0; i = nodes_[static_cast<size_t>(i)].parent)
      raw.push_back(at(unpack(nodes_[static_cast<size_t>(i)].cell)));
    std::reverse(raw.begin(), raw.end());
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

  const CorridorProblem &p_;
  const Model &model_;
  const int dim_;
  const double r_;
  const Eigen::Vector3d start_, goal_;
  double cell_ = 0.05;
  std::vector<Eigen::Vector3i> moves_;
  double reach_ = 0.05; ///< the goal region of the search
  bool fits_ = true;    ///< the corridor fits the packed grid
  std::unordered_map<std::int64_t, double> freeAfter_;
  std::unordered_map<std::int64_t, int> dist_;
  int waitUntil_ = 0;
  std::vector<Eigen::Vector3d> path_;
  std::vector<size_t> near_;
  std::vector<Node> nodes_;
  std::unordered_map<std::int64_t, bool> valid_;
  std::vector<std::vector<Eigen::Vector3d>> kpos_;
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

CorridorResult planCorridor(const CorridorProblem &p) { return Search(p).run(); }

} // namespace karc
