// Kinodynamic RRT (LaValle & Kuffner 2001) on OMPL's control module (control::RRT with its
// own seeded RNGs). The state is every robot's model state plus the absolute time; a tree
// edge holds one control for 1..10 Euler steps of exactly 0.1 s, and every step is checked
// exactly as the solution checker will see it: the footprint moves straight during a step
// (obstacles via segment distance, or for a box footprint the checker's own swept-footprint
// test; keep-outs and the other robots via the closed-form closest approach of linear
// motions of the covering discs). The extension picks, per robot, the best of a few
// random controls (and the hold control) towards the sampled state, OMPL's best-of-k
// directed sampling done robot by robot: the robots' dynamics are independent, so the
// choices combine. The samples are goal-biased per robot and near the goal (see
// GoalBiasedSampler); without that, the product-space tree stalls a few centimetres
// sideways of the joint goal.
#include "karc/engine/kinorrt/kinorrt.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/footprint_check.hpp"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace karc {

namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

constexpr double kDt = kMaxStepDuration; ///< one tree edge: one Euler step of 0.1 s
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMargin = 1e-6;       ///< stricter than the checker, against rounding
constexpr int kCandidates = 8;         ///< random controls tried per robot and extension
constexpr int kMaxBrakeSteps = 60;     ///< braking to rest from any speed karc's models reach
constexpr double kRestSnap = 1e-9;     ///< rounding residue of a braked rest component
constexpr double kGoalBias = 0.05;     ///< all robots' goals at once
constexpr double kRobotGoalBias = 0.2; ///< one robot's goal, independently per robot
constexpr double kNearGoalMode = 0.2;  ///< every robot at or near its goal
constexpr double kNearGoal = 0.5;      ///< half width of "near" in every state component

/// Whether robot q's footprint touches an obstacle on the Euler step x -> y: the covering
/// disc's segment test for a disc footprint, the checker's swept-footprint test otherwise.
bool hitsObstacle(const Environment &env, const RobotQuery &q, const Vec &x, const Vec &y) {
  if (q.footprint.parts.empty() || q.footprint.isDisc())
    return env.collidingObstacle(q.model->position(x), q.model->position(y), q.radius) >= 0;
  return sweptObstacle(env, q.footprint, *q.model, x, y) >= 0;
}

std::uint_fast32_t mixSeed(unsigned seed, std::uint64_t salt) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32 | salt) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31)) & 0xffffffffu);
}

/// Where each robot lives in the joint state and control vectors, and what an edge must satisfy.
struct Layout {
  const KinoRrtProblem *pb = nullptr;
  std::vector<int> xOff, uOff;
  int xDim = 0, uDim = 0;
  std::vector<char> angle; ///< joint state components that are angles
  /// Robots end at rest: restAtEnd, and every model has a braking law (Model::brakeControl).
  bool brakes = false;

  explicit Layout(const KinoRrtProblem &p) : pb(&p) {
    for (const auto &q : p.robots) {
      xOff.push_back(xDim);
      uOff.push_back(uDim);
      for (int k = 0; k < q.model->stateDim(); ++k)
        angle.push_back(0);
      for (int k : q.model->angleIndices())
        angle[static_cast<size_t>(xDim + k)] = 1;
      xDim += q.model->stateDim();
      uDim += q.model->controlDim();
    }
    angle.push_back(0); // time
    brakes = p.restAtEnd;
    for (const auto &q : p.robots)
      brakes = brakes && q.model->brakeControl(q.model->restState(Eigen::Vector3d::Zero(), 0.0), kDt).has_value();
  }
  size_t size() const { return pb->robots.size(); }
  int timeIndex() const { return xDim; }
  const Model &model(size_t i) const { return *pb->robots[i].model; }

  Vec state(const double *v, size_t i) const { return Eigen::Map<const Vec>(v + xOff[i], model(i).stateDim()); }
  Vec control(const double *u, size_t i) const { return Eigen::Map<const Vec>(u + uOff[i], model(i).controlDim()); }

  /// Whether bounded keep-out k applies to robot i.
  bool applies(const BoundedKeepOut &k, size_t i) const { return k.robot < 0 || static_cast<size_t>(k.robot) == i; }

