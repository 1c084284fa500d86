// Keep-outs against one robot over time (safe_intervals.hpp).
#include "karc/engine/sipp/safe_intervals.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace karc {

namespace sipp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

} // namespace

OwnDiscs ownDiscs(const Model &model, const Footprint &footprint, double radius) {
  OwnDiscs o{&model, {}};
  if (footprint.isDiscOfRadius()) {
    o.discs.push_back(FootprintPart::disc(radius));
    return o;
  }
  for (FootprintPart d : footprint.cover().parts) {
    if (d.angle >= 0) {
      const double turn = std::min(model.maxAngleRate(d.angle) * kMaxStepDuration, std::numbers::pi);
      d.radius += turnSagitta(d.offset.norm(), turn);
    }
    o.discs.push_back(d);
  }
  return o;
}

std::vector<Grown> grow(const std::vector<KeepOut> &keepOuts, const OwnDiscs &own) {
  std::vector<Grown> g;
  g.reserve(keepOuts.size() * own.discs.size());
  for (size_t d = 0; d < own.discs.size(); ++d)
    for (const auto &k : keepOuts)
      g.push_back({k.center, k.radius + own.discs[d].radius + kSippSpaceMargin, k.t0 - kSippTimeMargin,
                   k.t1 + kSippTimeMargin, d, own.discs[d].offset.norm()});
  return g;
}

std::vector<TimeInterval> safeAt(const std::vector<Eigen::Vector3d> &centres, const std::vector<Grown> &keepOuts) {
  std::vector<TimeInterval> unsafe;
  for (const auto &k : keepOuts)
    if ((centres[k.disc] - k.c).squaredNorm() < k.r * k.r && k.t0 <= k.t1)
      unsafe.push_back({k.t0, k.t1});
  std::sort(unsafe.begin(), unsafe.end(), [](const TimeInterval &a, const TimeInterval &b) { return a.lo < b.lo; });
  std::vector<TimeInterval> safe;
  double from = -kInf;
  for (const auto &u : unsafe) {
    if (u.lo > from)
      safe.push_back({from, u.lo});
    from = std::max(from, u.hi);
  }
  if (from < kInf)
    safe.push_back({from, kInf});
  return safe;
}

std::vector<TimeInterval> blockedDepartures(const OwnDiscs &own, const RoadmapEdge &e,
                                            const std::vector<Grown> &keepOuts) {
  std::vector<TimeInterval> out;
  std::vector<std::vector<Eigen::Vector3d>> centres;
  for (const auto &k : keepOuts) {
    if (!(k.t0 <= k.t1) || e.bounds.exteriorDistance(k.c) >= k.r + k.reach)
      continue;
    if (centres.empty())
      for (const Vec &x : e.motion.states)
        centres.push_back(own.at(x));
    double tau = 0.0;
    for (size_t j = 0; j < e.motion.actions.size(); ++j) {
      const double dt = e.motion.durations[j];
      const Eigen::Vector3d p = centres[j][k.disc] - k.c;
      const Eigen::Vector3d v = centres[j + 1][k.disc] - k.c - p;
      const double a = v.squaredNorm(), b = p.dot(v), c = p.squaredNorm() - k.r * k.r;
      double s0 = 1.0, s1 = 0.0;
      if (a < 1e-30) {
        if (c < 0.0)
          s0 = 0.0, s1 = 1.0;
      } else if (const double disc = b * b - a * c; disc > 0.0) {
        const double sq = std::sqrt(disc);
        s0 = std::max(0.0, (-b - sq) / a);
        s1 = std::min(1.0, (-b + sq) / a);
      }
      if (s1 > s0)
        out.push_back({k.t0 - (tau + s1 * dt), k.t1 - (tau + s0 * dt)});
      tau += dt;
    }
  }
  std::sort(out.begin(), out.end(), [](const TimeInterval &a, const TimeInterval &b) { return a.lo < b.lo; });
  return out;
}

double earliestFree(const std::vector<TimeInterval> &blocked, double from) {
  double t = from;
  for (const auto &b : blocked) {
    if (b.lo >= t)
      break;
    t = std::max(t, b.hi);
  }
  return t;
}

} // namespace sipp

using sipp::grow;
using sipp::ownDiscs;
using sipp::OwnDiscs;
using sipp::safeAt;

std::vector<TimeInterval> safeIntervals(const Eigen::Vector3d &p, double radius, const std::vector<KeepOut> &keepOuts) {
  return safeAt({p}, grow(keepOuts, OwnDiscs{nullptr, {FootprintPart::disc(radius)}}));
}

std::vector<TimeInterval> safeIntervals(const Model &model, const Footprint &footprint, double radius, const Vec &x,
                                        const std::vector<KeepOut> &keepOuts) {
  const OwnDiscs own = ownDiscs(model, footprint, radius);
  return safeAt(own.at(x), grow(keepOuts, own));
}

int keepOutViolated(const Model &model, double radius, const Trajectory &motion, double t0,
                    const std::vector<KeepOut> &keepOuts) {
  return keepOutViolated(model, Footprint{}, radius, motion, t0, keepOuts);
}

int keepOutViolated(const Model &model, const Footprint &footprint, double radius, const Trajectory &motion, double t0,
                    const std::vector<KeepOut> &keepOuts) {
  const Motion m = motionOf(model, footprint, motion, radius, t0);
  for (size_t i = 0; i < keepOuts.size(); ++i) {
    const KeepOut &k = keepOuts[i];
    // Before its start the trajectory does not exist; after its end and t0 nothing moves.
    const double from = std::max(k.t0, m.start());
    const double to = std::min(k.t1, std::max(from, m.end()));
    if (to < from)
      continue;
    Motion disc;
    disc.pos = {k.center, k.center};
    disc.times = {from, to};
    disc.radius = k.radius;
    if (firstConflict(m, disc, from, to))
      return static_cast<int>(i);
  }
  return -1;
}

} // namespace karc
