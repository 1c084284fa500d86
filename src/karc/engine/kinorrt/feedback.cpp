// The kinodynamic RRT's feedback steering (feedback.hpp).
#include "karc/engine/kinorrt/feedback.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace karc::kinorrt {

namespace {

constexpr int kRiccatiIterations = 2000;
constexpr double kRiccatiTolerance = 1e-10; ///< relative change of the cost matrix

/// Bryson's rule: each component weighted by the inverse square of its allowed size (the
/// state bound, or 1 where the component is free; the control's room about the rest).
Mat stateWeights(const Model &m) {
  Vec w(m.stateDim());
  for (int k = 0; k < m.stateDim(); ++k) {
    const double s = std::min(std::abs(m.stateLower()[k]), std::abs(m.stateUpper()[k]));
    w[k] = std::isfinite(s) && s > 0.0 ? 1.0 / (s * s) : 1.0;
  }
  return w.asDiagonal();
}

Mat controlWeights(const Model &m, const Vec &rest) {
  Vec w(m.controlDim());
  for (int k = 0; k < m.controlDim(); ++k) {
    const double s = std::min(m.controlUpper()[k] - rest[k], rest[k] - m.controlLower()[k]);
    w[k] = s > 0.0 ? 1.0 / (s * s) : 1.0;
  }
  return w.asDiagonal();
}

} // namespace

bool steersByFeedback(const Model &m) {
  return !m.restIndices().empty() && !m.brakeControl(m.restState(Eigen::Vector3d::Zero(), 0.0), kMaxStepDuration);
}

Mat lqrGain(const Mat &a, const Mat &b, const Mat &q, const Mat &r) {
  Mat p = q, k;
  for (int n = 0; n < kRiccatiIterations; ++n) {
    const Mat bp = b.transpose() * p;
    k = (r + bp * b).ldlt().solve(bp * a);
    const Mat next = q + a.transpose() * p * (a - b * k);
    const double change = (next - p).norm();
    p = 0.5 * (next + next.transpose());
    if (change <= kRiccatiTolerance * p.norm())
      break;
  }
  return k;
}

RestFeedback::RestFeedback(const Model &m, double dt) : m_(&m) {
  const int bins = m.maxTurnRate() > 0.0 ? kHeadingBins : 1;
  for (int b = 0; b < bins; ++b) {
    const double psi = 2.0 * std::numbers::pi * b / bins;
    const Vec x = m.restState(Eigen::Vector3d::Zero(), psi);
    const auto u = m.holdControl(x);
    if (!u)
      throw std::logic_error("RestFeedback: the model cannot hold its rest state");
    Mat fx, fu;
    m.jacobians(x, *u, fx, fu);
    const Mat a = Mat::Identity(m.stateDim(), m.stateDim()) + fx * dt, bm = fu * dt;
    gain_.push_back(lqrGain(a, bm, stateWeights(m), controlWeights(m, *u)));
    rest_.push_back(*u);
  }
}

Vec RestFeedback::control(const Vec &x, const Vec &ref) const {
  const int bins = static_cast<int>(gain_.size());
  const double turns = wrapAngle(m_->heading(x)) / (2.0 * std::numbers::pi);
  const int b = ((static_cast<int>(std::lround(turns * bins)) % bins) + bins) % bins;
  Vec e = m_->difference(x, ref);
  const int w = m_->workspaceDim();
  if (const double d = e.head(w).norm(); d > kMaxPositionError)
    e.head(w) *= kMaxPositionError / d;
  for (int k : m_->angleIndices())
    e[k] = std::clamp(e[k], -kMaxAngleError, kMaxAngleError);
  return m_->clampControl(rest_[static_cast<size_t>(b)] - gain_[static_cast<size_t>(b)] * e);
}

} // namespace karc::kinorrt
