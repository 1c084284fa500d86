#include "karc/engine/guide/cell_clock.hpp"

#include <algorithm>
#include <limits>

namespace karc {
namespace {

/// Keep-out positions are boxed over this many half-steps at a time for quick rejection.
constexpr int kChunk = 32;

} // namespace

std::vector<ClockKeepOut> keepOutsNear(const std::vector<Motion> &standing, const std::vector<Motion> &passing,
                                       const Eigen::AlignedBox3d &box, double grow) {
  std::vector<ClockKeepOut> out;
  for (const bool spanOnly : {false, true})
    for (const Motion &m : spanOnly ? passing : standing) {
      Eigen::AlignedBox3d b = m.bounds();
      b.min().array() -= grow + m.radius;
      b.max().array() += grow + m.radius;
      if (b.intersects(box))
        out.push_back({&m, spanOnly});
    }
  return out;
}

CellClock::CellClock(std::vector<ClockKeepOut> near, double t0, double dt, int maxSteps, double radius, double margin,
                     const GoalRegion &goal)
    : near_(std::move(near)), t0_(t0), dt_(dt), radius_(radius), margin_(margin), maxSteps_(maxSteps), goal_(goal) {}

double CellClock::need(size_t a, const Eigen::Vector3d &q) const {
  return radius_ + near_[a].motion->radius + (goal_.contains(q) ? goal_.restMargin : margin_);
}

void CellClock::box() {
  const int halves = 2 * maxSteps_ + 1;
  kpos_.assign(near_.size(), std::vector<Eigen::Vector3d>(static_cast<size_t>(halves)));
  const int chunks = (halves + kChunk - 1) / kChunk;
  kbox_.assign(near_.size(), std::vector<Eigen::AlignedBox3d>(static_cast<size_t>(chunks)));
  for (size_t a = 0; a < near_.size(); ++a) {
    const Motion &m = *near_[a].motion;
    for (int h = 0; h < halves; ++h) {
      const double t = t0_ + 0.5 * h * dt_;
      if (near_[a].spanOnly && (t < m.start() || t > m.end())) {
        // Comparisons with NaN are false: never nearer than any distance.
        kpos_[a][static_cast<size_t>(h)].setConstant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const Eigen::Vector3d x = m.at(t);
      kpos_[a][static_cast<size_t>(h)] = x;
      kbox_[a][static_cast<size_t>(h / kChunk)].extend(x);
    }
  }
}

bool CellClock::clearAt(const Eigen::Vector3d &q, int h) const {
  for (size_t a = 0; a < near_.size(); ++a) {
    const double r = need(a, q);
    const Eigen::AlignedBox3d &b = kbox_[a][static_cast<size_t>(h / kChunk)];
    if (b.isEmpty() || b.squaredExteriorDistance(q) >= r * r)
      continue;
    if ((kpos_[a][static_cast<size_t>(h)] - q).squaredNorm() < r * r)
      return false;
  }
  return true;
}

const std::vector<StepInterval> &CellClock::intervals(std::int64_t key, const Eigen::Vector3d &q) {
  if (auto it = intervals_.find(key); it != intervals_.end())
    return it->second;
  const int halves = 2 * maxSteps_ + 1;
  std::vector<char> blocked(static_cast<size_t>(halves), 0);
  for (size_t a = 0; a < near_.size(); ++a) {
    const double r2 = need(a, q) * need(a, q);
    for (size_t j = 0; j < kbox_[a].size(); ++j) {
      if (kbox_[a][j].isEmpty() || kbox_[a][j].squaredExteriorDistance(q) >= r2)
        continue;
      const int h1 = std::min(halves, static_cast<int>(j + 1) * kChunk);
      for (int h = static_cast<int>(j) * kChunk; h < h1; ++h)
        if ((kpos_[a][static_cast<size_t>(h)] - q).squaredNorm() < r2)
          blocked[static_cast<size_t>(h)] = 1;
    }
  }
  std::vector<StepInterval> out;
  for (int k = 0; k <= maxSteps_; ++k) {
    const bool ok = !blocked[static_cast<size_t>(2 * k)] && (k == 0 || !blocked[static_cast<size_t>(2 * k - 1)]);
    if (!ok)
      continue;
    if (!out.empty() && out.back().hi == k - 1)
      out.back().hi = k;
    else
      out.push_back({k, k});
  }
  return intervals_.emplace(key, std::move(out)).first->second;
}

double CellClock::freeAfter(std::int64_t key, const Eigen::Vector3d &q) {
  if (auto it = freeAfter_.find(key); it != freeAfter_.end())
    return it->second;
  double t = -std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < near_.size(); ++a) {
    const Motion &m = *near_[a].motion;
    const double last = lastTimeNear(m, q, need(a, q));
    t = std::max(t, near_[a].spanOnly ? std::min(last, m.end()) : last);
  }
  freeAfter_.emplace(key, t);
  return t;
}

} // namespace karc
