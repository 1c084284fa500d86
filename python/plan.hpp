// karc.plan (karc_module.cpp): a planner of the library run on its own thread without the
// GIL, its progress reports handed to a Python callback, Ctrl-C cancelling the run; options
// checked as the command line checks them.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <string>

namespace py = pybind11;

namespace karc::python {

/// A solution as Python sees it: the library's Solution plus the planner's stats.
struct PySolution {
  Solution solution;
  nlohmann::json stats = nlohmann::json::object();
};

/// Plan `inst` with planner `plannerName` (karc.plan's arguments, docs/python.md); `progress`
/// (None or a callable) gets each PlanProgress. Bad options raise InputError.
PySolution plan(const Instance &inst, const std::string &plannerName, double timeLimit, unsigned seed, int threads,
                int segments, const std::string &kcbsLowLevel, int mergeBound, double focal, double effortWeight,
                int improve, bool shortenRrt, bool replanSlowest, const std::string &guides,
                const std::string &segmentBy, py::object progress);

} // namespace karc::python
