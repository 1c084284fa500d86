#include "karc/planner/karc/give_way.hpp"

#include "karc/core/keep_out.hpp"
#include "karc/engine/guide/corridor.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/planner/karc/stats.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <queue>

namespace karc {

namespace {

/// Goal tolerance of a parking trajectory: it must stop where the spot was checked clear.
constexpr double kParkTolerance = 0.1;
/// Clearance beyond the radii between a parking spot and a passer's guide or another spot:
/// the passer leaves its guide by the corridor's margin, the parked robot stops within
/// kParkTolerance, and the optimiser keeps its own margin.
constexpr double kParkGap = 2 * kCorridorMargin + kParkTolerance + kKeepOutMargin;

/// The passers pass the parked yielders with this much more clearance: a yielder goes on
/// from where it parked by the corridor search, whose margin is wider than the optimiser's
/// and whose grid is coarser (on pocket 2, 0.1 m left the first version, which planned the
/// yielder again from its start, no way into the pocket in time; 0.2 m did).
constexpr double kParkedSlack = 4 * kCorridorMargin;

/// `m` with its discs grown by d.
Motion grown(Motion m, double d) {
  m.radius += d;
  for (Motion &c : m.cover)
    c.radius += d;
  return m;
}

/// The planar grid of a parking search: cell centres over the workspace.
struct Grid {
  Eigen::Vector3d origin;
  int nx = 0, ny = 0;
  double h = 0.1;

  Grid(const Environment &env, double cell) : origin(env.min), h(cell) {
    nx = std::max(1, static_cast<int>(std::floor((env.max.x() - env.min.x()) / h)));
    ny = std::max(1, static_cast<int>(std::floor((env.max.y() - env.min.y()) / h)));
  }
  int size() const { return nx * ny; }
  Eigen::Vector3d centre(int c) const {
    return {origin.x() + (c % nx + 0.5) * h, origin.y() + (c / nx + 0.5) * h, origin.z()};
  }
  int cellOf(const Eigen::Vector3d &p) const {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() - origin.x()) / h)), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y() - origin.y()) / h)), 0, ny - 1);
    return iy * nx + ix;
  }
};

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Grid distances from `from` over the cells `open` allows (8 neighbours; a diagonal move
/// needs both cells beside it open), with each cell's parent towards `from`.
void distances(const Grid &g, const std::vector<char> &open, int from, std::vector<double> &dist,
               std::vector<int> &parent) {
  dist.assign(static_cast<size_t>(g.size()), kInf);
  parent.assign(static_cast<size_t>(g.size()), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[static_cast<size_t>(from)] = 0.0;
  heap.push({0.0, from});
  const auto isOpen = [&](int x, int y) { return x >= 0 && y >= 0 && x < g.nx && y < g.ny && open[y * g.nx + x]; };
  while (!heap.empty()) {
    const auto [d, c] = heap.top();
    heap.pop();
    if (d > dist[static_cast<size_t>(c)])
      continue;
    const int x = c % g.nx, y = c / g.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !isOpen(x + dx, y + dy))
          continue;
        if (dx != 0 && dy != 0 && (!isOpen(x + dx, y) || !isOpen(x, y + dy)))
          continue;
        const int n = (y + dy) * g.nx + x + dx;
        const double nd = d + g.h * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < dist[static_cast<size_t>(n)]) {
          dist[static_cast<size_t>(n)] = nd;
          parent[static_cast<size_t>(n)] = c;
          heap.push({nd, n});
        }
      }
  }
}

/// Cell centres from `c` along the parents to the search's origin.
std::vector<Eigen::Vector3d> walk(const Grid &g, const std::vector<int> &parent, int c) {
  std::vector<Eigen::Vector3d> out;
  for (; c >= 0; c = parent[static_cast<size_t>(c)])
    out.push_back(g.centre(c));
  return out;
}

double polylineDistance(const Eigen::Vector3d &p, const std::vector<Eigen::Vector3d> &line) {
  if (line.size() == 1)
    return (p - line.front()).norm();
  double d = kInf;
  for (size_t i = 1; i < line.size(); ++i)
    d = std::min(d, pointSegmentDistance(p, line[i - 1], line[i]));
  return d;
}

