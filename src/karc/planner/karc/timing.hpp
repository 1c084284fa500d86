// The windows' timing (docs/karc.md, "Time: synchronous windows"): below the last
// segment every robot's window trajectory is made to last exactly the window, by holding
// its end state, by braking it to rest and holding, or, where neither works, by
// re-optimising it to the window's duration.
#pragma once

#include "karc/planner/karc/run.hpp"

#include <set>

namespace karc {

/// Pads every robot of `w` to the window's duration D. Returns the robots that could be
/// neither held, braked nor stretched (left as they were): the caller solves them as a
/// subproblem, as the conflict search cannot go on with them.
std::set<int> padWindow(KarcRun &run, Window &w);

/// Hold steps that keep a model holding with control `hold` for `gap` seconds: the
/// fewest steps of at most kMaxStepDuration, all of equal length.
void appendHold(const Model &model, const Vec &hold, double gap, Trajectory &t);

} // namespace karc
