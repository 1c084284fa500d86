// Python data to and from the library's types (karc_module.cpp): problems built from
// Python data through the YAML reader, trajectories as numpy arrays, JSON as Python objects.
#pragma once

#include "karc/core/instance.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace py = pybind11;

namespace karc::python {

/// Python data (dicts, lists, tuples, numbers, strings, numpy arrays and scalars) as JSON,
/// which is YAML that parseInstance reads: one reader, one set of checks and messages.
nlohmann::json toJson(py::handle h, const std::string &field);

/// karc.Instance(...): the problem from Python data, errors pointing at "karc.Instance".
Instance makeInstance(py::object min, py::object max, py::object robots, py::object obstacles, double goalTolerance,
                      const std::string &name);

/// Rows of `width` values as a 2-D array.
py::array_t<double> matrixOf(const std::vector<Vec> &rows, Eigen::Index width);
/// The first `size` values as a 1-D array.
py::array_t<double> vectorOf(const Vec &v, Eigen::Index size);
/// A 2-D array's rows (InputError naming karc.Trajectory's `field` otherwise).
std::vector<Vec> rowsOf(const py::array_t<double, py::array::c_style | py::array::forcecast> &a,
                        const std::string &field);

/// JSON as the Python object json.loads makes of it.
py::object toPython(const nlohmann::json &j);

} // namespace karc::python
