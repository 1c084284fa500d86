// Workspaces shared by the optimiser's tests (optimizer_test.cpp, trajectory_nlp_test.cpp).
#pragma once

#include "karc/geometry/environment.hpp"

namespace karc::test {

inline Obstacle box(double x, double y, double hx, double hy) {
  Obstacle o;
  o.center = {x, y, 0};
  o.half = {hx, hy, 0};
  return o;
}

inline Environment world(int dim, double side) {
  Environment env;
  env.dim = dim;
  env.min = {0, 0, 0};
  env.max = {side, side, dim == 3 ? side : 0.0};
  return env;
}

/// 5x5 with a box in the middle of the straight line (0.5,2.5)-(4.5,2.5) and four more.
inline Environment fiveBoxes() {
  Environment env = world(2, 5);
  env.obstacles = {box(2.5, 2.5, 0.4, 0.4), box(1.2, 1.0, 0.3, 0.3), box(3.8, 4.0, 0.3, 0.3), box(1.2, 4.2, 0.3, 0.3),
                   box(3.8, 0.8, 0.3, 0.3)};
  return env;
}

} // namespace karc::test
