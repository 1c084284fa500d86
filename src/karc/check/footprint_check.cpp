#include "karc/check/footprint_check.hpp"

#include <algorithm>
#include <cmath>

namespace karc {

namespace {

/// One part's motion over a uniform interval: pose at parameter s and a bound on the speed
/// (per unit s) of any of its points.
struct PartSweep {
  const FootprintPart *part;
  Eigen::Vector3d p0, dp;
  double a0, da;
  PartPose at(double s) const { return partPose(*part, p0 + s * dp, a0 + s * da); }
  double speed() const { return dp.norm() + part->reach() * std::abs(da); }
};

PartSweep sweep(const FootprintPart &part, const Model &m, const Vec &x0, const Vec &x1) {
  PartSweep w{&part, m.position(x0), m.position(x1) - m.position(x0), 0.0, 0.0};
  if (part.angle >= 0) {
    w.a0 = x0[part.angle];
    w.da = wrapAngle(x1[part.angle] - x0[part.angle]);
  }
  return w;
}

/// The state of a body at time t: knot interpolation (positions and angles as in sweep).
Vec stateAt(const BodyMotion &b, double t) {
  if (t <= b.times.front())
    return b.states.front();
  if (t >= b.times.back())
    return b.states.back();
  const size_t k = static_cast<size_t>(std::upper_bound(b.times.begin(), b.times.end(), t) - b.times.begin());
  const double t0 = b.times[k - 1], t1 = b.times[k];
  const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  Vec x = b.states[k - 1] + s * (b.states[k] - b.states[k - 1]);
  for (int i : b.model->angleIndices())
    x[i] = b.states[k - 1][i] + s * wrapAngle(b.states[k][i] - b.states[k - 1][i]);
  return x;
}

} // namespace

int sweptObstacle(const Environment &env, const Footprint &f, const Model &m, const Vec &x0, const Vec &x1) {
  const Eigen::Vector3d p0 = m.position(x0), p1 = m.position(x1);
  const double cover = f.coveringRadius();
  for (size_t i = 0; i < env.obstacles.size(); ++i) {
    const Obstacle &o = env.obstacles[i];
    // The covering disc contains every part at any heading.
    if (o.segmentDistance(p0, p1) >= cover)
      continue;
    for (const auto &part : f.parts) {
      const PartSweep w = sweep(part, m, x0, x1);
      auto d = [&](double s) { return separation(part, w.at(s), o); };
      if (firstContact(d, 0.0, 1.0, w.speed(), kFootprintTolerance) >= 0.0)
        return static_cast<int>(i);
    }
  }
  return -1;
}

BodyMotion bodyMotionOf(const Model &model, const Footprint &f, const Trajectory &traj, double t0) {
  BodyMotion b{&model, &f, traj.states, {}};
  double t = t0;
  for (size_t k = 0; k < traj.states.size(); ++k) {
    b.times.push_back(t);
    if (k < traj.durations.size())
      t += traj.durations[k];
  }
  return b;
}

std::optional<Conflict> firstContact(const BodyMotion &a, const BodyMotion &b, double from, double to) {
  double lo = std::max(from, std::min(a.times.front(), b.times.front()));
  double hi = std::min(to, std::max(a.times.back(), b.times.back()));
  if (hi < lo)
    hi = lo = std::clamp(lo, from, to);
  // Merged knots: within each interval both bodies move uniformly.
  std::vector<double> knots{lo, hi};
  for (const BodyMotion *m : {&a, &b})
    for (double t : m->times)
      if (t > lo && t < hi)
        knots.push_back(t);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  const double cover = a.footprint->coveringRadius() + b.footprint->coveringRadius();
  for (size_t n = 0; n + 1 < std::max<size_t>(knots.size(), 2); ++n) {
    const double t0 = knots[n], t1 = knots[std::min(n + 1, knots.size() - 1)];
    const Vec xa0 = stateAt(a, t0), xa1 = stateAt(a, t1), xb0 = stateAt(b, t0), xb1 = stateAt(b, t1);
    const Eigen::Vector3d d0 = b.model->position(xb0) - a.model->position(xa0);
    const Eigen::Vector3d d1 = b.model->position(xb1) - a.model->position(xa1);
    if (closestApproach(d0, d1, cover).minDistance >= cover)
      continue;
    std::optional<Conflict> first;
    for (const auto &pa : a.footprint->parts)
      for (const auto &pb : b.footprint->parts) {
        const PartSweep wa = sweep(pa, *a.model, xa0, xa1), wb = sweep(pb, *b.model, xb0, xb1);
        auto d = [&](double s) { return separation(pa, wa.at(s), pb, wb.at(s)); };
        const double s = firstContact(d, 0.0, 1.0, wa.speed() + wb.speed(), kFootprintTolerance);
        if (s < 0.0 || (first && t0 + s * (t1 - t0) >= first->time))
          continue;
        first = Conflict{};
        first->time = t0 + s * (t1 - t0);
        first->distance = d(s);
        first->pa = wa.at(s).centre;
        first->pb = wb.at(s).centre;
      }
    if (first)
      return first;
  }
  return std::nullopt;
}

std::optional<Conflict> firstFootprintConflict(const Motion &a, const Motion &b, double from, double to) {
  std::optional<Conflict> c = firstConflict(a, b, from, to);
  if (!c || (a.cover.empty() && b.cover.empty()) || !a.body || !b.body)
    return c;
  return firstContact(a.body->motion, b.body->motion, std::max(from, c->time), to);
}

} // namespace karc
