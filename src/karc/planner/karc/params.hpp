// Every tunable value of K-ARC in one place: what it means, its range, and what chose it
// (docs/karc.md has the measurements; "set by hand" means no measurement chose it yet).
// Changing any value can change answers; the defaults are what docs/results.md measured.
#pragma once

#include "karc/planner/budget.hpp"

#include <string>
#include <utility>
#include <vector>

namespace karc {

struct KarcParams {
  /// Time limit, reserve and guide-path budget of the run.
  RunBudget budget;

  // --- Alg. 1: segments -------------------------------------------------------------
  /// Target guide length per segment (m) when --segments is not given: m = round(L_max /
  /// segmentLength) in [1, maxSegments]; > 0. 3.5 m: m = 1, 2, 3, 5 on the 16- and
  /// 32-robot open cross (2 seeds, 60 s): 32 robots 15-19 s with m = 1, 12-16 s with m =
  /// 2, 12-18 s with m = 3, 23 s to unsolved with m = 5 (the old 2 m default).
  double segmentLength = 3.5;
  /// Upper bound of the default m; >= 1. Set by hand.
  int maxSegments = 32;
  /// Sub-goal tolerance: min(localToleranceFactor * goal tolerance, maxLocalTolerance)
  /// (state distance). The bound keeps the quadrotors' 0.5 goal tolerance from letting
  /// robots stop 0.75 m short of their sub-goals, into each other's way; 1.5: loose
  /// enough for the optimiser (set by hand).
  double localToleranceFactor = 1.5;
  double maxLocalTolerance = 0.3;
  /// Sub-goals of one segment are at least r_i + r_j + subgoalGap apart (m); >= 0. Set
  /// by hand, like the instances' own start/goal spacing.
  double subgoalGap = 0.1;
  /// ... and at least r_i + r_j + tol + subgoalPathGap from the piece of guide another
  /// robot travels in the same segment (m); >= 0. The timed corridor's margin.
  double subgoalPathGap = 0.05;

  // --- Alg. 1 lines 14-15: one robot over a window --------------------------------------
  /// Wall-clock safety bound (s) of an optimisation of one robot: a window's first try and
  /// its retry together, each fixed-duration re-optimisation, each shortening of an RRT
  /// level's member; > 0. What ends an optimisation is work: at most
  /// OptimizeProblem::maxIterations (300) IPOPT iterations per solve and a bounded number of
  /// solves, so the answer does not depend on timing while this bound is not reached (stats
  /// budgets_reached.optimize counts it). 30 s: the former 5 s was reached by ordinary runs
  /// (a shortening on cluttered cross 16 seed 1, without changing that answer; a car's
  /// 2.6 s shortening on gen_p10_n2_1_hetero on a machine twice as slow, changing it:
  /// docs/karc.md, "Determinism").
  double optimizeBudget = 30.0;
  /// A failed optimisation is retried once with this many times the steps; >= 1. Set by hand.
  int retryStepFactor = 2;
  /// Seconds for the single-robot kinodynamic RRT fallback; > 0. The RRT ends on this clock
  /// when it finds nothing (stats budgets_reached.single_rrt); not reached in the ordinary
  /// runs of docs/karc.md, "Determinism". Set by hand.
  double rrtBudget = 3.0;

  // --- Window timing ------------------------------------------------------------------
  /// A robot that cannot hold is re-optimised to the window's duration D with
  /// ceil(D / 0.1) steps, then stretchRetry times as many; >= 1. Set by hand.
  double stretchRetry = 1.5;

  // --- Alg. 1 line 19: the subproblem's robots ------------------------------------------
  /// Earlier resolutions of a window merge into a new conflict's group when their
  /// conflicts are at most mergeSpan s apart (the same encounter, re-opened); >= 0. 5 s:
  /// the 64-robot open cross (unicycle1, seed 1, 2 threads) went from unsolved in 300 s
  /// (merging whenever a robot is shared) to solved in 78 s.
  double mergeSpan = 5.0;
  /// Robots standing in the group's goal regions join it, up to this group size, in at
  /// most this many rounds; >= 2 and >= 0. Set by hand; before, the 32-robot unicycle2
  /// cross widened its first subproblem to the whole problem at once.
  int maxGroupWithBlockers = 8;
  int maxBlockerRounds = 3;
  /// Once a failed subproblem spans the whole problem, the robots its members run into join
  /// it (before the budgets grow), up to this group size; >= 2. Set by hand: pocket 4's
  /// first conflict (two robots) can be solved only by the whole team of 4, pocket 10's
  /// only by the whole team of 10 (8 left it unsolved).
  int maxGrownGroup = 16;

