// The `karc` subcommands. Each add*Command registers its options on `app` and, when
// chosen, stores in `run` the action main() executes; an action returns the exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

namespace karc::cli {

using Runner = std::function<int()>;

void addCheckCommand(CLI::App &app, Runner &run);
void addPlanCommand(CLI::App &app, Runner &run);
void addScenarioCommand(CLI::App &app, Runner &run);
void addRenderCommand(CLI::App &app, Runner &run);
void addBenchCommand(CLI::App &app, Runner &run);
void addReportCommand(CLI::App &app, Runner &run);

/// A finite number in [lo, hi] (option validators, apps/karc/options.cpp).
CLI::Validator numberIn(double lo, double hi);
/// A whole number in [lo, hi].
CLI::Validator integerIn(long lo, long hi);

} // namespace karc::cli
