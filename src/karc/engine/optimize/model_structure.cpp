// The sparsity of a model's dynamics, found by probing it (trajectory_nlp.hpp, analyseModel).
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace karc::detail {

namespace {

/// Deterministic points in (0, 1) (additive recurrence with the golden ratio).
double samplePoint(int i) {
  const double g = 0.6180339887498949;
  return 0.05 + 0.9 * std::fmod(0.5 + g * (i + 1), 1.0);
}

double sampleIn(double lo, double hi, int i) {
  if (!std::isfinite(lo))
    lo = std::isfinite(hi) ? hi - 4.0 : -2.0;
  if (!std::isfinite(hi))
    hi = lo + 4.0;
  return lo + (hi - lo) * samplePoint(i);
}

} // namespace

ModelStructure analyseModel(const Model &model) {
  const int n = model.stateDim(), m = model.controlDim(), nu = n + m;
  ModelStructure s;
  s.fx.setConstant(n, n, false);
  s.fu.setConstant(n, m, false);
  s.hess.setConstant(nu, nu, false);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> nonlinear = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(nu, false);
  Mat fx, fu, fxp, fup, fxm, fum;
  int counter = 0;
  for (int sample = 0; sample < 4; ++sample) {
    Vec z(nu);
    for (int i = 0; i < n; ++i)
      z[i] = sampleIn(std::max(model.stateLower()[i], -std::numbers::pi),
                      std::min(model.stateUpper()[i], std::numbers::pi), counter++);
    for (int i = 0; i < m; ++i)
      z[n + i] = sampleIn(model.controlLower()[i], model.controlUpper()[i], counter++);
    model.jacobians(z.head(n), z.tail(m), fx, fu);
    s.fx = s.fx.array() || (fx.array() != 0.0);
    s.fu = s.fu.array() || (fu.array() != 0.0);
    // Exact comparison: an entry of [fx fu] that does not depend on z_j is recomputed bit for bit.
    for (int j = 0; j < nu; ++j) {
      Vec zp = z, zm = z;
      zp[j] += 0.37;
      zm[j] -= 0.29;
      model.jacobians(zp.head(n), zp.tail(m), fxp, fup);
      model.jacobians(zm.head(n), zm.tail(m), fxm, fum);
      for (int i = 0; i < n; ++i)
        for (int b = 0; b < nu; ++b) {
          const double a1 = b < n ? fxp(i, b) : fup(i, b - n), a2 = b < n ? fxm(i, b) : fum(i, b - n);
          if (a1 != a2) {
            s.hess(b, j) = s.hess(j, b) = true;
            nonlinear[j] = nonlinear[b] = true;
          }
        }
    }
  }
  for (int j = 0; j < nu; ++j)
    if (nonlinear[j])
      s.nonlinear.push_back(j);
  return s;
}

} // namespace karc::detail