  /// Robot i's footprint standing at p from time t on stays clear of every keep-out.
  bool freeFrom(size_t i, const Eigen::Vector3d &p, double r, double t) const {
    Motion stand;
    stand.pos = {p};
    stand.times = {t};
    stand.radius = r;
    for (const auto &k : pb->keepOuts)
      if (firstConflict(stand, k, t, std::numeric_limits<double>::max(), -kMargin))
        return false;
    for (const auto &k : pb->boundedKeepOuts)
      if (applies(k, i) && k.motion.end() >= t && firstConflict(stand, k.motion, t, k.motion.end(), -kMargin))
        return false;
    return true;
  }

  /// Every robot brakes from x at time t (robots at rest hold) until all are at rest, each
  /// step checked like an edge. Returns the braking steps per robot, or nullopt when a step
  /// is invalid or braking takes longer than kMaxBrakeSteps. Rounding residue of the rest
  /// components (exact zeros in real arithmetic) is snapped to zero, far inside the
  /// checker's dynamics tolerance, so that the last state can be held exactly.
  std::optional<std::vector<Trajectory>> brake(std::vector<Vec> x, double t) const {
    std::vector<Trajectory> tails(size());
    for (size_t i = 0; i < size(); ++i)
      tails[i].states = {x[i]};
    for (int n = 0;; ++n) {
      bool rest = true;
      for (size_t i = 0; i < size(); ++i)
        rest = rest && model(i).holdControl(x[i]).has_value();
      if (rest)
        return tails;
      if (n == kMaxBrakeSteps)
        return std::nullopt;
      std::vector<Vec> y(size());
      for (size_t i = 0; i < size(); ++i) {
        const Model &m = model(i);
        const std::optional<Vec> hold = m.holdControl(x[i]);
        tails[i].push(m, hold ? *hold : *m.brakeControl(x[i], kDt), kDt);
        for (int k : m.restIndices())
          if (std::abs(tails[i].states.back()[k]) < kRestSnap)
            tails[i].states.back()[k] = 0.0;
        y[i] = tails[i].states.back();
      }
      if (!validStep(x, y, t))
        return std::nullopt;
      t += kDt;
      x.swap(y);
    }
  }

  /// The Euler step x -> y starting at time t, exactly as the checker tests it.
  bool validStep(const std::vector<Vec> &x, const std::vector<Vec> &y, double t) const {
    const Environment &env = *pb->env;
    std::vector<Eigen::Vector3d> p(size()), q(size());
    for (size_t i = 0; i < size(); ++i) {
      const Model &m = model(i);
      const double r = pb->robots[i].radius;
      if (!m.withinBounds(y[i]))
        return false;
      p[i] = m.position(x[i]);
      q[i] = m.position(y[i]);
      if (!env.inside(q[i]) || hitsObstacle(env, pb->robots[i], x[i], y[i]))
        return false;
      if (!pb->keepOuts.empty()) {
        Motion piece;
        piece.pos = {p[i], q[i]};
        piece.times = {t, t + kDt};
        piece.radius = r;
        for (const auto &k : pb->keepOuts)
          if (firstConflict(piece, k, t, t + kDt, -kMargin))
            return false;
      }
      for (const auto &k : pb->boundedKeepOuts) {
        if (!applies(k, i) || k.motion.end() < t || k.motion.start() > t + kDt)
          continue;
        Motion piece;
        piece.pos = {p[i], q[i]};
        piece.times = {t, t + kDt};
        piece.radius = r;
        if (firstConflict(piece, k.motion, std::max(t, k.motion.start()), std::min(t + kDt, k.motion.end()), -kMargin))
          return false;
      }
    }
    for (size_t i = 0; i < size(); ++i)
      for (size_t j = i + 1; j < size(); ++j) {
        const double lim = pb->robots[i].radius + pb->robots[j].radius + kMargin;
        if (closestApproach(p[j] - p[i], q[j] - q[i], lim).firstBelow >= 0)
          return false;
      }
    return true;
  }
};

/// Samples in two modes. Mostly uniform, but each robot's part is its goal with probability
/// kRobotGoalBias, independently per robot: the tree grows towards configurations where some
/// robots have arrived while others still manoeuvre (a joint goal bias alone almost never
/// samples those). With probability kNearGoalMode every robot's part is its goal or a state
/// near it: this fills the joint goal's neighbourhood with other headings and offsets, from
/// which a nonholonomic robot corrects a sideways offset that steering straight at the goal
/// cannot, while the others stay where they are.
class GoalBiasedSampler : public ob::RealVectorStateSampler {
public:
  GoalBiasedSampler(const ob::StateSpace *s, const Layout &l, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(s), l_(l) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State *state) override {
    ob::RealVectorStateSampler::sampleUniform(state);
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const auto &b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    const bool nearMode = rng_.uniform01() < kNearGoalMode;
    for (size_t i = 0; i < l_.size(); ++i) {
      const bool goal = rng_.uniform01() < (nearMode ? 0.5 : kRobotGoalBias);
      if (!goal && !nearMode)
        continue;
      const Vec &g = l_.pb->robots[i].goal;
      for (int k = 0; k < l_.model(i).stateDim(); ++k) {
        const size_t j = static_cast<size_t>(l_.xOff[i] + k);
        v[j] = goal ? g[k] : std::clamp(g[k] + rng_.uniformReal(-kNearGoal, kNearGoal), b.low[j], b.high[j]);
      }
    }
  }

private:
  const Layout &l_;
};

