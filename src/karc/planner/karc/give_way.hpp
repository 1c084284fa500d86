// Giving way: a hierarchy level of K-ARC (karc's own, not the paper's; docs/karc.md,
// "Giving way") for conflicts no robot can solve by changing its speed along its guide,
// such as two robots meeting head-on in a corridor one robot wide. Some members (the
// yielders) first drive to a parking spot off the others' guides and stop there; the
// others (the passers) are planned among the parked robots; then each yielder goes on from
// its parking spot to its goal, waiting there as long as the passers need. Parking spots are found from the workspace
// on a grid: the free place nearest to the yielder's route that is clear of the passers' guides.
#pragma once

#include "karc/planner/karc/hierarchy.hpp"

#include <optional>
#include <string>
#include <vector>

namespace karc {

/// A parking search: a free spot for `robot` off the places it must keep clear of.
struct ParkingQuery {
  const Environment *env = nullptr;
  RobotQuery robot;
  /// Polylines of footprint centres the spot must keep clear of, each by its clearance
  /// (distance from the spot to the polyline): the passers' guides, other parking spots.
  struct Keep {
    std::vector<Eigen::Vector3d> points;
    double clearance = 0.0;
  };
  std::vector<Keep> keep;
  /// Discs the way to the spot must not cross (robots standing where they start).
  std::vector<Eigen::Vector3d> standing;
  std::vector<double> standingRadius;
  double cell = 0.1; ///< grid cell side (m)
  /// The search gives up (nullopt) once this has passed.
  Deadline deadline = Deadline::never();
};

struct Parking {
  Eigen::Vector3d spot = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> toSpot;   ///< grid path from the robot's start to the spot
  std::vector<Eigen::Vector3d> fromSpot; ///< grid path from the spot to the robot's goal
};

/// The spot of least detour (grid path from the start plus grid path on to the goal, the
/// start side around the standing discs), among the free cells (the robot's disc clear of
/// obstacles and inside the workspace) that keep every clearance; ties by distance from
/// the start, then by cell. Planar workspaces only; nullopt when no cell qualifies or the
/// query's deadline passed.
/// Deterministic.
std::optional<Parking> findParking(const ParkingQuery &q);

/// The members of `sp` planned with the members `yielders` (indices into sp.robots, at
/// least one, not all) giving way as described above; `cells` is the parking grid's cell.
/// Every trajectory from its start in its own region, clear of the keep-outs and of the
/// others; nullopt when a parking spot, a parking trajectory, a passer or a yielder's way
/// on fails (`why`, when given, then says which). `optimizations` counts the optimiser runs.
std::optional<std::vector<Trajectory>> giveWay(const Subproblem &sp, const std::vector<size_t> &yielders,
                                               const Deadline &deadline, int &optimizations, std::string *why = nullptr,
                                               double cell = 0.1);

/// The two sides of a group whose members meet head-on: members a and b are opposed when
/// their guides pass closer than the sum of their radii while running in opposite
/// directions (cosine below -1/2); the graph of opposed pairs two-coloured, each component
/// from its lowest index (side 0). Members opposed to nobody are on neither side. Empty
/// when no pair is opposed or the graph has an odd cycle.
std::vector<std::vector<size_t>> opposedSides(const Subproblem &sp);

/// The yielder sets the give-way level tries, in order: the two opposed sides (one side
/// gives way to the other, as in a corridor where two queues meet), then, for groups of up
/// to `maxAll` robots, every other set of at least one member and not all, smallest first,
/// then by index.
std::vector<std::vector<size_t>> yielderSets(const Subproblem &sp, size_t maxAll);

/// The hierarchy level: the yielder sets of yielderSets(sp, params.maxGiveWayGroup), in
/// batches of params.orderBatch in parallel, the first that succeeds by index taken.
std::unique_ptr<SubproblemSolver> makeGiveWayLevel(const KarcParams &params);

} // namespace karc
