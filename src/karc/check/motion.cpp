#include "karc/check/motion.hpp"

#include "karc/geometry/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc {

MotionBody::MotionBody(const Model &model, Footprint f, std::vector<Vec> states, std::vector<double> times)
    : footprint(std::move(f)), motion{&model, &footprint, std::move(states), std::move(times)} {}

Eigen::Vector3d Motion::at(double t) const {
  if (!(t > times.front())) // also NaN
    return pos.front();
  if (t >= times.back())
    return pos.back();
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const size_t k = static_cast<size_t>(it - times.begin());
  const double t0 = times[k - 1], t1 = times[k];
  const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return pos[k - 1] + s * (pos[k] - pos[k - 1]);
}

Eigen::AlignedBox3d Motion::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto &p : pos)
    b.extend(p);
  return b;
}

Motion motionOf(const Model &model, const Trajectory &traj, double radius, double t0) {
  Motion m;
  m.radius = radius;
  m.pos.reserve(traj.states.size());
  m.times.reserve(traj.states.size());
  double t = t0;
  for (size_t k = 0; k < traj.states.size(); ++k) {
    m.pos.push_back(model.position(traj.states[k]));
    m.times.push_back(t);
    if (k < traj.durations.size())
      t += traj.durations[k];
  }
  return m;
}

Motion motionOf(const Model &model, const Footprint &footprint, const std::vector<Vec> &states,
                const std::vector<double> &times, double radius) {
  if (footprint.isDiscOfRadius())
    return motionOf(model, std::vector<FootprintPart>{}, states, times, radius);
  Motion m = motionOf(model, footprint.cover().parts, states, times, radius);
  m.body = std::make_shared<const MotionBody>(model, footprint, states, times);
  return m;
}

Motion motionOf(const Model &model, const std::vector<FootprintPart> &cover, const std::vector<Vec> &states,
                const std::vector<double> &times, double radius) {
  Motion m;
  m.radius = radius;
  m.times = times;
  for (const Vec &x : states)
    m.pos.push_back(model.position(x));
  for (const FootprintPart &d : cover) {
    Motion c;
    c.times = times;
    double sag = 0.0;
    for (size_t k = 0; k < states.size(); ++k) {
      const double a = d.angle >= 0 ? states[k][d.angle] : 0.0;
      c.pos.push_back(partPose(d, m.pos[k], a).centre);
      if (k > 0 && d.angle >= 0) {
        // Arc of the turning centre against its chord.
        const double turn = wrapAngle(a - states[k - 1][d.angle]);
        sag = std::max(sag, turnSagitta(d.offset.norm(), turn));
      }
    }
    c.radius = d.radius + sag;
    m.cover.push_back(std::move(c));
  }
  return m;
}

Motion motionOf(const Model &model, const Footprint &footprint, const Trajectory &traj, double radius, double t0) {
  std::vector<double> times;
  double t = t0;
  for (size_t k = 0; k < traj.states.size(); ++k) {
    times.push_back(t);
    if (k < traj.durations.size())
      t += traj.durations[k];
  }
  return motionOf(model, footprint, traj.states, times, radius);
}

Motion motionOf(const RobotSpec &r, const Trajectory &traj, double t0) {
  return motionOf(*r.model, r.footprint, traj, r.radius, t0);
}

std::vector<Motion> discMotions(const Motion &m) { return m.cover.empty() ? std::vector<Motion>{m} : m.cover; }

std::vector<PlacedDisc> placedDiscs(const Model &model, const Footprint &footprint, double radius, const Vec &x) {
  const Eigen::Vector3d p = model.position(x);
  if (footprint.isDiscOfRadius())
    return {{p, radius}};
  std::vector<PlacedDisc> out;
  for (const FootprintPart &d : footprint.cover().parts)
    out.push_back({partPose(d, p, d.angle >= 0 ? x[d.angle] : 0.0).centre, d.radius});
  return out;
}

