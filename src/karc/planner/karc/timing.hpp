// The windows' timing (docs/karc.md, "Time: synchronous windows"): below the last
// segment every robot's window trajectory is made to last exactly the window, by holding
// its end state or, where the model cannot hold it, by re-optimising it to the window's
// duration.
#pragma once

#include "karc/planner/karc/run.hpp"

namespace karc {

/// Pads every robot of `w` to the window's duration D; false when a robot can be neither
/// held nor stretched (the conflict search cannot go on then).
bool padWindow(KarcRun &run, Window &w);

/// Hold steps that keep a model holding with control `hold` for `gap` seconds: the
/// fewest steps of at most kMaxStepDuration, all of equal length.
void appendHold(const Model &model, const Vec &hold, double gap, Trajectory &t);

} // namespace karc
