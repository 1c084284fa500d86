// Kinodynamic RRT (LaValle & Kuffner 2001) on OMPL's control module (control::RRT with its
// own seeded RNGs). The state is every robot's model state plus the absolute time; a tree
// edge holds one control (or, for a quadrotor, a feedback law: feedback.hpp) for 1..10
// Euler steps of exactly 0.1 s, and every step is checked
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

#include "karc/engine/kinorrt/kd_nearest.hpp"
#include "karc/engine/kinorrt/layout.hpp"
#include "karc/engine/kinorrt/propagation.hpp"
#include "karc/engine/kinorrt/samplers.hpp"
#include "karc/util/seed.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace karc {

namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;
using kinorrt::accepted;
using kinorrt::addBrakingTails;
using kinorrt::EulerPropagator;
using kinorrt::GoalBiasedSampler;
using kinorrt::goalBlockedForever;
using kinorrt::JointGoal;
using kinorrt::KdNearest;
using kinorrt::kDt;
using kinorrt::Layout;
using kinorrt::PerRobotDirectedSampler;
using kinorrt::validStart;

constexpr double kGoalBias = 0.05; ///< all robots' goals at once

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
        trajs[i].push(l.model(i), l.control(uv, i, trajs[i].states.back()), kDt);
  }
  return trajs;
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
      // The feedback flag and rest state (never sampled: the directed sampler sets them).
      for (int k = m.controlDim(); k < layout.controlBlock(i); ++k) {
        ub.setLow(layout.uOff[i] + k, -1.0);
        ub.setHigh(layout.uOff[i] + k, 1.0);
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
    for (unsigned n = 0; n < steps; ++n)
      e.motion.push(model, l.control(control, 0, e.motion.states.back()), kDt);
    m.index[motion] = e.node;
    m.states.push_back(e.motion.states.back());
    out.push_back(std::move(e));
  });
  m.exported = m.setup->rrt->treeSize();
  return out;
}

} // namespace karc
