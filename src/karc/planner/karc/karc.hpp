// K-ARC: Kinodynamic Adaptive Robot Coordination (M. Qin, I. Solis, J. Motes, M. Morales
// and N. M. Amato, "K-ARC: Adaptive Robot Coordination for Multi-Robot Kinodynamic
// Planning"), Algorithms 1 and 2; docs/karc.md describes it as built.
#pragma once

#include "karc/planner/karc/params.hpp"
#include "karc/planner/planner.hpp"

#include <memory>

namespace karc {

std::unique_ptr<Planner> makeKarcPlanner(const KarcParams &params = {});

} // namespace karc
