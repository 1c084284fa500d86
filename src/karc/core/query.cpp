#include "karc/core/query.hpp"

namespace karc {

RobotQuery queryOf(const Instance &inst, int robot) {
  const auto &r = inst.robots[static_cast<size_t>(robot)];
  return {r.model.get(), r.radius, r.start, r.goal, inst.goalTolerance, r.shape()};
}

} // namespace karc
