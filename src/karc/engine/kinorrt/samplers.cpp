// The kinodynamic RRT's samplers (samplers.hpp).
#include "karc/engine/kinorrt/samplers.hpp"

#include <algorithm>

namespace karc::kinorrt {

namespace {

constexpr int kCandidates = 8;         ///< random controls tried per robot and extension
constexpr double kRobotGoalBias = 0.2; ///< one robot's goal, independently per robot
constexpr double kNearGoalMode = 0.2;  ///< every robot at or near its goal
constexpr double kNearGoal = 0.5;      ///< half width of "near" in every state component
constexpr int kFreeTries = 100;        ///< position draws for a sample in free space

} // namespace

void GoalBiasedSampler::sampleFreePosition(double *v, size_t i, const ob::RealVectorBounds &b) {
  const RobotQuery &q = l_.pb->robots[i];
  const size_t at = static_cast<size_t>(l_.xOff[i]), w = static_cast<size_t>(q.model->workspaceDim());
  const auto free = [&] {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < w; ++k)
      p[static_cast<Eigen::Index>(k)] = v[at + k];
    return l_.pb->env->inside(p) && l_.pb->env->collidingObstacle(p, q.radius) < 0;
  };
  for (int n = 0; n < kFreeTries && !free(); ++n)
    for (size_t j = at; j < at + w; ++j)
      v[j] = rng_.uniformReal(b.low[j], b.high[j]);
}

void GoalBiasedSampler::sampleUniform(ob::State *state) {
  ob::RealVectorStateSampler::sampleUniform(state);
  double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  const auto &b = space_->as<ob::RealVectorStateSpace>()->getBounds();
  const bool nearMode = rng_.uniform01() < kNearGoalMode;
  for (size_t i = 0; i < l_.size(); ++i) {
    const bool goal = rng_.uniform01() < (nearMode ? 0.5 : kRobotGoalBias);
    if (!goal && !nearMode) {
      if (l_.feedback[i])
        sampleFreePosition(v, i, b);
      continue;
    }
    const Vec &g = l_.pb->robots[i].goal;
    for (int k = 0; k < l_.model(i).stateDim(); ++k) {
      const size_t j = static_cast<size_t>(l_.xOff[i] + k);
      v[j] = goal ? g[k] : std::clamp(g[k] + rng_.uniformReal(-kNearGoal, kNearGoal), b.low[j], b.high[j]);
    }
  }
}

unsigned int PerRobotDirectedSampler::sampleTo(oc::Control *c, const ob::State *source, ob::State *dest) {
  ++*calls_;
  const double *sv = source->as<ob::RealVectorStateSpace::StateType>()->values;
  const double *dv = dest->as<ob::RealVectorStateSpace::StateType>()->values;
  double *uv = c->as<oc::RealVectorControlSpace::ControlType>()->values;
  const int lo = static_cast<int>(si_->getMinControlDuration()), hi = static_cast<int>(si_->getMaxControlDuration());
  // best[i][d]: robot i's smallest squared distance to its target after d steps, by control bestU[i][d].
  std::vector<std::vector<double>> best(l_.size(), std::vector<double>(hi + 1, kInf));
  std::vector<std::vector<Vec>> bestU(l_.size(), std::vector<Vec>(hi + 1));
  for (size_t i = 0; i < l_.size(); ++i) {
    const Model &m = l_.model(i);
    const Vec x0 = l_.state(sv, i), target = l_.state(dv, i);
    // A candidate is a block of the joint control (Layout::controlBlock), applied step by step.
    auto tryControl = [&](const Vec &block) {
      Vec x = x0;
      for (int d = 1; d <= hi; ++d) {
        x = m.step(x, l_.blockControl(block.data(), i, x), kDt);
        // The first candidate is always kept, so that every d has a control.
        if (const double e = m.difference(x, target).squaredNorm();
            d >= lo && (e < best[i][d] || bestU[i][d].size() == 0)) {
          best[i][d] = e;
          bestU[i][d] = block;
        }
      }
    };
    if (auto hold = m.holdControl(x0))
      tryControl(l_.constantBlock(i, *hold));
    Vec u(m.controlDim());
    for (int n = 0; n < kCandidates; ++n) {
      for (Eigen::Index k = 0; k < u.size(); ++k)
        u[k] = rng_.uniformReal(m.controlLower()[k], m.controlUpper()[k]);
      tryControl(l_.constantBlock(i, u));
    }
    // The feedback towards the rest at the target's position and heading (feedback.hpp).
    if (l_.feedback[i])
      tryControl(l_.feedbackBlock(i, m.restState(m.position(target), m.heading(target))));
  }
  int steps = lo;
  double bestSum = kInf;
  for (int d = lo; d <= hi; ++d) {
    double sum = 0.0;
    for (size_t i = 0; i < l_.size(); ++i)
      sum += best[i][d];
    if (sum < bestSum) {
      bestSum = sum;
      steps = d;
    }
  }
  for (size_t i = 0; i < l_.size(); ++i)
    Eigen::Map<Vec>(uv + l_.uOff[i], l_.controlBlock(i)) = bestU[i][static_cast<size_t>(steps)];
  return si_->propagateWhileValid(source, c, steps, dest);
}

} // namespace karc::kinorrt