/// Warm-start states along a polyline, spaced at the robot's cruise speed per optimiser
/// step, heading along it; the first is `start` itself.
std::vector<Vec> statesAlong(const RobotQuery &q, const std::vector<Eigen::Vector3d> &line) {
  const Model &m = *q.model;
  const double ds = m.cruiseSpeed() * kMaxStepDuration;
  std::vector<Vec> out{q.start};
  double yaw = m.heading(q.start);
  double carry = 0.0; // arc length since the last state
  for (size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector3d d = line[i] - line[i - 1];
    const double len = d.norm();
    if (len < 1e-12)
      continue;
    yaw = std::atan2(d.y(), d.x());
    double s = ds - carry; // arc length along this piece
    while (s <= len) {
      out.push_back(m.restState(line[i - 1] + d * (s / len), yaw));
      s += ds;
    }
    carry = len - (s - ds);
  }
  out.push_back(m.restState(line.back(), yaw));
  return out;
}

Motion standingMotion(const RobotQuery &q, double t0) {
  return motionOf(*q.model, q.footprint, std::vector<Vec>{q.start}, std::vector<double>{t0}, q.radius);
}

Motion motionOfMember(const RobotQuery &q, const Trajectory &t, double t0) {
  return motionOf(*q.model, q.footprint, t, q.radius, t0);
}

std::vector<Eigen::Vector3d> positions(const RobotQuery &q, const std::vector<Vec> &states) {
  std::vector<Eigen::Vector3d> out;
  for (const Vec &x : states)
    out.push_back(q.model->position(x));
  return out;
}

double reach(const RobotQuery &q) { return passRadius(q.footprint, q.radius); }

} // namespace

std::optional<Parking> findParking(const ParkingQuery &q) {
  const Environment &env = *q.env;
  if (env.dim != 2)
    return std::nullopt;
  const Grid g(env, q.cell);
  const double r = q.robot.radius;
  const Eigen::Vector3d start = q.robot.model->position(q.robot.start);
  const Eigen::Vector3d goal = q.robot.model->position(q.robot.goal);
  std::vector<char> free(static_cast<size_t>(g.size()), 0), open(free.size(), 0);
  for (int c = 0; c < g.size(); ++c) {
    const Eigen::Vector3d p = g.centre(c);
    const bool inside =
        p.x() - r >= env.min.x() && p.x() + r <= env.max.x() && p.y() - r >= env.min.y() && p.y() + r <= env.max.y();
    free[static_cast<size_t>(c)] = inside && env.collidingObstacle(p, r) < 0;
    bool clear = free[static_cast<size_t>(c)];
    for (size_t s = 0; clear && s < q.standing.size(); ++s)
      clear = (p - q.standing[s]).norm() >= q.standingRadius[s];
    open[static_cast<size_t>(c)] = clear;
  }
  const int sc = g.cellOf(start), gc = g.cellOf(goal);
  // The robot stands at its start and may stop anywhere in its goal region: their cells
  // count as open even where the grid's centre is a little too close to a wall.
  open[static_cast<size_t>(sc)] = 1;
  free[static_cast<size_t>(sc)] = free[static_cast<size_t>(gc)] = 1;
  std::vector<double> fromStart, fromGoal;
  std::vector<int> towardsStart, towardsGoal;
  distances(g, open, sc, fromStart, towardsStart);
  distances(g, free, gc, fromGoal, towardsGoal);
  // A keep's bounding box: a cell farther than its clearance from the box is clear of it
  // without a look at its segments (the keep-outs' whole motions have hundreds of knots).
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const ParkingQuery::Keep &k : q.keep) {
    Eigen::AlignedBox3d b;
    for (const Eigen::Vector3d &p : k.points)
      b.extend(p);
    boxes.push_back(b);
  }
  const auto clearOfAll = [&](const Eigen::Vector3d &p) {
    for (size_t k = 0; k < q.keep.size(); ++k)
      if (boxes[k].exteriorDistance(p) < q.keep[k].clearance &&
          polylineDistance(p, q.keep[k].points) < q.keep[k].clearance)
        return false;
    return true;
  };
  int best = -1;
  int tested = 0;
  for (int c = 0; c < g.size(); ++c) {
    const auto i = static_cast<size_t>(c);
    if (!open[i] || fromStart[i] == kInf || fromGoal[i] == kInf)
      continue;
    // The order first: only a cell that would replace the best so far needs the clearances.
    const auto b = static_cast<size_t>(best);
    if (best >= 0 &&
        !(fromStart[i] + fromGoal[i] < fromStart[b] + fromGoal[b] - 1e-9 ||
          (fromStart[i] + fromGoal[i] <= fromStart[b] + fromGoal[b] + 1e-9 && fromStart[i] < fromStart[b] - 1e-9)))
      continue;
    if (tested++ % 256 == 0 && q.deadline.expired())
      return std::nullopt;
    if (clearOfAll(g.centre(c)))
      best = c;
  }
  if (best < 0)
    return std::nullopt;
  Parking out;
  out.spot = g.centre(best);
  out.toSpot = walk(g, towardsStart, best);
  std::reverse(out.toSpot.begin(), out.toSpot.end());
  out.toSpot.front() = start;
  out.fromSpot = walk(g, towardsGoal, best);
  out.fromSpot.back() = goal;
  return out;
}

