#include "karc/planner/karc/segments.hpp"

#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"

#include <algorithm>
#include <cmath>

namespace karc {

int segmentCount(double maxLength, int requested, const KarcParams &params) {
  if (requested > 0)
    return requested;
  return std::clamp(static_cast<int>(std::lround(maxLength / params.segmentLength)), 1, params.maxSegments);
}

int segmentsThatFit(const Instance &inst, const std::vector<GuidePath> &guides) {
  int fit = 1;
  for (size_t i = 0; i < guides.size(); ++i) {
    const double steps = stepsForWarmStart(*inst.robots[i].model, guides[i].states.size());
    fit = std::max(fit, static_cast<int>(std::ceil(3.0 * steps / kMaxOptimizeSteps)));
  }
  return fit;
}

std::vector<size_t> equalArcCuts(const std::vector<Eigen::Vector3d> &pos, int m) {
  std::vector<double> arc(pos.size(), 0.0);
  for (size_t k = 1; k < pos.size(); ++k)
    arc[k] = arc[k - 1] + (pos[k] - pos[k - 1]).norm();
  std::vector<size_t> idx(static_cast<size_t>(m) + 1, 0);
  for (int j = 1; j < m; ++j) {
    const double target = arc.back() * j / m;
    const auto uj = static_cast<size_t>(j);
    idx[uj] = static_cast<size_t>(std::lower_bound(arc.begin(), arc.end(), target) - arc.begin());
    idx[uj] = std::max(idx[uj], idx[uj - 1]);
  }
  idx[static_cast<size_t>(m)] = pos.size() - 1;
  return idx;
}

std::vector<size_t> equalTimeCuts(const std::vector<double> &times, int m, double horizon) {
  std::vector<size_t> idx(static_cast<size_t>(m) + 1, 0);
  for (int j = 1; j < m; ++j) {
    const double target = horizon * j / m - 1e-9;
    const auto k = static_cast<size_t>(std::lower_bound(times.begin(), times.end(), target) - times.begin());
    idx[static_cast<size_t>(j)] = std::min(k, times.size() - 1);
  }
  idx[static_cast<size_t>(m)] = times.size() - 1;
  return idx;
}

int separateSubgoals(const std::vector<double> &radii, const std::vector<std::vector<Eigen::Vector3d>> &pos,
                     double tolerance, const KarcParams &params, std::vector<std::vector<size_t>> &sub) {
  const auto cuts = sub; // equal-length cuts: the segment pieces others must travel
  const int n = static_cast<int>(sub.size());
  const int m = n ? static_cast<int>(sub.front().size()) - 1 : 0;
  int moved = 0;
  for (int j = 1; j < m; ++j) {
    const auto uj = static_cast<size_t>(j);
    std::vector<Eigen::Vector3d> placed;
    std::vector<double> placedRadii;
    for (int i = 0; i < n; ++i) {
      auto &idx = sub[static_cast<size_t>(i)];
      const double r = radii[static_cast<size_t>(i)];
      const auto &pi = pos[static_cast<size_t>(i)];
      // strict: also off the others' pieces of guide; else apart from the sub-goals only.
      const auto free = [&](size_t k, bool strict) {
        const Eigen::Vector3d &p = pi[k];
        for (size_t a = 0; a < placed.size(); ++a)
          if ((p - placed[a]).norm() < r + placedRadii[a] + params.subgoalGap)
            return false;
        for (int o = 0; o < n && strict; ++o) {
          if (o == i)
            continue;
          const double need = r + radii[static_cast<size_t>(o)] + tolerance + params.subgoalPathGap;
          const auto &po = pos[static_cast<size_t>(o)];
          const auto &co = cuts[static_cast<size_t>(o)];
          for (size_t q = co[uj - 1]; q <= co[uj]; ++q)
            if ((p - po[q]).squaredNorm() < need * need)
              return false;
        }
        return true;
      };
      const size_t lo = idx[uj - 1], hi = idx[uj + 1];
      const size_t cut = idx[uj];
      size_t best = cut;
      for (const bool strict : {true, false}) {
        if (free(cut, strict))
          break;
        bool found = false;
        for (size_t d = 1; d <= hi - lo && !found; ++d) {
          if (cut + d < hi && free(cut + d, strict)) {
            best = cut + d;
            found = true;
          } else if (cut >= lo + d + 1 && free(cut - d, strict)) {
            best = cut - d;
            found = true;
          }
        }
        if (found)
          break;
      }
      moved += best != idx[uj];
      idx[uj] = best;
      placed.push_back(pi[best]);
      placedRadii.push_back(r);
    }
  }
  return moved;
}

Segments::Segments(const Instance &inst, std::vector<GuidePath> guides, int m, const KarcParams &params, SegmentBy by)
    : inst_(inst), guides_(std::move(guides)), m_(m), tolerance_(params.localTolerance(inst.goalTolerance)) {
  std::vector<std::vector<Eigen::Vector3d>> pos;
  std::vector<double> radii;
  double horizon = 0.0;
  for (const GuidePath &g : guides_)
    horizon = std::max(horizon, g.times.back());
  for (size_t i = 0; i < guides_.size(); ++i) {
    pos.push_back(guides_[i].positions());
    radii.push_back(passRadius(inst.robots[i].footprint, inst.robots[i].radius));
    cuts_.push_back(by == SegmentBy::Time ? equalTimeCuts(guides_[i].times, m_, horizon)
                                          : equalArcCuts(pos.back(), m_));
  }
  moved_ = separateSubgoals(radii, pos, tolerance_, params, cuts_);
}

RobotQuery Segments::query(int i, const Vec &start, int e) const {
  RobotQuery q = queryOf(inst_, i);
  q.start = start;
  if (!isLast(e)) {
    const Vec &g = guides_[static_cast<size_t>(i)].states[cut(i, e + 1)];
    q.goal = q.model->restState(q.model->position(g), q.model->heading(g));
    q.goalTolerance = tolerance_;
  }
  return q;
}

std::vector<Vec> Segments::warm(int i, const Vec &start, int s, int e) const {
  const auto &g = guides_[static_cast<size_t>(i)].states;
  std::vector<Vec> w(g.begin() + static_cast<long>(cut(i, s)), g.begin() + static_cast<long>(cut(i, e + 1)) + 1);
  if (w.size() < 2)
    w.push_back(w.back());
  w.front() = start;
  return w;
}

} // namespace karc
