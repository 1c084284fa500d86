// The kinodynamic RRT's feedback steering (samplers.cpp): for a model whose rest has
// components that must be zero but no straight-line braking law (the quadrotor: its rest
// includes the tilt), a constant control seldom brings a branch back to rest, so the
// steering also tries the discrete LQR about the rest state, re-evaluated at every step.
#pragma once

#include "karc/model/model.hpp"

#include <vector>

namespace karc::kinorrt {

/// Whether the kinodynamic RRT steers robots of model m by feedback too: their rest has
/// components that must be zero (Model::restIndices) and no braking law
/// (Model::brakeControl) brings them there.
bool steersByFeedback(const Model &m);

/// The discrete LQR regulator of Euler steps of dt about m's rest states, gains by heading:
/// the linearisation about the rest at heading psi is that at heading 0 turned by psi, so
/// a gain per bin of kHeadingBins headings covers every heading.
class RestFeedback {
public:
  static constexpr int kHeadingBins = 16;
  /// The largest workspace error (norm, m) and angle error (each, rad) the law acts on: a
  /// farther reference is approached as if it were this far, which keeps the closed loop
  /// inside the state bounds.
  static constexpr double kMaxPositionError = 1.0;
  static constexpr double kMaxAngleError = 1.0;

  RestFeedback(const Model &m, double dt);
  /// The control at x towards the rest state `ref`: hover control minus the gain of x's
  /// heading bin times the error (capped), clamped into the bounds.
  Vec control(const Vec &x, const Vec &ref) const;

private:
  const Model *m_;
  std::vector<Mat> gain_; ///< per heading bin
  std::vector<Vec> rest_; ///< the rest control per heading bin
};

/// The discrete-time LQR gain K (u = -K x) of x+ = A x + B u with weights Q, R, by
/// iterating the Riccati recursion until it settles.
Mat lqrGain(const Mat &a, const Mat &b, const Mat &q, const Mat &r);

} // namespace karc::kinorrt