std::vector<std::vector<size_t>> opposedSides(const Subproblem &sp) {
  const size_t k = sp.robots.size();
  // Guide points about kSideStep apart with their direction of travel.
  constexpr double kSideStep = 0.1;
  std::vector<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> pts(k);
  for (size_t a = 0; a < k; ++a) {
    const auto line = positions(sp.robots[a], sp.guides[a]);
    Eigen::Vector3d last = line.front();
    for (size_t i = 1; i < line.size(); ++i)
      if (const Eigen::Vector3d d = line[i] - last; d.norm() >= kSideStep) {
        pts[a].emplace_back(last + 0.5 * d, d.normalized());
        last = line[i];
      }
  }
  std::vector<std::vector<size_t>> opposed(k);
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k; ++b) {
      const double near = reach(sp.robots[a]) + reach(sp.robots[b]);
      const bool meet = std::any_of(pts[a].begin(), pts[a].end(), [&](const auto &pa) {
        return std::any_of(pts[b].begin(), pts[b].end(), [&](const auto &pb) {
          return (pa.first - pb.first).norm() < near && pa.second.dot(pb.second) < -0.5;
        });
      });
      if (meet) {
        opposed[a].push_back(b);
        opposed[b].push_back(a);
      }
    }
  // Two-colour the graph of opposed pairs, component by component from the lowest index.
  std::vector<int> side(k, -1);
  for (size_t s = 0; s < k; ++s) {
    if (side[s] >= 0 || opposed[s].empty())
      continue;
    side[s] = 0;
    std::vector<size_t> todo{s};
    while (!todo.empty()) {
      const size_t a = todo.back();
      todo.pop_back();
      for (size_t b : opposed[a]) {
        if (side[b] < 0) {
          side[b] = 1 - side[a];
          todo.push_back(b);
        } else if (side[b] == side[a]) {
          return {}; // not two-sided
        }
      }
    }
  }
  std::vector<std::vector<size_t>> out(2);
  for (size_t a = 0; a < k; ++a)
    if (side[a] >= 0)
      out[static_cast<size_t>(side[a])].push_back(a);
  if (out[0].empty())
    return {};
  return out;
}