  // --- Alg. 2: the solver hierarchy's budgets (s; `scale` doubles once the window spans
  // the whole problem) ------------------------------------------------------------------
  /// Group guide of the prioritised level: at most groupGuideIterations * scale
  /// RRT-Connect iterations; > 0. Work, as the RRT levels' extensions: a group guide found
  /// on the quiet machine took at most 4,000 (pocket 10; the paper's scenarios at most
  /// 200, the db-CBS instances measured at most 300), one not found ran to the clock
  /// (64,000-270,000 in the maze). groupGuideBudget * scale seconds is its safety bound;
  /// > 0. Set by hand.
  int groupGuideIterations = 20'000;
  double groupGuideBudget = 0.5;
  /// Prioritised level: prioritizedBudget * (1 + prioritizedPerRobot * k) * scale for k
  /// robots; > 0. A backstop: each optimisation ends at its iteration limit and each
  /// corridor search at its expansion limit first, so answers do not depend on timing.
  /// Set by hand.
  double prioritizedBudget = 15.0;
  double prioritizedPerRobot = 0.5;
  /// Decoupled RRT level: at most decoupledExtensions * scale * k RRT extensions for k
  /// robots, shared by its two orders and their robots; composite RRT level:
  /// compositeExtensions * scale * k; > 0. Work, so that an RRT that finds nothing ends
  /// at the same point on any machine, however busy. 20,000 and 16,000 keep the answers
  /// the former clock budgets (1 s and 2 s per robot) gave on the quiet machine
  /// (docs/karc.md, "Determinism"; 10,000 changed the cluttered cross 16).
  int decoupledExtensions = 20'000;
  int compositeExtensions = 16'000;
  /// Wall-clock safety bounds of the same levels: decoupledPerRobot * scale * k and
  /// compositePerRobot * scale * k seconds; > 0. Three times what the extensions take on
  /// the quiet machine (15-50 us per one-robot extension, 40-100 us per two-robot one),
  /// so that only a machine several times slower reaches them (counted in
  /// budgets_reached).
  double decoupledPerRobot = 3.0;
  double compositePerRobot = 6.0;
  /// Budget multiplier once a subproblem spans the whole problem and fails again; > 1.
  double scaleGrowth = 2.0;

  // --- Alg. 2: priority orders of the prioritised level ---------------------------------
  /// Orders tried in parallel per batch; >= 1. Fixed (not the thread count) so that the
  /// answer does not depend on --threads; 4 with the order listing of docs/karc.md.
  int orderBatch = 4;
  /// Groups of up to maxPermutedGroup robots try every order; larger ones maxOrders
  /// rotations (half of the index order, half of its reverse); >= 1 and >= 2. Set by hand.
  int maxPermutedGroup = 3;
  int maxOrders = 8;

  // --- Alg. 2: the give-way level (give_way.hpp, docs/karc.md "Giving way") -----------------
  /// Groups of up to this many robots try every set of yielders (2^k - 2 sets) after the
  /// two opposed sides; larger groups only the sides; >= 2. Set by hand (pocket 4's group
  /// is the whole team of 4; 2^6 - 2 = 62 sets already take tens of seconds).
  int maxGiveWayGroup = 4;

  // --- Alg. 2: the routes level (engine/optimize/routes.hpp, docs/karc.md "Timed routes") --
  /// Priority orders the level tries (the index order, then the robot that failed raised
  /// to the front); >= 1. 2: maze 10 (unicycle1, seed 1, before the blocked widening) was
  /// solved in 74 s with 2 and in 105 s with 4, with the same answer.
  int routeOrders = 2;
  /// Optimiser steps each piece of a route keeps; >= 8. 200 (optimised to 300): maze 10,
  /// both unicycles, solved in the first order, where pieces of 300 kept without looking
  /// further ahead needed 1-4 orders for the unicycle2 and 150 gained nothing.
  int routePieceSteps = 200;
  /// Longest trip a route may take, in optimiser steps (0.1 s); >= 8. Set by hand: the
  /// maze's longest trips take about 1,600.
  int routeMaxSteps = 3000;
  /// Wall-clock safety bound of the level: routesPerRobot * scale * k seconds for k robots;
  /// > 0. What ends it is work (the corridor search's expansions, the optimiser's
  /// iterations); set by hand, several times what the maze's routes take.
  double routesPerRobot = 5.0;

  // --- After assembly: the slowest robots planned again (PlanOptions::replanSlowest) ------
  /// A robot is planned again when its duration exceeds replanRatio times its guide at top
  /// speed; >= 1. Set by hand (measured effect: docs/results.md, "The slowest first").
  double replanRatio = 1.1;
  /// Passes over the slow robots (a pass that shortens nobody ends them); >= 0. Set by hand.
  int replanPasses = 2;
  /// Robots planned at a time against the same plan; >= 1. Fixed (not the thread count)
  /// so that the answer does not depend on --threads.
  int replanBatch = 4;
  /// A robot already planned again is planned again in a later pass (or at once, after a
  /// change in its batch) only when a robot that passed within this distance (m) of what it
  /// planned has changed since; >= 0. Chosen by benchmark (docs/results.md, "The slowest
  /// first, by need"): 0.25 m lost up to 18% makespan on the open cross 32, 1 m kept the
  /// answers with 13% fewer replans, infinity is the step without this test.
  double replanActiveDistance = 1.0;

  // --- Seeds --------------------------------------------------------------------------
  /// Robot i's RRT fallback for segment e uses seed * rrtSeedSalt + i * robotSeedSalt + e;
  /// subproblem s uses seed * subproblemSeedSalt + s. Any values that keep the seeds of
  /// one run apart; changing them changes answers, not their quality on average.
  unsigned rrtSeedSalt = 31u;
  unsigned robotSeedSalt = 7u;
  unsigned subproblemSeedSalt = 1000003u;

  /// Sub-goal tolerance for an instance goal tolerance.
  double localTolerance(double goalTolerance) const;
  /// Budget of the prioritised level for k robots.
  double prioritizedSeconds(size_t k, double scale) const;
  /// (name, value) of every parameter, in declaration order, for --verbose and the stats.
  std::vector<std::pair<std::string, std::string>> list() const;
};

} // namespace karc
