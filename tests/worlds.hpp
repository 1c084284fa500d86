// Workspaces shared by the tests and the benchmarks (bench/ includes tests/): boxes, empty
// square worlds, the optimiser's five boxes and the kinodynamic RRT's field.
#pragma once

#include "karc/geometry/environment.hpp"

#include <utility>
#include <vector>

namespace karc::test {

inline Obstacle box(double x, double y, double hx, double hy) {
  Obstacle o;
  o.center = {x, y, 0};
  o.half = {hx, hy, 0};
  return o;
}

/// [0, w] x [0, h] with the given obstacles.
inline Environment area(double w, double h, std::vector<Obstacle> obstacles = {}) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {w, h, 0};
  env.obstacles = std::move(obstacles);
  return env;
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

/// 4x4 with a 0.6 x 1.6 box in the middle (the kinodynamic RRT's tests and benchmark).
inline Environment field() { return area(4, 4, {box(2, 2, 0.3, 0.8)}); }

} // namespace karc::test
