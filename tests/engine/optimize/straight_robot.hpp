// Test set-up shared by the optimiser-level tests: a unicycle on a straight line with the
// warm start the guides would give it.
#pragma once

#include "karc/core/query.hpp"
#include "karc/model/model.hpp"

#include <cmath>
#include <vector>

namespace karc::test {

struct StraightRobot {
  RobotQuery query;
  std::vector<Vec> warm; ///< start to goal in equal steps at the guide's pace
};

/// A unicycle1 from (x0, y0) to (x1, y1), heading along the line, at rest at both ends; its
/// warm start at cruise speed, as planGuides times its paths.
inline StraightRobot straightUnicycle(double x0, double y0, double x1, double y1) {
  StraightRobot r;
  RobotQuery &q = r.query;
  q.model = makeModel("unicycle1").get();
  q.radius = q.model->radius();
  const double yaw = std::atan2(y1 - y0, x1 - x0);
  q.start = q.model->restState({x0, y0, 0}, yaw);
  q.goal = q.model->restState({x1, y1, 0}, yaw);
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(std::ceil(len / (kMaxStepDuration * q.model->cruiseSpeed())));
  for (int k = 0; k <= n; ++k)
    r.warm.push_back(q.start + (q.goal - q.start) * (static_cast<double>(k) / n));
  return r;
}

} // namespace karc::test
