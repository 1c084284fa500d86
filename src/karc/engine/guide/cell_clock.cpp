#include "karc/engine/guide/cell_clock.hpp"

#include <algorithm>
#include <limits>

namespace karc {
namespace {

/// Keep-out positions are boxed over this many half-steps at a time for quick rejection.
constexpr int kChunk = 32;

} // namespace

CellClock::CellClock(const std::vector<Motion> &keepOuts, std::vector<size_t> near, double t0, double dt, int maxSteps,
                     double radius, double margin, const GoalRegion &goal)
    : keepOuts_(&keepOuts), near_(std::move(near)), t0_(t0), dt_(dt), radius_(radius), margin_(margin),
      maxSteps_(maxSteps), goal_(goal) {}

double CellClock::need(size_t a, const Eigen::Vector3d &q) const {
  return radius_ + (*keepOuts_)[near_[a]].radius + (goal_.contains(q) ? goal_.restMargin : margin_);
}

void CellClock::box() {
  const int halves = 2 * maxSteps_ + 1;
  kpos_.assign(near_.size(), std::vector<Eigen::Vector3d>(static_cast<size_t>(halves)));
  const int chunks = (halves + kChunk - 1) / kChunk;
  kbox_.assign(near_.size(), std::vector<Eigen::AlignedBox3d>(static_cast<size_t>(chunks)));
  for (size_t a = 0; a < near_.size(); ++a)
    for (int h = 0; h < halves; ++h) {
      const Eigen::Vector3d x = (*keepOuts_)[near_[a]].at(t0_ + 0.5 * h * dt_);
      kpos_[a][static_cast<size_t>(h)] = x;
      kbox_[a][static_cast<size_t>(h / kChunk)].extend(x);
    }
}

bool CellClock::clearAt(const Eigen::Vector3d &q, int h) const {
  for (size_t a = 0; a < near_.size(); ++a) {
    const double r = need(a, q);
    if (kbox_[a][static_cast<size_t>(h / kChunk)].squaredExteriorDistance(q) >= r * r)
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
      if (kbox_[a][j].squaredExteriorDistance(q) >= r2)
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
  for (size_t a = 0; a < near_.size(); ++a)
    t = std::max(t, lastTimeNear((*keepOuts_)[near_[a]], q, need(a, q)));
  freeAfter_.emplace(key, t);
  return t;
}

} // namespace karc