/// Exact nearest neighbour for the RRT: a balanced kd-tree over the older nodes, rebuilt as
/// the tree grows, plus a scan over the newest. Angles enter as points on the unit circle
/// (chord instead of arc length: the same for small differences, and Euclidean, so the
/// kd-tree can split on them). OMPL's GNAT is an order of magnitude slower in these joint
/// spaces. Ties go to the oldest node: deterministic.
template <class T> class KdNearest : public ompl::NearestNeighbors<T> {
public:
  explicit KdNearest(const Layout &l) : l_(l) {
    for (int k = 0; k < l.xDim; ++k)
      dim_ += l.angle[static_cast<size_t>(k)] ? 2 : 1;
  }
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    items_.clear();
    coords_.clear();
    perm_.clear();
    split_.clear();
  }
  void add(const T &m) override {
    items_.push_back(m);
    coords_.resize(coords_.size() + dim_);
    load(m, &coords_[coords_.size() - dim_]);
    const size_t tail = items_.size() - perm_.size();
    if (tail > std::max<size_t>(512, 8 * static_cast<size_t>(std::sqrt(items_.size()))))
      rebuild();
  }
  bool remove(const T &m) override {
    const auto it = std::find(items_.begin(), items_.end(), m);
    if (it == items_.end())
      return false;
    const auto k = it - items_.begin();
    items_.erase(it);
    coords_.erase(coords_.begin() + k * static_cast<long>(dim_), coords_.begin() + (k + 1) * static_cast<long>(dim_));
    perm_.clear();
    split_.clear();
    return true;
  }
  T nearest(const T &m) const override {
    std::vector<double> q(dim_);
    load(m, q.data());
    Best b;
    search(q.data(), 0, perm_.size(), b);
    for (size_t n = perm_.size(); n < items_.size(); ++n)
      consider(q.data(), n, b);
    return items_[b.index];
  }
  void nearestK(const T &m, std::size_t k, std::vector<T> &nbh) const override {
    nbh.clear();
    for (const auto &[d, n] : sorted(m))
      if (nbh.size() < k)
        nbh.push_back(items_[n]);
  }
  void nearestR(const T &m, double radius, std::vector<T> &nbh) const override {
    nbh.clear();
    for (const auto &[d, n] : sorted(m))
      if (d <= radius * radius)
        nbh.push_back(items_[n]);
  }
  std::size_t size() const override { return items_.size(); }
  void list(std::vector<T> &data) const override { data = items_; }

