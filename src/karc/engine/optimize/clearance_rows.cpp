// The optimiser's pruned clearance constraints (clearance_rows.hpp).
#include "karc/engine/optimize/clearance_rows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace karc::detail {

namespace {

/// Smallest distance from p to where m is during [ta, tb].
double distanceDuring(const Motion &m, const Eigen::Vector3d &p, double ta, double tb) {
  Eigen::Vector3d prev = m.at(ta);
  double best = (prev - p).norm();
  for (size_t i = 0; i < m.times.size(); ++i)
    if (m.times[i] > ta && m.times[i] < tb) {
      best = std::min(best, pointSegmentDistance(p, prev, m.pos[i]));
      prev = m.pos[i];
    }
  return std::min(best, pointSegmentDistance(p, prev, m.at(tb)));
}

enum Kind { KObstacle, KMoving, KPostEnd, KTimed };

double ownRadius(const RowContext &c, int disc) {
  return disc < 0 ? c.p.query.radius : c.discRadius[static_cast<size_t>(disc)];
}
double ownSpeed(const RowContext &c, int disc) { return disc < 0 ? c.vmax : c.discSpeed[static_cast<size_t>(disc)]; }
/// Centre of own disc `disc` at state x.
Eigen::Vector3d ownCentre(const RowContext &c, const Vec &x, int disc) {
  const Eigen::Vector3d p = c.model.position(x);
  if (disc < 0)
    return p;
  const FootprintPart &d = c.discs[static_cast<size_t>(disc)];
  return partPose(d, p, d.angle >= 0 ? x[d.angle] : 0.0).centre;
}

// Every clearance row asks the knots for sqrt(D^2 + (L/2)^2) where a straight relative motion
// of length L between two knots must stay D apart: a segment whose ends are that far from a
// point (or convex set) keeps D from it everywhere.

ClearanceRow movingRow(const RowContext &c, int k, int j, int disc) {
  // Relative motion between knots: L <= (v_i + v_j) dt (straight when the keep-out has no
  // knot inside the step; the exact check and strengthen() cover the other case).
  ClearanceRow r;
  r.knot = k;
  r.motion = j;
  r.disc = disc;
  r.base = ownRadius(c, disc) + c.motions[static_cast<size_t>(j)].radius + c.p.margin;
  r.rate = 0.5 * (ownSpeed(c, disc) + c.keepOutSpeed[static_cast<size_t>(j)]);
  return r;
}

ClearanceRow postEndRow(const RowContext &c, int j, int i, int disc) {
  // After x_T the robot stays put while keep-out j goes on along its segments.
  const Motion &mo = c.motions[static_cast<size_t>(j)];
  double seg = 0.0;
  if (i > 0)
    seg = std::max(seg, (mo.pos[static_cast<size_t>(i)] - mo.pos[static_cast<size_t>(i - 1)]).norm());
  if (static_cast<size_t>(i) + 1 < mo.pos.size())
    seg = std::max(seg, (mo.pos[static_cast<size_t>(i) + 1] - mo.pos[static_cast<size_t>(i)]).norm());
  ClearanceRow r;
  r.knot = c.T;
  r.point = mo.pos[static_cast<size_t>(i)];
  r.disc = disc;
  const double d = ownRadius(c, disc) + mo.radius + c.p.margin;
  r.base = std::sqrt(d * d + 0.25 * seg * seg);
  return r;
}

ClearanceRow timedRow(const RowContext &c, int k, int j, int disc) {
  // A fixed disc: the relative motion is the robot's own straight step, L <= v_i dt.
  const KeepOut &t = c.p.timedKeepOuts[static_cast<size_t>(j)];
  ClearanceRow r;
  r.knot = k;
  r.point = t.center;
  r.disc = disc;
  r.base = ownRadius(c, disc) + t.radius + c.p.margin;
  r.rate = 0.5 * ownSpeed(c, disc);
  return r;
}

} // namespace

std::vector<int> ownDiscs(const RowContext &c) {
  if (c.discs.empty())
    return {-1};
  std::vector<int> out(c.discs.size());
  std::iota(out.begin(), out.end(), 0);
  return out;
}

double maxMotionSpeed(const Motion &m) {
  double v = 0.0;
  for (size_t i = 1; i < m.pos.size(); ++i)
    if (m.times[i] > m.times[i - 1])
      v = std::max(v, (m.pos[i] - m.pos[i - 1]).norm() / (m.times[i] - m.times[i - 1]));
  return v;
}

std::vector<bool> duplicateObstacles(const std::vector<Obstacle> &obs) {
  using Key = std::tuple<int, double, double, double, double, double, double, double>;
  std::map<Key, size_t> first;
  std::vector<bool> dup(obs.size(), false);
  for (size_t o = 0; o < obs.size(); ++o) {
    const Obstacle &b = obs[o];
    const Key key{static_cast<int>(b.type),
                  b.center.x(),
                  b.center.y(),
                  b.center.z(),
                  b.half.x(),
                  b.half.y(),
                  b.half.z(),
                  b.radius};
    dup[o] = !first.emplace(key, o).second;
  }
  return dup;
}

