// Solution files: the db-CBS result format plus per-step durations (docs/formats.md).
#pragma once

#include "karc/io/instance.hpp"

#include <string>
#include <vector>

namespace karc {

/// One robot's motion: T+1 states, T controls, each held for its duration.
struct Trajectory {
  std::vector<Vec> states;
  std::vector<Vec> actions;
  std::vector<double> durations;

  size_t steps() const { return actions.size(); }
  double duration() const;
  /// Append one Euler step of `model` from the last state.
  void push(const Model &model, const Vec &u, double dt);
  /// Continue with `more`, which starts where this one ends (its first state is dropped);
  /// an empty trajectory becomes `more`.
  void append(const Trajectory &more);
};

struct Solution {
  std::string planner;
  bool solved = false;
  double cost = 0.0;     ///< sum of trajectory durations
  double makespan = 0.0; ///< longest trajectory duration
  std::vector<Trajectory> result;

  /// Recompute cost and makespan from the trajectories.
  void updateCost();
};

/// Read a solution; with an instance, also check it has one entry per robot of the right dimensions.
Solution loadSolution(const std::string &path, const Instance *inst = nullptr);
Solution parseSolution(const std::string &yaml, const std::string &source, const Instance *inst = nullptr);
std::string solutionToYaml(const Solution &sol);
/// Write whole or not at all.
void saveSolution(const Solution &sol, const std::string &path);

} // namespace karc