private:
  struct Best {
    double d = kInf;
    size_t index = 0;
  };
  const double *at(size_t n) const { return &coords_[n * dim_]; }
  /// The embedded state (time left out).
  void load(const T &m, double *out) const {
    const double *v = m->state->template as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < l_.xDim; ++k)
      if (l_.angle[static_cast<size_t>(k)]) {
        *out++ = std::cos(v[k]);
        *out++ = std::sin(v[k]);
      } else {
        *out++ = v[k];
      }
  }
  /// Squared distance, or anything >= bound once the partial sum reaches it.
  double squared(const double *x, const double *y, double bound) const {
    double s = 0.0;
    for (size_t k = 0; k < dim_ && s < bound; ++k)
      s += (x[k] - y[k]) * (x[k] - y[k]);
    return s;
  }
  void consider(const double *q, size_t n, Best &b) const {
    const double d = squared(q, at(n), b.d);
    if (d < b.d || (d == b.d && n < b.index))
      b = {d, n};
  }
  /// perm_[lo, hi) is a subtree: its median perm_[mid] splits on split_[mid].
  void search(const double *q, size_t lo, size_t hi, Best &b) const {
    if (hi - lo <= 8) {
      for (size_t k = lo; k < hi; ++k)
        consider(q, perm_[k], b);
      return;
    }
    const size_t mid = lo + (hi - lo) / 2, n = perm_[mid];
    consider(q, n, b);
    const double diff = q[split_[mid]] - at(n)[split_[mid]];
    if (diff < 0) {
      search(q, lo, mid, b);
      if (diff * diff <= b.d)
        search(q, mid + 1, hi, b);
    } else {
      search(q, mid + 1, hi, b);
      if (diff * diff <= b.d)
        search(q, lo, mid, b);
    }
  }
  void rebuild() {
    perm_.resize(items_.size());
    split_.assign(items_.size(), 0);
    for (size_t n = 0; n < perm_.size(); ++n)
      perm_[n] = n;
    build(0, perm_.size());
  }
  void build(size_t lo, size_t hi) {
    if (hi - lo <= 8)
      return;
    // Split on the component of widest spread.
    size_t dim = 0;
    double spread = -1.0;
    for (size_t k = 0; k < dim_; ++k) {
      double a = kInf, z = -kInf;
      for (size_t i = lo; i < hi; ++i) {
        a = std::min(a, at(perm_[i])[k]);
        z = std::max(z, at(perm_[i])[k]);
      }
      if (z - a > spread) {
        spread = z - a;
        dim = k;
      }
    }
    const size_t mid = lo + (hi - lo) / 2;
    std::nth_element(perm_.begin() + static_cast<long>(lo), perm_.begin() + static_cast<long>(mid),
                     perm_.begin() + static_cast<long>(hi), [&](size_t a, size_t b) {
                       const double x = at(a)[dim], y = at(b)[dim];
                       return x < y || (x == y && a < b);
                     });
    split_[mid] = dim;
    build(lo, mid);
    build(mid + 1, hi);
  }
  std::vector<std::pair<double, size_t>> sorted(const T &m) const {
    std::vector<double> q(dim_);
    load(m, q.data());
    std::vector<std::pair<double, size_t>> out;
    for (size_t n = 0; n < items_.size(); ++n)
      out.emplace_back(squared(q.data(), at(n), kInf), n);
    std::sort(out.begin(), out.end());
    return out;
  }

  const Layout &l_;
  size_t dim_ = 0; ///< embedded dimension
  std::vector<T> items_;
  std::vector<double> coords_;
  std::vector<size_t> perm_;  ///< kd-tree over the first perm_.size() items
  std::vector<size_t> split_; ///< split component per median position
};

class SeededRrt : public oc::RRT {
public:
  SeededRrt(const oc::SpaceInformationPtr &si, const Layout &l, std::uint_fast32_t seed) : oc::RRT(si) {
    rng_.setLocalSeed(seed);
    nn_ = std::make_shared<KdNearest<Motion *>>(l);
  }
  size_t treeSize() const { return nn_ ? nn_->size() : 0; }
  /// fn(motion, parent, control values, steps) for the tree's motions from
  /// index `from` on, in the order they were added (the root first, with parent nullptr).
  template <class Fn> void visit(size_t from, Fn &&fn) const {
    std::vector<Motion *> all;
    nn_->list(all);
    for (size_t k = from; k < all.size(); ++k)
      fn(static_cast<const void *>(all[k]), static_cast<const void *>(all[k]->parent),
         all[k]->control->as<oc::RealVectorControlSpace::ControlType>()->values, all[k]->steps);
  }
};

/// Euler steps of 0.1 s; a step that the checker would reject leaves a NaN time, which the
/// validity checker refuses, so propagateWhileValid stops exactly there.
class EulerPropagator : public oc::StatePropagator {
public:
  EulerPropagator(const oc::SpaceInformationPtr &si, const Layout &l) : oc::StatePropagator(si), l_(l) {}
  void propagate(const ob::State *from, const oc::Control *u, double duration, ob::State *to) const override {
    const double *xv = from->as<ob::RealVectorStateSpace::StateType>()->values;
    const double *uv = u->as<oc::RealVectorControlSpace::ControlType>()->values;
    double *yv = to->as<ob::RealVectorStateSpace::StateType>()->values;
    std::vector<Vec> x(l_.size()), y(l_.size());
    for (size_t i = 0; i < l_.size(); ++i)
      x[i] = l_.state(xv, i);
    double t = xv[l_.timeIndex()];
    bool ok = !std::isnan(t);
    for (long n = std::max(1L, std::lround(duration / kDt)); n > 0 && ok; --n) {
      for (size_t i = 0; i < l_.size(); ++i)
        y[i] = l_.model(i).step(x[i], l_.control(uv, i), kDt);
      ok = l_.validStep(x, y, t);
      t += kDt;
      x.swap(y);
    }
    for (size_t i = 0; i < l_.size(); ++i)
      Eigen::Map<Vec>(yv + l_.xOff[i], x[i].size()) = x[i];
    yv[l_.timeIndex()] = ok ? t : std::numeric_limits<double>::quiet_NaN();
  }

private:
  const Layout &l_;
};

