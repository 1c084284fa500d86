// The benchmark report (docs/bench.md): one self-contained HTML page with SVG charts
// drawn here, no script and nothing fetched. Per scenario and model: success rate,
// runtime, cost and conflicts against robot count per planner (median, min-max spread);
// a table per case like the paper's Table I (avg / std); cost and makespan against free
// flow and the straight-line bound; ratios of medians between planners of the same run.
#pragma once

#include "karc/bench/export.hpp"

#include <string>
#include <vector>

namespace karc::bench {

std::string renderReport(const std::vector<Results> &results);

} // namespace karc::bench
