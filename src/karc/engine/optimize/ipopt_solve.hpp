// One IPOPT solve of the trajectory NLP (optimizer.cpp): the options karc sets and the
// linear solver behind them (KktSolver through IPOPT's MA57 seam, or IPOPT's MUMPS).
#pragma once

#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <string>
#include <vector>

namespace karc::detail {

struct SolveOutcome {
  std::vector<double> z;
  std::string status;
  bool converged = false; ///< IPOPT solved to its tolerance or to the acceptable level
  double objective = 0.0;
  int iterations = 0;
  bool deadlineHit = false;
};

/// Solves the NLP of `setup` from its initial point until converged, failed, or p.deadline.
SolveOutcome solveNlp(NlpSetup setup, const OptimizeProblem &p, LinearSolver solver);

} // namespace karc::detail