std::vector<Motion> keepOutDiscs(const std::vector<Motion> &keepOuts, double t0, const RestDiscs &rest, double margin,
                                 double ownSpeed, double dt) {
  std::vector<Motion> out;
  for (const Motion &k : keepOuts)
    for (Motion &d : discMotions(k)) {
      if (!rest.disc && !k.cover.empty()) {
        double top = 0.0;
        for (size_t i = 1; i < d.pos.size(); ++i)
          if (d.times[i] > d.times[i - 1])
            top = std::max(top, (d.pos[i] - d.pos[i - 1]).norm() / (d.times[i] - d.times[i - 1]));
        const double pad = 0.5 * (ownSpeed + top) * dt;
        const auto fit = [&](const PlacedDisc &own, const Eigen::Vector3d &at) {
          const double dist = (at - own.centre).norm(), base = own.radius + d.radius + margin;
          if (base * base + pad * pad > dist * dist)
            d.radius = std::max(0.0, std::sqrt(std::max(0.0, dist * dist - pad * pad)) - own.radius - margin);
        };
        for (const PlacedDisc &own : rest.start)
          fit(own, d.at(t0));
        for (const PlacedDisc &own : rest.goal)
          fit(own, d.pos.back());
      }
      out.push_back(std::move(d));
    }
  return out;
}

namespace {

/// Motion::at(t) for non-decreasing t: `k` (no greater than the upper bound of t in
/// m.times) moves forward instead of a binary search per call; same arithmetic, same result.
Eigen::Vector3d atFrom(const Motion &m, size_t &k, double t) {
  if (!(t > m.times.front())) // also NaN
    return m.pos.front();
  if (t >= m.times.back())
    return m.pos.back();
  while (m.times[k] <= t)
    ++k;
  const double t0 = m.times[k - 1], t1 = m.times[k];
  const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return m.pos[k - 1] + s * (m.pos[k] - m.pos[k - 1]);
}

/// The time span two motions are compared over: [lo, hi] within [from, to], or the single
/// instant lo == hi when neither moves inside [from, to].
struct Window {
  double lo, hi;
};
Window windowOf(const Motion &a, const Motion &b, double from, double to) {
  const double lo = std::max(from, std::min(a.start(), b.start()));
  const double hi = std::min(to, std::max(a.end(), b.end()));
  if (hi >= lo)
    return {lo, hi};
  const double t = lo < from ? from : (to < lo ? to : lo); // lo clamped to [from, to]
  return {t, t};
}

/// Walk the merged knots of a and b over the window; visit(t0, t1, d0, d1) gets the
/// relative position b - a at both ends of each interval. Stops when visit returns true.
template <class Visit> void forEachInterval(const Motion &a, const Motion &b, Window w, Visit visit) {
  size_t i = static_cast<size_t>(std::upper_bound(a.times.begin(), a.times.end(), w.lo) - a.times.begin());
  size_t j = static_cast<size_t>(std::upper_bound(b.times.begin(), b.times.end(), w.lo) - b.times.begin());
  size_t ha = i, hb = j;
  double t = w.lo;
  Eigen::Vector3d d = atFrom(b, hb, t) - atFrom(a, ha, t);
  if (w.lo == w.hi) {
    visit(t, t, d, d);
    return;
  }
  while (t < w.hi) {
    double next = w.hi;
    if (i < a.times.size())
      next = std::min(next, a.times[i]);
    if (j < b.times.size())
      next = std::min(next, b.times[j]);
    if (next <= t) { // repeated knot times (zero-length steps)
      if (i < a.times.size() && a.times[i] <= t)
        ++i;
      if (j < b.times.size() && b.times[j] <= t)
        ++j;
      continue;
    }
    const Eigen::Vector3d dn = atFrom(b, hb, next) - atFrom(a, ha, next);
    if (visit(t, next, d, dn))
      return;
    t = next;
    d = dn;
  }
}

/// Bounds of where m is during the window: its ends and the knots in between.
Eigen::AlignedBox3d windowBounds(const Motion &m, Window w) {
  Eigen::AlignedBox3d box(m.at(w.lo));
  box.extend(m.at(w.hi));
  const auto first = std::upper_bound(m.times.begin(), m.times.end(), w.lo);
  const auto last = std::lower_bound(first, m.times.end(), w.hi);
  for (auto it = first; it < last; ++it)
    box.extend(m.pos[static_cast<size_t>(it - m.times.begin())]);
  return box;
}

std::vector<const Motion *> discsOf(const Motion &m) {
  std::vector<const Motion *> out;
  if (m.cover.empty())
    out.push_back(&m);
  for (const Motion &c : m.cover)
    out.push_back(&c);
  return out;
}

bool boundsApart(const Motion &a, const Motion &b, Window w, double limit) {
  return windowBounds(a, w).exteriorDistance(windowBounds(b, w)) > limit;
}

std::optional<Conflict> discConflict(const Motion &a, const Motion &b, double from, double to, double slack) {
  const double limit = a.radius + b.radius - slack;
  const Window w = windowOf(a, b, from, to);
  if (boundsApart(a, b, w, limit))
    return std::nullopt;
  std::optional<Conflict> out;
  forEachInterval(a, b, w, [&](double t0, double t1, const Eigen::Vector3d &d0, const Eigen::Vector3d &d1) {
    const Approach ap = closestApproach(d0, d1, limit);
    if (ap.firstBelow < 0)
      return false;
    Conflict c;
    c.time = t0 + ap.firstBelow * (t1 - t0);
    c.distance = ap.minDistance;
    c.pa = a.at(c.time);
    c.pb = b.at(c.time);
    out = c;
    return true;
  });
  return out;
}

} // namespace

