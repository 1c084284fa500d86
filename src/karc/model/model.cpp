#include "karc/model/model.hpp"

#include <cmath>
#include <numbers>

namespace karc {

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

Eigen::Vector3d Model::position(const Vec &x) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p.head(workspaceDim()) = x.head(workspaceDim());
  return p;
}

Vec Model::difference(const Vec &x, const Vec &y) const {
  Vec d = x - y;
  for (int i : angles_)
    d[i] = wrapAngle(d[i]);
  return d;
}

} // namespace karc
