// A robot's motion and a multi-robot solution: the types every planner, engine, checker and
// serialiser shares (io/solution.hpp reads and writes them, check/ judges them).
#pragma once

#include "karc/model/model.hpp"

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
  /// Steps [from, to): states from..to, the controls and durations between them;
  /// from <= to <= steps().
  Trajectory slice(size_t from, size_t to) const;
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

} // namespace karc