/// Every robot within its goal tolerance; with goalMustStayFree, also free of keep-outs there from now on.
class JointGoal : public ob::GoalSampleableRegion {
public:
  JointGoal(const ob::SpaceInformationPtr &si, const Layout &l) : ob::GoalSampleableRegion(si), l_(l) {
    threshold_ = 0.0;
  }
  double distanceGoal(const ob::State *s) const override {
    const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    double d = 0.0;
    for (size_t i = 0; i < l_.size(); ++i) {
      const RobotQuery &q = l_.pb->robots[i];
      d += std::max(0.0, q.model->distance(l_.state(v, i), q.goal) - q.goalTolerance);
    }
    return d;
  }
  bool isSatisfied(const ob::State *s, double *dist) const override {
    const double d = distanceGoal(s);
    if (dist)
      *dist = d;
    if (d > 0.0)
      return false;
    const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    std::vector<Vec> x(l_.size());
    for (size_t i = 0; i < l_.size(); ++i)
      x[i] = l_.state(v, i);
    double t = v[l_.timeIndex()];
    if (l_.brakes) {
      const auto tails = l_.brake(x, t);
      if (!tails)
        return false;
      for (size_t i = 0; i < l_.size(); ++i) {
        const RobotQuery &q = l_.pb->robots[i];
        x[i] = (*tails)[i].states.back();
        if (!(q.model->distance(x[i], q.goal) <= q.goalTolerance))
          return false;
      }
      t += (*tails)[0].duration();
    }
    if (!l_.pb->goalMustStayFree || (l_.pb->keepOuts.empty() && l_.pb->boundedKeepOuts.empty()))
      return true;
    for (size_t i = 0; i < l_.size(); ++i) {
      const RobotQuery &q = l_.pb->robots[i];
      if (!l_.freeFrom(i, q.model->position(x[i]), q.radius, t))
        return false;
    }
    return true;
  }
  bool isSatisfied(const ob::State *s) const override { return isSatisfied(s, nullptr); }
  void sampleGoal(ob::State *s) const override {
    double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < l_.size(); ++i)
      Eigen::Map<Vec>(v + l_.xOff[i], l_.model(i).stateDim()) = l_.pb->robots[i].goal;
    v[l_.timeIndex()] = l_.pb->t0;
  }
  unsigned int maxSampleCount() const override { return 1; }

private:
  const Layout &l_;
};

/// Per robot, the best of kCandidates uniform controls and the hold control towards the
/// target, for the number of steps (1..10) at which the robots together come closest;
/// then propagated while valid, as OMPL's SimpleDirectedControlSampler does.
class PerRobotDirectedSampler : public oc::DirectedControlSampler {
public:
  PerRobotDirectedSampler(const oc::SpaceInformation *si, const Layout &l, std::uint_fast32_t seed, int *calls)
      : oc::DirectedControlSampler(si), l_(l), calls_(calls) {
    rng_.setLocalSeed(seed);
  }
  unsigned int sampleTo(oc::Control *c, const ob::State *source, ob::State *dest) override {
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
      auto tryControl = [&](const Vec &u) {
        Vec x = x0;
        for (int d = 1; d <= hi; ++d) {
          x = m.step(x, u, kDt);
          // The first candidate is always kept, so that every d has a control.
          if (const double e = m.difference(x, target).squaredNorm();
              d >= lo && (e < best[i][d] || bestU[i][d].size() == 0)) {
            best[i][d] = e;
            bestU[i][d] = u;
          }
        }
      };
      if (auto hold = m.holdControl(x0))
        tryControl(*hold);
      Vec u(m.controlDim());
      for (int n = 0; n < kCandidates; ++n) {
        for (Eigen::Index k = 0; k < u.size(); ++k)
          u[k] = rng_.uniformReal(m.controlLower()[k], m.controlUpper()[k]);
        tryControl(u);
      }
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
      Eigen::Map<Vec>(uv + l_.uOff[i], l_.model(i).controlDim()) = bestU[i][static_cast<size_t>(steps)];
    return si_->propagateWhileValid(source, c, steps, dest);
  }
  unsigned int sampleTo(oc::Control *c, const oc::Control *, const ob::State *source, ob::State *dest) override {
    return sampleTo(c, source, dest);
  }

private:
  const Layout &l_;
  ompl::RNG rng_;
  int *calls_;
};

