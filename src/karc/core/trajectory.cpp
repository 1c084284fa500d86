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

void Solution::updateCost() {
  cost = makespan = 0.0;
  for (const auto &t : result) {
    const double d = t.duration();
    cost += d;
    makespan = std::max(makespan, d);
  }
}

} // namespace karc
