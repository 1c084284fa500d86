#include "karc/core/trajectory.hpp"

#include <algorithm>
#include <numeric>

namespace karc {

double Trajectory::duration() const { return std::accumulate(durations.begin(), durations.end(), 0.0); }

void Trajectory::push(const Model &model, const Vec &u, double dt) {
  states.push_back(model.step(states.back(), u, dt));
  actions.push_back(u);
  durations.push_back(dt);
}

void Trajectory::append(const Trajectory &more) {
  if (states.empty()) {
    *this = more;
    return;
  }
  states.insert(states.end(), more.states.begin() + 1, more.states.end());
  actions.insert(actions.end(), more.actions.begin(), more.actions.end());
  durations.insert(durations.end(), more.durations.begin(), more.durations.end());
}

Trajectory Trajectory::slice(size_t from, size_t to) const {
  Trajectory out;
  const auto a = static_cast<std::ptrdiff_t>(from), b = static_cast<std::ptrdiff_t>(to);
  out.states.assign(states.begin() + a, states.begin() + b + 1);
  out.actions.assign(actions.begin() + a, actions.begin() + b);
  out.durations.assign(durations.begin() + a, durations.begin() + b);
  return out;
}

void Solution::updateCost() {
  cost = makespan = 0.0;
  for (const auto &t : result) {
    const double d = t.duration();
    cost += d;
    makespan = std::max(makespan, d);
  }
}

} // namespace karc