bool validStart(const Layout &l) {
  const KinoRrtProblem &p = *l.pb;
  std::vector<Vec> x;
  for (const auto &q : p.robots)
    x.push_back(q.start);
  for (size_t i = 0; i < l.size(); ++i) {
    const Eigen::Vector3d s = p.robots[i].model->position(x[i]);
    if (!p.env->inside(s) || hitsObstacle(*p.env, p.robots[i], x[i], x[i]))
      return false;
  }
  // A zero-length step at the start: pairwise and keep-out clearance at t0.
  for (size_t i = 0; i < l.size(); ++i)
    for (size_t j = i + 1; j < l.size(); ++j)
      if ((l.model(i).position(x[i]) - l.model(j).position(x[j])).norm() <
          p.robots[i].radius + p.robots[j].radius + kMargin)
        return false;
  for (size_t i = 0; i < l.size(); ++i) {
    Motion here;
    here.pos = {l.model(i).position(x[i])};
    here.times = {p.t0};
    here.radius = p.robots[i].radius;
    for (const auto &k : p.keepOuts)
      if (firstConflict(here, k, p.t0, p.t0, -kMargin))
        return false;
    for (const auto &k : p.boundedKeepOuts)
      if (l.applies(k, i) && k.motion.start() <= p.t0 && p.t0 <= k.motion.end() &&
          firstConflict(here, k.motion, p.t0, p.t0, -kMargin))
        return false;
  }
  return true;
}

/// With goalMustStayFree, a keep-out that ends (and so stays forever) closer to a robot's goal
/// region than the two footprints allow makes the goal unreachable: no need to search.
bool goalBlockedForever(const Layout &l) {
  const KinoRrtProblem &p = *l.pb;
  if (!p.goalMustStayFree)
    return false;
  for (const auto &q : p.robots)
    for (const auto &k : p.keepOuts)
      if ((k.pos.back() - q.model->position(q.goal)).norm() + q.goalTolerance < q.radius + k.radius)
        return true;
  return false;
}

/// Replay the path's controls with Model::step from the starts: the same arithmetic as the
/// propagator, so the states agree bit for bit.
std::vector<Trajectory> replay(const Layout &l, oc::PathControl &path) {
  std::vector<Trajectory> trajs(l.size());
  for (size_t i = 0; i < l.size(); ++i)
    trajs[i].states = {l.pb->robots[i].start};
  const auto &controls = path.getControls();
  const auto &durations = path.getControlDurations();
  for (size_t c = 0; c < controls.size(); ++c) {
    const double *uv = controls[c]->as<oc::RealVectorControlSpace::ControlType>()->values;
    for (long n = std::lround(durations[c] / kDt); n > 0; --n)
      for (size_t i = 0; i < l.size(); ++i)
        trajs[i].push(l.model(i), l.control(uv, i), kDt);
  }
  return trajs;
}

/// With restAtEnd, the braking steps the goal test accepted, appended (the same
/// arithmetic from the same states, so the same steps).
void addBrakingTails(const Layout &l, std::vector<Trajectory> &trajs) {
  if (!l.brakes)
    return;
  std::vector<Vec> ends;
  for (const auto &t : trajs)
    ends.push_back(t.states.back());
  const auto tails = l.brake(ends, l.pb->t0 + trajs.front().duration());
  if (!tails)
    return; // cannot happen after the goal test; accepted() then refuses the ends
  for (size_t i = 0; i < trajs.size(); ++i)
    trajs[i].append((*tails)[i]);
}

bool accepted(const Layout &l, const std::vector<Trajectory> &trajs) {
  const KinoRrtProblem &p = *l.pb;
  std::vector<Motion> motions;
  for (size_t i = 0; i < l.size(); ++i) {
    const int ri = static_cast<int>(i);
    if (!checkTrajectory(*p.env, p.robots[i], trajs[i], ri, p.t0).empty())
      return false;
    if (l.brakes && !l.model(i).holdControl(trajs[i].states.back()))
      return false;
    motions.push_back(motionOf(l.model(i), trajs[i], p.robots[i].radius, p.t0));
    const double until = p.goalMustStayFree ? std::numeric_limits<double>::max() : motions.back().end();
    for (const auto &k : p.keepOuts)
      if (firstConflict(motions.back(), k, p.t0, until))
        return false;
    for (const auto &k : p.boundedKeepOuts) {
      const double from = std::max(p.t0, k.motion.start()), to = std::min(until, k.motion.end());
      if (l.applies(k, i) && from <= to && firstConflict(motions.back(), k.motion, from, to))
        return false;
    }
  }
  return !firstConflict(motions);
}