std::optional<Conflict> firstConflict(const Motion &a, const Motion &b, double from, double to, double slack) {
  std::optional<Conflict> out = discConflict(a, b, from, to, slack);
  if (!out || (a.cover.empty() && b.cover.empty()))
    return out;
  // The covering discs meet: the earliest meeting of a disc of each.
  out.reset();
  for (const Motion *da : discsOf(a))
    for (const Motion *db : discsOf(b))
      if (auto c = discConflict(*da, *db, from, out ? out->time : to, slack); c && (!out || c->time < out->time))
        out = c;
  return out;
}

std::optional<Conflict> firstConflict(const std::vector<Motion> &motions, double from, double to) {
  std::optional<Conflict> best;
  for (size_t i = 0; i < motions.size(); ++i)
    for (size_t j = i + 1; j < motions.size(); ++j) {
      const double until = best ? std::min(to, best->time) : to;
      if (auto c = firstConflict(motions[i], motions[j], from, until); c && (!best || c->time < best->time)) {
        c->a = static_cast<int>(i);
        c->b = static_cast<int>(j);
        best = c;
      }
    }
  return best;
}

double minClearance(const Motion &a, const Motion &b, double from, double to) {
  double best = std::numeric_limits<double>::infinity();
  forEachInterval(a, b, windowOf(a, b, from, to),
                  [&](double, double, const Eigen::Vector3d &d0, const Eigen::Vector3d &d1) {
                    best = std::min(best, closestApproach(d0, d1, 0.0).minDistance);
                    return false;
                  });
  return best - a.radius - b.radius;
}

double lastTimeNear(const Motion &m, const Eigen::Vector3d &p, double clearance) {
  if ((m.pos.back() - p).norm() < clearance)
    return std::numeric_limits<double>::infinity();
  for (size_t k = m.pos.size(); k-- > 1;) {
    // Reverse the interval so that closestApproach's "first below" is the last instant.
    const Approach a = closestApproach(m.pos[k] - p, m.pos[k - 1] - p, clearance);
    if (a.firstBelow >= 0)
      return m.times[k] - a.firstBelow * (m.times[k] - m.times[k - 1]);
  }
  return -std::numeric_limits<double>::infinity();
}

std::vector<KeepOut> spanKeepOuts(const Motion &m) {
  std::vector<KeepOut> out;
  for (const Motion &d : discMotions(m))
    for (size_t k = 0; k + 1 < d.pos.size(); ++k) {
      KeepOut o;
      o.center = 0.5 * (d.pos[k] + d.pos[k + 1]);
      o.radius = d.radius + 0.5 * (d.pos[k + 1] - d.pos[k]).norm();
      o.t0 = d.times[k];
      o.t1 = d.times[k + 1];
      out.push_back(o);
    }
  return out;
}

} // namespace karc