std::vector<std::vector<size_t>> yielderSets(const Subproblem &sp, size_t maxAll) {
  const size_t k = sp.robots.size();
  std::vector<std::vector<size_t>> out = opposedSides(sp);
  if (k > maxAll)
    return out;
  for (size_t s = 1; s < k; ++s) {
    std::vector<char> pick(k, 0);
    std::fill(pick.begin(), pick.begin() + static_cast<std::ptrdiff_t>(s), 1);
    do {
      std::vector<size_t> set;
      for (size_t a = 0; a < k; ++a)
        if (pick[a])
          set.push_back(a);
      if (std::find(out.begin(), out.end(), set) == out.end())
        out.push_back(std::move(set));
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  return out;
}

std::optional<std::vector<Trajectory>> giveWay(const Subproblem &sp, const std::vector<size_t> &yielders,
                                               const Deadline &deadline, int &optimizations, std::string *why,
                                               double cell) {
  const size_t k = sp.robots.size();
  std::vector<char> yields(k, 0);
  for (size_t y : yielders)
    yields[y] = 1;
  std::vector<size_t> passers;
  for (size_t a = 0; a < k; ++a)
    if (!yields[a])
      passers.push_back(a);
  if (yielders.empty() || passers.empty())
    return std::nullopt;
  std::string status; // the last failed planning's
  // One robot among keep-outs, as the prioritised level plans it (timed corridor, optimiser).
  const auto plan = [&](const RobotQuery &q, std::vector<Vec> warm, const std::vector<Motion> &keepOuts, bool restAtEnd,
                        double t0) -> std::optional<Trajectory> {
    PrioritizedResult r = optimizeOne(*sp.env, q, std::move(warm), keepOuts, t0, sp.effortWeight, restAtEnd, deadline);
    optimizations += r.optimizations;
    if (!r.success) {
      status = r.status;
      return std::nullopt;
    }
    return std::move(r.trajs.front());
  };

  // 1. The yielders drive to their parking spots while the passers stand at their starts.
  std::vector<Parking> parking(k);
  std::vector<Trajectory> parkedAt(k);
  std::vector<Motion> parked(k);
  std::vector<Motion> keepOuts = sp.keepOuts;
  for (size_t p : passers)
    keepOuts.push_back(standingMotion(sp.robots[p], sp.t0));
  for (size_t i = 0; i < yielders.size(); ++i) {
    const size_t y = yielders[i];
    const RobotQuery &qy = sp.robots[y];
    ParkingQuery pq;
    pq.env = sp.env;
    pq.robot = qy;
    pq.cell = cell;
    pq.deadline = deadline;
    for (size_t p : passers) {
      const RobotQuery &qp = sp.robots[p];
      pq.keep.push_back({positions(qp, sp.guides[p]), reach(qy) + reach(qp) + kParkGap});
      pq.standing.push_back(qp.model->position(qp.start));
      pq.standingRadius.push_back(reach(qy) + reach(qp) + kCorridorMargin);
    }
    for (size_t j = 0; j < i; ++j)
      pq.keep.push_back({{parking[yielders[j]].spot}, reach(qy) + reach(sp.robots[yielders[j]]) + kParkGap});
    // Off the robots outside the group too where the workspace allows it.
    ParkingQuery offAll = pq;
    for (const Motion &m : sp.keepOuts)
      offAll.keep.push_back({m.pos, m.radius + reach(qy) + kParkGap});
    std::optional<Parking> spot = findParking(offAll);
    if (!spot)
      spot = findParking(pq);
    if (!spot) {
      if (why)
        *why = "no parking spot for robot " + std::to_string(y);
      return std::nullopt;
    }
    RobotQuery toSpot = qy;
    std::vector<Vec> warm = statesAlong(qy, spot->toSpot);
    toSpot.goal = qy.model->restState(spot->spot, qy.model->heading(warm.back()));
    toSpot.goalTolerance = kParkTolerance;
    auto t = plan(toSpot, std::move(warm), keepOuts, true, sp.t0);
    if (!t) {
      if (why)
        *why = "robot " + std::to_string(y) + " cannot reach its parking spot (" + status + ")";
      return std::nullopt;
    }
    parking[y] = std::move(*spot);
    parked[y] = motionOfMember(qy, *t, sp.t0);
    parkedAt[y] = std::move(*t);
    keepOuts.push_back(grown(parked[y], kParkedSlack));
  }

  // 2. The passers among the parked yielders: index order, then reversed.
  std::vector<Trajectory> out(k);
  std::vector<Motion> base = sp.keepOuts;
  for (size_t y : yielders)
    base.push_back(grown(parked[y], kParkedSlack));
  std::vector<std::vector<size_t>> orders{passers};
  if (passers.size() > 1)
    orders.emplace_back(passers.rbegin(), passers.rend());
  bool passed = false;
  for (const auto &order : orders) {
    keepOuts = base;
    passed = true;
    for (size_t p : order) {
      std::vector<Vec> warm = sp.guides[p];
      warm.front() = sp.robots[p].start;
      auto t = plan(sp.robots[p], std::move(warm), keepOuts, sp.restAtEnd, sp.t0);
      if (!t) {
        passed = false;
        break;
      }
      keepOuts.push_back(motionOfMember(sp.robots[p], *t, sp.t0));
      out[p] = std::move(*t);
    }
    if (passed || deadline.expired())
      break;
  }
  if (!passed) {
    if (why)
      *why = "the passers find no way past the parked robots (" + status + ")";
    return std::nullopt;
  }

  // 3. Each yielder on from where it parked (its parking trajectory is kept: everybody was
  // planned around it) to its goal, among the passers, the yielders already on their way
  // and those still parked: it waits at its spot until the way is clear.
  keepOuts = sp.keepOuts;
  for (size_t p : passers)
    keepOuts.push_back(motionOfMember(sp.robots[p], out[p], sp.t0));
  for (size_t i = 0; i < yielders.size(); ++i) {
    const size_t y = yielders[i];
    std::vector<Motion> around = keepOuts;
    for (size_t j = i + 1; j < yielders.size(); ++j)
      around.push_back(parked[yielders[j]]);
    RobotQuery on = sp.robots[y];
    on.start = parkedAt[y].states.back();
    std::vector<Eigen::Vector3d> way = parking[y].fromSpot;
    way.front() = on.model->position(on.start);
    auto t = plan(on, statesAlong(on, way), around, sp.restAtEnd, sp.t0 + parkedAt[y].duration());
    if (!t) {
      if (why)
        *why = "robot " + std::to_string(y) + " finds no way on from its parking spot (" + status + ")";
      return std::nullopt;
    }
    out[y] = std::move(parkedAt[y]);
    out[y].append(*t);
    keepOuts.push_back(motionOfMember(sp.robots[y], out[y], sp.t0));
  }
  return out;
}

namespace {

std::string memberList(const std::vector<size_t> &set) {
  std::string out;
  for (size_t a : set) { // piece by piece: GCC 12's -Wrestrict misreads " " + std::to_string (its bug 105329)
    out += ' ';
    out += std::to_string(a);
  }
  return out;
}

class GiveWayLevel final : public SubproblemSolver {
public:
  explicit GiveWayLevel(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "give-way"; }

  LevelResult solve(const Subproblem &sp) override {
    LevelResult out;
    const size_t k = sp.robots.size();
    if (k < 2 || sp.env->dim != 2)
      return out;
    // A backstop like the prioritised level's: each attempt ends on its optimisations'
    // iteration limits and its corridor searches' expansion limits first.
    const Deadline levelDeadline = sp.deadline.sub(params_.prioritizedSeconds(k, sp.scale));
    const auto sets = yielderSets(sp, static_cast<size_t>(params_.maxGiveWayGroup));
    const auto batch = static_cast<size_t>(params_.orderBatch);
    for (size_t b = 0; b < sets.size() && !levelDeadline.expired(); b += batch) {
      const size_t nb = std::min(batch, sets.size() - b);
      std::vector<std::optional<std::vector<Trajectory>>> rs(nb);
      std::vector<int> work(nb, 0);
      std::vector<std::string> why(nb);
      parallelFirst(static_cast<int>(nb), sp.threads, [&](int o, const std::atomic<bool> *stop) {
        const auto i = static_cast<size_t>(o);
        rs[i] = giveWay(sp, sets[b + i], levelDeadline.stoppable(stop), work[i], &why[i]);
        return rs[i].has_value();
      });
      for (size_t i = 0; i < nb; ++i) {
        out.optimizations += work[i];
        if (!rs[i] && sp.log)
          sp.log("    give way failed, yielding" + memberList(sets[b + i]) + ": " + why[i]);
        if (rs[i]) {
          LevelResult s;
          s.outcome = LevelResult::Outcome::Solved;
          s.trajs = std::move(*rs[i]);
          s.optimizations = out.optimizations;
          return s;
        }
      }
    }
    out.budgetReached = budgetReached(levelDeadline, sp.deadline);
    return out;
  }

private:
  const KarcParams params_;
};

} // namespace

std::unique_ptr<SubproblemSolver> makeGiveWayLevel(const KarcParams &params) {
  return std::make_unique<GiveWayLevel>(params);
}

} // namespace karc
