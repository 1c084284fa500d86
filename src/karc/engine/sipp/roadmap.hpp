// Kinodynamic roadmaps for Safe-Interval Path Planning (Phillips & Likhachev, ICRA 2011):
// vertices are robot states, edges are Euler-integrated motions between them (their
// controls, step durations and resulting states), so that a path in the roadmap is a
// trajectory the checker accepts. Two builders: one from given states and motions, and a
// state lattice of motion primitives for the first-order unicycle (Pivtoraiko & Kelly's
// state lattices, with headings on the eight compass directions of the grid).
#pragma once

#include "karc/check/checker.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/io/solution.hpp"

#include <deque>
#include <vector>

namespace karc {

/// An edge's Euler-integrated end state may miss its target vertex by this much
/// (Model::distance); trajectories built from edges therefore satisfy the Euler equation
/// exactly inside each edge and to within this tolerance at the vertices between edges.
inline constexpr double kRoadmapTolerance = 1e-6;

struct RoadmapEdge {
  int from = -1, to = -1;
  /// motion.states.front() is vertex `from` bit for bit; motion.states.back() is within
  /// kRoadmapTolerance of vertex `to`.
  Trajectory motion;
  double duration = 0.0;      ///< motion.duration()
  Eigen::AlignedBox3d bounds; ///< of the footprint centre over the motion
};

class Roadmap {
public:
  explicit Roadmap(const Model &model) : model_(&model) {}

  const Model &model() const { return *model_; }
  int addVertex(const Vec &x);
  /// Add a motion from vertex `from` to vertex `to`. Throws std::invalid_argument unless it
  /// starts at vertex `from` bit for bit, every step is Model::step bit for bit with a
  /// duration in (0, kMaxStepDuration], and it ends within kRoadmapTolerance of vertex `to`.
  int addEdge(int from, int to, Trajectory motion);

  size_t numVertices() const { return vertices_.size(); }
  size_t numEdges() const { return edges_.size(); }
  const Vec &vertex(int v) const { return vertices_[static_cast<size_t>(v)]; }
  const RoadmapEdge &edge(int e) const { return edges_[static_cast<size_t>(e)]; }
  /// Edges leaving v, in insertion order.
  const std::vector<int> &outEdges(int v) const { return out_[static_cast<size_t>(v)]; }

private:
  const Model *model_;
  std::vector<Vec> vertices_;
  std::deque<RoadmapEdge> edges_; // never relocated: edges are large
  std::vector<std::vector<int>> out_;
};

/// The states of holding each control for its duration from x0 (Model::step).
Trajectory integrateControls(const Model &model, const Vec &x0, const std::vector<Vec> &controls,
                             const std::vector<double> &durations);

/// Whether a trajectory stays in the workspace (footprint centre at every state) and clear
/// of obstacles along every straight Euler motion: the checker's tests, without dynamics.
bool motionIsFree(const Environment &env, const Model &model, double radius, const Trajectory &motion);

struct RoadmapMotion {
  int from = -1, to = -1; ///< indices into the given states
  std::vector<Vec> controls;
  std::vector<double> durations;
};

/// A roadmap of `states` (all of them, in order, as vertices 0..n-1) and those `motions`
/// that are free in `env` for a footprint of `radius` (motionIsFree), integrated from their
/// source state. Motions that do not end at their target state throw as in Roadmap::addEdge.
Roadmap buildRoadmap(const Environment &env, const Model &model, double radius, const std::vector<Vec> &states,
                     const std::vector<RoadmapMotion> &motions);

struct LatticeOptions {
  double cell = 0.25;       ///< grid spacing in metres
  double goalRadius = 0.55; ///< lattice states this close to the goal position get an edge to the goal
};

/// A state lattice for a first-order unicycle (state [x, y, theta], control [v, omega]).
/// The grid has its origin at the start and is turned so that the start heading is one
/// of its eight directions; vertex 0 is the start itself. Primitives from every lattice
/// state: one cell straight forward and backward, left and right arcs turning by 45
/// degrees (to the cells (2, +-1) relative to an axis heading, (1, 2) / (2, 1) relative to a
/// diagonal one), and turns in place by +-45 degrees, each a few Euler steps of at most
/// 0.1 s. Vertices are the lattice states whose footprint is free and whose centre is in
/// the workspace; edges are the primitives that are free (motionIsFree). The goal state
/// is added as a vertex too, reached from lattice states within opt.goalRadius by turning
/// in place, driving straight and turning in place. Uses q.model, q.radius, q.start and
/// q.goal; throws std::invalid_argument for models other than the first-order unicycle.
Roadmap buildUnicycleLattice(const Environment &env, const RobotQuery &q, const LatticeOptions &opt = {});

} // namespace karc