int addRows(RowContext &c, NlpSetup &s, const std::vector<Vec> &xs, double dtLo, double dtHi, double slack,
            int dilation) {
  int added = 0;
  const auto &obs = c.p.env->obstacles;
  const double t0 = c.p.t0;
  auto addClearance = [&](std::tuple<int, int, int, int, int> key, const ClearanceRow &r) {
    if (c.present.try_emplace(key, s.clearanceRows.size()).second) {
      s.clearanceRows.push_back(r);
      ++added;
    }
  };
  // Disc -1: the footprint centre (a disc footprint); otherwise each disc of its cover.
  const int firstDisc = c.discs.empty() ? -1 : 0, endDisc = c.discs.empty() ? 0 : static_cast<int>(c.discs.size());
  for (size_t o = 0; o < obs.size(); ++o) {
    if (c.duplicate[o])
      continue;
    for (int disc = firstDisc; disc < endDisc; ++disc) {
      const double need = disc < 0 ? c.obstacleClearance : c.discClearance[static_cast<size_t>(disc)];
      std::vector<bool> near(static_cast<size_t>(c.T + 1), false);
      for (int k = 1; k <= c.T; ++k) {
        const Vec &x = xs[static_cast<size_t>(k)];
        Eigen::Vector3d q = c.model.position(x);
        if (disc >= 0) {
          const FootprintPart &part = c.discs[static_cast<size_t>(disc)];
          q = partPose(part, q, part.angle >= 0 ? x[part.angle] : 0.0).centre;
        }
        near[static_cast<size_t>(k)] = obs[o].signedDistance(q) < need + slack;
      }
      for (int k = 1; k <= c.T; ++k) {
        bool use = false;
        for (int d = -dilation; d <= dilation && !use; ++d)
          use = k + d >= 1 && k + d <= c.T && near[static_cast<size_t>(k + d)];
        if (use && c.present.try_emplace({KObstacle, k, static_cast<int>(o), 0, disc}, s.obstacleRows.size()).second) {
          s.obstacleRows.push_back({k, static_cast<int>(o), need, disc});
          ++added;
        }
      }
    }
  }
  const std::vector<int> own = ownDiscs(c);
  for (size_t j = 0; j < c.motions.size(); ++j) {
    const Motion &mo = c.motions[j];
    const int ji = static_cast<int>(j);
    for (int disc : own) {
      for (int k = 1; k <= c.T; ++k) {
        const ClearanceRow r = movingRow(c, k, ji, disc);
        const double d =
            distanceDuring(mo, ownCentre(c, xs[static_cast<size_t>(k)], disc), t0 + k * dtLo, t0 + k * dtHi);
        if (d < clearanceNeed(r, dtHi) + slack)
          addClearance({KMoving, k, ji, 0, disc}, r);
      }
      if (c.p.continued)
        continue; // the robot does not stay at x_T: another piece goes on from there
      const Eigen::Vector3d pT = ownCentre(c, xs.back(), disc);
      for (size_t i = 0; i < mo.pos.size(); ++i) {
        if (mo.times[i] < t0 + c.T * dtLo)
          continue;
        const ClearanceRow r = postEndRow(c, ji, static_cast<int>(i), disc);
        if ((pT - r.point).norm() < r.base + slack)
          addClearance({KPostEnd, c.T, ji, static_cast<int>(i), disc}, r);
      }
    }
  }
  for (size_t j = 0; j < c.p.timedKeepOuts.size(); ++j) {
    const KeepOut &t = c.p.timedKeepOuts[j];
    for (int disc : own)
      for (int k = 1; k <= c.T; ++k) {
        // Knot k's steps [t_k - dt, t_k + dt] can overlap [t.t0, t.t1]; after the end the robot stays.
        const double lo = t0 + k * dtLo - dtHi, hi = k == c.T ? 1e300 : t0 + k * dtHi + dtHi;
        if (hi < t.t0 || lo > t.t1)
          continue;
        const ClearanceRow r = timedRow(c, k, static_cast<int>(j), disc);
        if ((ownCentre(c, xs[static_cast<size_t>(k)], disc) - t.center).norm() < clearanceNeed(r, dtHi) + slack)
          addClearance({KTimed, k, static_cast<int>(j), 0, disc}, r);
      }
  }
  return added;
}

int strengthen(RowContext &c, NlpSetup &s, int keepOut, int disc, double time, double distance, double dt) {
  const int k = std::clamp(static_cast<int>(std::floor((time - c.p.t0) / dt)), 0, c.T - 1);
  const double deficit = ownRadius(c, disc) + c.motions[static_cast<size_t>(keepOut)].radius - distance + c.p.margin;
  int changed = 0;
  for (int knot : {k, k + 1}) {
    if (knot < 1)
      continue;
    auto [it, fresh] = c.present.try_emplace({KMoving, knot, keepOut, 0, disc}, s.clearanceRows.size());
    if (fresh)
      s.clearanceRows.push_back(movingRow(c, knot, keepOut, disc));
    s.clearanceRows[it->second].base += deficit;
    ++changed;
  }
  return changed;
}

} // namespace karc::detail
