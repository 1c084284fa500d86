// Coordinated guide paths: the K-ARC paper's first design choice (Sec. V, "Design choices",
// 1: "Initial pathfinding"), guides made kinematically conflict-free before the
// kinodynamic stage instead of planned for each robot alone (Alg. 1 line 3), so that
// fewer conflicts reach it. karc does it by prioritised planning at the kinematic level
// (Silver's cooperative pathfinding, the corridor search of corridor.hpp): robot i, in
// index order, is timed along its own guide among the timed guides of the robots before
// it. `karc plan --guides coordinated`; docs/karc.md, "Coordinated guides".
#pragma once

#include "karc/core/guide_path.hpp"
#include "karc/core/instance.hpp"
#include "karc/util/deadline.hpp"

#include <vector>

namespace karc {

/// Re-times every robot's guide (planGuide's, one per robot) in index order: a corridor
/// search (width four radii) along its path among the guides before it, each standing at
/// its last state afterwards, on the guides' clock (kMaxStepDuration a state). A robot the
/// search finds no way for keeps its own guide, and the robots after it keep clear of
/// that one as it is. Deterministic; returns how many guides were re-timed.
int coordinateGuides(const Instance &inst, std::vector<GuidePath> &guides, const Deadline &deadline);

} // namespace karc