/// The OMPL objects of one RRT run over a problem (which must outlive it): state and
/// control spaces, propagator, samplers, goal and planner, set up as the header describes.
/// Held by pointer: the callbacks refer to its members.
struct RrtSetup {
  explicit RrtSetup(const KinoRrtProblem &problem) : layout(problem) {
    const Environment &env = *problem.env;
    space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(layout.xDim + 1));
    ob::RealVectorBounds xb(static_cast<unsigned>(layout.xDim + 1));
    for (size_t i = 0; i < layout.size(); ++i) {
      const Model &m = layout.model(i);
      for (int k = 0; k < m.stateDim(); ++k) {
        const int j = layout.xOff[i] + k;
        double lo = m.stateLower()[k], hi = m.stateUpper()[k];
        if (k < m.workspaceDim()) {
          lo = std::max(lo, env.min[k]);
          hi = std::min(hi, env.max[k]);
        } else if (layout.angle[static_cast<size_t>(j)]) {
          lo = std::max(lo, -std::numbers::pi);
          hi = std::min(hi, std::numbers::pi);
        }
        xb.setLow(j, std::isfinite(lo) ? lo : -1.0);
        xb.setHigh(j, std::isfinite(hi) ? hi : 1.0);
      }
    }
    xb.setLow(layout.timeIndex(), problem.t0);
    xb.setHigh(layout.timeIndex(), problem.t0 + 1.0);
    space->setBounds(xb);
    space->setStateSamplerAllocator([this, seed = problem.seed](const ob::StateSpace *s) -> ob::StateSamplerPtr {
      return std::make_shared<GoalBiasedSampler>(s, layout, mixSeed(seed, 1));
    });

    auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, static_cast<unsigned>(layout.uDim));
    ob::RealVectorBounds ub(static_cast<unsigned>(layout.uDim));
    for (size_t i = 0; i < layout.size(); ++i) {
      const Model &m = layout.model(i);
      for (int k = 0; k < m.controlDim(); ++k) {
        ub.setLow(layout.uOff[i] + k, m.controlLower()[k]);
        ub.setHigh(layout.uOff[i] + k, m.controlUpper()[k]);
      }
    }
    cspace->setBounds(ub);

    si = std::make_shared<oc::SpaceInformation>(space, cspace);
    const int timeIndex = layout.timeIndex();
    si->setStateValidityChecker([timeIndex](const ob::State *s) {
      return !std::isnan(s->as<ob::RealVectorStateSpace::StateType>()->values[timeIndex]);
    });
    si->setStatePropagator(std::make_shared<EulerPropagator>(si, layout));
    si->setPropagationStepSize(kDt);
    si->setMinMaxControlDuration(1, 10);
    si->setDirectedControlSamplerAllocator([this, seed = problem.seed](const oc::SpaceInformation *s) {
      return std::make_shared<PerRobotDirectedSampler>(s, layout, mixSeed(seed, 2), &calls);
    });
    si->setup();

    pdef = std::make_shared<ob::ProblemDefinition>(si);
    start = std::make_unique<ob::ScopedState<>>(space);
    double *sv = (*start)->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < layout.size(); ++i)
      Eigen::Map<Vec>(sv + layout.xOff[i], layout.model(i).stateDim()) = problem.robots[i].start;
    sv[timeIndex] = problem.t0;
    pdef->addStartState(*start);
    pdef->setGoal(std::make_shared<JointGoal>(si, layout));

    rrt = std::make_shared<SeededRrt>(si, layout, mixSeed(problem.seed, 3));
    rrt->setGoalBias(kGoalBias);
    rrt->setProblemDefinition(pdef);
    rrt->setup();
  }

  Layout layout;
  int calls = 0; ///< extensions (directed-sampler calls)
  std::shared_ptr<ob::RealVectorStateSpace> space;
  oc::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  std::unique_ptr<ob::ScopedState<>> start;
  std::shared_ptr<SeededRrt> rrt;
};

void quietOmpl() {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

} // namespace

