// karc's public API, the one header a program includes (docs/library.md):
//   karc::Instance inst = karc::loadInstance("problem.yaml");       // or built in code, or
//   karc::Instance inst = karc::makeScenario("open-cross", 8);       // a benchmark scenario
//   karc::PlanOptions opts;                                          // time limit, seed, threads,
//   opts.timeLimit = 60; opts.seed = 1;                              // opts.cancel (another thread),
//   opts.progress = [](const karc::PlanProgress &p) { ... };         // milestones, calling thread
//   karc::PlanResult r = karc::makePlanner("karc")->solve(inst, opts);
//   karc::CheckReport report = karc::checkSolution(inst, r.solution);  // r.solution is checked already
// Bad input throws karc::InputError, whose what() is the CLI's one-line message. None of
// these headers includes OMPL, IPOPT or yaml-cpp; Eigen (states are Eigen vectors) and
// nlohmann::json (the stats) are the only third-party headers they need.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/plan.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/model/model.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"
#include "karc/util/log.hpp"
