// Python data to and from the library's types (convert.hpp).
#include "convert.hpp"

#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"

#include <cmath>

namespace karc::python {

namespace {

/// Where karc.Instance(...) errors point: the data came from Python, not from a file.
constexpr const char *kInstanceSource = "karc.Instance";

} // namespace

nlohmann::json toJson(py::handle h, const std::string &field) {
  const std::string where = field.empty() ? "" : field + ": ";
  if (h.is_none())
    return nullptr;
  if (py::isinstance<py::bool_>(h))
    return h.cast<bool>();
  if (py::isinstance<py::str>(h))
    return h.cast<std::string>();
  if (py::isinstance<py::int_>(h) || py::isinstance<py::float_>(h)) {
    const double v = h.cast<double>();
    if (!std::isfinite(v))
      inputError(kInstanceSource, 0, field, "expected a finite number, got " + py::str(h).cast<std::string>());
    return v;
  }
  if (py::hasattr(h, "tolist") && !py::isinstance<py::dict>(h)) // numpy arrays and scalars
    return toJson(h.attr("tolist")(), field);
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto &[key, value] : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        inputError(kInstanceSource, 0, field, "expected string keys, got " + py::repr(key).cast<std::string>());
      const std::string k = key.cast<std::string>();
      out[k] = toJson(value, field.empty() ? k : field + "." + k);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json out = nlohmann::json::array();
    size_t i = 0;
    for (const auto &item : h)
      out.push_back(toJson(item, field + "[" + std::to_string(i++) + "]"));
    return out;
  }
  inputError(kInstanceSource, 0, field,
             "cannot use a value of type " + py::str(py::type::of(h).attr("__name__")).cast<std::string>());
}

Instance makeInstance(py::object min, py::object max, py::object robots, py::object obstacles, double goalTolerance,
                      const std::string &name) {
  nlohmann::json doc;
  doc["name"] = name;
  doc["environment"]["min"] = toJson(min, "environment.min");
  doc["environment"]["max"] = toJson(max, "environment.max");
  doc["environment"]["obstacles"] = toJson(obstacles, "environment.obstacles");
  doc["robots"] = toJson(robots, "robots");
  doc["goal_tolerance"] = goalTolerance;
  try {
    Instance inst = parseInstance(doc.dump(), kInstanceSource);
    for (auto &r : inst.robots)
      r.line = 0;
    for (auto &o : inst.env.obstacles)
      o.line = 0;
    return inst;
  } catch (const InputError &e) {
    // The JSON text is one line, so a line number would say nothing: drop it.
    std::string what = e.what();
    const std::string prefix = std::string(kInstanceSource) + ":1: ";
    if (what.rfind(prefix, 0) == 0)
      what = std::string(kInstanceSource) + ": " + what.substr(prefix.size());
    throw InputError(what);
  }
}

py::array_t<double> matrixOf(const std::vector<Vec> &rows, Eigen::Index width) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(width)});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (Eigen::Index j = 0; j < width; ++j)
      view(static_cast<py::ssize_t>(i), j) = rows[i][j];
  return out;
}

py::array_t<double> vectorOf(const Vec &v, Eigen::Index size) {
  py::array_t<double> out(static_cast<py::ssize_t>(size));
  auto view = out.mutable_unchecked<1>();
  for (Eigen::Index j = 0; j < size; ++j)
    view(j) = v[j];
  return out;
}

std::vector<Vec> rowsOf(const py::array_t<double, py::array::c_style | py::array::forcecast> &a,
                        const std::string &field) {
  if (a.ndim() != 2)
    inputError("karc.Trajectory", 0, field,
               "expected a 2-D array (one row per step), got " + std::to_string(a.ndim()) + "-D");
  std::vector<Vec> rows(static_cast<size_t>(a.shape(0)), Vec(a.shape(1)));
  auto view = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j)
      rows[static_cast<size_t>(i)][j] = view(i, j);
  return rows;
}

py::object toPython(const nlohmann::json &j) { return py::module_::import("json").attr("loads")(j.dump()); }

} // namespace karc::python