KinoRrtResult planKinoRrt(const KinoRrtProblem &problem) {
  const Stopwatch clock;
  KinoRrtResult res;
  quietOmpl();
  const Layout layout(problem);
  if (problem.robots.empty() || !validStart(layout) || goalBlockedForever(layout)) {
    res.seconds = clock.seconds();
    return res;
  }
  const auto setup = std::make_unique<RrtSetup>(problem);

  // Already there: no motion at all.
  if (setup->pdef->getGoal()->isSatisfied(setup->start->get())) {
    for (const auto &q : problem.robots)
      res.trajs.push_back(Trajectory{{q.start}, {}, {}});
    addBrakingTails(layout, res.trajs);
    res.success = accepted(layout, res.trajs);
    res.seconds = clock.seconds();
    return res;
  }

  const RrtSetup &s = *setup;
  setup->rrt->solve(ob::PlannerTerminationCondition([&problem, &s] {
    return problem.deadline.expired() || (problem.maxIterations > 0 && s.calls >= problem.maxIterations);
  }));
  res.iterations = setup->calls;
  if (setup->pdef->hasExactSolution()) {
    res.trajs = replay(layout, *setup->pdef->getSolutionPath()->as<oc::PathControl>());
    addBrakingTails(layout, res.trajs);
    res.success = accepted(layout, res.trajs);
    if (!res.success)
      res.trajs.clear();
  }
  res.seconds = clock.seconds();
  return res;
}

struct KinoRrtTree::Impl {
  explicit Impl(const KinoRrtProblem &p) : problem(p) {
    if (problem.robots.size() != 1 || !problem.keepOuts.empty() || !problem.boundedKeepOuts.empty())
      throw std::invalid_argument("KinoRrtTree: one robot and no keep-outs");
    quietOmpl();
    setup = std::make_unique<RrtSetup>(problem);
  }
  KinoRrtProblem problem;
  std::unique_ptr<RrtSetup> setup;
  int goals = 0;
  size_t exported = 0;                         ///< tree motions already handed out by takeNewEdges
  std::unordered_map<const void *, int> index; ///< OMPL motion -> node index
  std::vector<Vec> states;                     ///< per node
};

KinoRrtTree::KinoRrtTree(const KinoRrtProblem &problem) : impl_(std::make_unique<Impl>(problem)) {
  impl_->states.push_back(problem.robots.front().start);
}

KinoRrtTree::~KinoRrtTree() = default;

int KinoRrtTree::grow(int extensions, const Deadline &deadline) {
  RrtSetup &s = *impl_->setup;
  const int target = s.calls + extensions;
  int found = 0;
  // control::RRT returns at each goal it reaches; the tree stays, so go on until the count.
  while (s.calls < target && !deadline.expired()) {
    const auto status = s.rrt->solve(
        ob::PlannerTerminationCondition([&s, &deadline, target] { return s.calls >= target || deadline.expired(); }));
    s.pdef->clearSolutionPaths();
    if (status == ob::PlannerStatus::EXACT_SOLUTION)
      ++found;
    else if (status != ob::PlannerStatus::APPROXIMATE_SOLUTION && status != ob::PlannerStatus::TIMEOUT)
      break; // invalid start: nothing to grow
  }
  impl_->goals += found;
  return found;
}

size_t KinoRrtTree::size() const { return std::max<size_t>(1, impl_->setup->rrt->treeSize()); }
int KinoRrtTree::goalNodes() const { return impl_->goals; }
int KinoRrtTree::extensions() const { return impl_->setup->calls; }
const Vec &KinoRrtTree::state(int node) const { return impl_->states[static_cast<size_t>(node)]; }

std::vector<KinoRrtTree::Edge> KinoRrtTree::takeNewEdges() {
  Impl &m = *impl_;
  const Layout &l = m.setup->layout;
  const Model &model = l.model(0);
  std::vector<Edge> out;
  m.setup->rrt->visit(m.exported, [&](const void *motion, const void *parent, const double *control, unsigned steps) {
    if (!parent) { // the root
      m.index[motion] = 0;
      return;
    }
    Edge e;
    e.parent = m.index.at(parent);
    e.node = static_cast<int>(m.states.size());
    e.motion.states = {m.states[static_cast<size_t>(e.parent)]};
    const Vec u = l.control(control, 0);
    for (unsigned n = 0; n < steps; ++n)
      e.motion.push(model, u, kDt);
    m.index[motion] = e.node;
    m.states.push_back(e.motion.states.back());
    out.push_back(std::move(e));
  });
  m.exported = m.setup->rrt->treeSize();
  return out;
}

} // namespace karc
