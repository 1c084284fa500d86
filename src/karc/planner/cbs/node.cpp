#include "karc/planner/cbs/node.hpp"

#include "karc/check/footprint_check.hpp"

#include <algorithm>
#include <tuple>

namespace karc::cbs {

namespace {

/// The first conflict of a pair as the checker sees it: two discs in closed form, otherwise
/// the exact footprint test (boxes whose covering discs overlap while they stay apart are none).
std::optional<Conflict> pairConflict(const Planned &a, const Planned &b) {
  if (a.footprint.isDisc() && b.footprint.isDisc())
    return firstConflict(a.motion, b.motion);
  return firstContact(bodyMotionOf(*a.model, a.footprint, a.traj.unpack()),
                      bodyMotionOf(*b.model, b.footprint, b.traj.unpack()), -1e300, 1e300);
}

} // namespace

PackedTrajectory::PackedTrajectory(const Trajectory &t)
    : stateDim_(t.states.empty() ? 0 : t.states.front().size()),
      actionDim_(t.actions.empty() ? 0 : t.actions.front().size()), durations_(t.durations), duration_(t.duration()) {
  states_.reserve(t.states.size() * static_cast<size_t>(stateDim_));
  for (const Vec &x : t.states)
    states_.insert(states_.end(), x.data(), x.data() + x.size());
  actions_.reserve(t.actions.size() * static_cast<size_t>(actionDim_));
  for (const Vec &u : t.actions)
    actions_.insert(actions_.end(), u.data(), u.data() + u.size());
}

Trajectory PackedTrajectory::unpack() const {
  Trajectory t;
  t.durations = durations_;
  for (size_t k = 0; k < states_.size(); k += static_cast<size_t>(stateDim_))
    t.states.push_back(Eigen::Map<const Vec>(states_.data() + k, stateDim_));
  for (size_t k = 0; k < actions_.size(); k += static_cast<size_t>(actionDim_))
    t.actions.push_back(Eigen::Map<const Vec>(actions_.data() + k, actionDim_));
  return t;
}

PlannedPtr plannedOf(const Instance &inst, int robot, const Trajectory &t) {
  const RobotSpec &spec = inst.robots[static_cast<size_t>(robot)];
  return std::make_shared<const Planned>(
      Planned{PackedTrajectory(t), motionOf(spec, t), spec.model.get(), spec.shape()});
}

std::vector<Conflict> pairConflicts(const std::vector<PlannedPtr> &paths, const std::vector<char> &changed,
                                    const std::vector<Conflict> &inherited) {
  std::vector<Conflict> out;
  for (const Conflict &c : inherited)
    if (!changed[static_cast<size_t>(c.a)] && !changed[static_cast<size_t>(c.b)])
      out.push_back(c);
  for (size_t i = 0; i < paths.size(); ++i)
    for (size_t j = i + 1; j < paths.size(); ++j)
      if (changed[i] || changed[j])
        if (auto c = pairConflict(*paths[i], *paths[j])) {
          c->a = static_cast<int>(i);
          c->b = static_cast<int>(j);
          out.push_back(*c);
        }
  std::sort(out.begin(), out.end(),
            [](const Conflict &x, const Conflict &y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return out;
}

std::optional<Conflict> earliest(const std::vector<Conflict> &conflicts) {
  std::optional<Conflict> best;
  for (const Conflict &c : conflicts)
    if (!best || c.time < best->time)
      best = c;
  return best;
}

double costOf(const std::vector<PlannedPtr> &paths) {
  double c = 0.0;
  for (const auto &p : paths)
    c += p->traj.duration();
  return c;
}

} // namespace karc::cbs
