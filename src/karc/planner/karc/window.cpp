#include "karc/planner/karc/window.hpp"

#include <algorithm>

namespace karc {

double Window::duration() const {
  double d = 0;
  for (const auto &t : traj)
    d = std::max(d, t.duration());
  return d;
}

std::vector<Motion> Window::motions(const Instance &inst) const {
  std::vector<Motion> ms;
  for (size_t i = 0; i < traj.size(); ++i)
    ms.push_back(motionOf(inst.robots[i], traj[i], t0));
  return ms;
}

Trajectory standing(const Vec &x) {
  Trajectory t;
  t.states.push_back(x);
  return t;
}

} // namespace karc
