// karc.plan: a planner run without the GIL, progress to Python, Ctrl-C cancelling (plan.hpp).
#include "plan.hpp"

#include "karc/karc.hpp"

#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace karc::python {

namespace {

/// "name: must be from lo to hi, got v", as the command line says it of its options.
template <class T> void requireIn(const char *name, T v, T lo, T hi) {
  if (v < lo || v > hi)
    inputError(name, 0, "",
               "must be from " + formatDouble(double(lo)) + " to " + formatDouble(double(hi)) + ", got " +
                   formatDouble(double(v)));
}

} // namespace

PySolution plan(const Instance &inst, const std::string &plannerName, double timeLimit, unsigned seed, int threads,
                int segments, const std::string &kcbsLowLevel, int mergeBound, double focal, double effortWeight,
                int improve, bool shortenRrt, bool replanSlowest, const std::string &guides,
                const std::string &segmentBy, py::object progress) {
  auto planner = makePlanner(plannerName);
  if (!planner) {
    std::string known;
    for (const auto &n : plannerNames())
      known += (known.empty() ? "" : ", ") + n;
    inputError("planner", 0, "", "unknown planner '" + plannerName + "' (known: " + known + ")");
  }
  requireIn("time_limit", timeLimit, 0.001, 1e7);
  requireIn("threads", threads, 0, 1024);
  requireIn("segments", segments, 0, 10000);
  requireIn("merge_bound", mergeBound, 0, 1000000);
  requireIn("focal", focal, 1.0, 100.0);
  requireIn("effort_weight", effortWeight, 0.0, 100.0);
  requireIn("improve", improve, 0, 100);
  if (kcbsLowLevel != "sipp" && kcbsLowLevel != "rrt")
    inputError("kcbs_low_level", 0, "", "expected 'sipp' or 'rrt', got '" + kcbsLowLevel + "'");
  if (guides != "independent" && guides != "coordinated")
    inputError("guides", 0, "", "expected 'independent' or 'coordinated', got '" + guides + "'");
  if (segmentBy != "count" && segmentBy != "time")
    inputError("segment_by", 0, "", "expected 'count' or 'time', got '" + segmentBy + "'");

  std::atomic<bool> cancel{false};
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<PlanProgress> reports;
  bool finished = false;
  PlanOptions opts;
  opts.timeLimit = timeLimit;
  opts.seed = seed;
  opts.threads = threads;
  opts.segments = segments;
  opts.kcbsLowLevel = kcbsLowLevel;
  opts.mergeBound = mergeBound;
  opts.focal = focal;
  opts.effortWeight = effortWeight;
  opts.improveRounds = improve;
  opts.shortenRrt = shortenRrt;
  opts.replanSlowest = replanSlowest;
  opts.guides = guides;
  opts.segmentBy = segmentBy;
  opts.cancel = &cancel;
  if (!progress.is_none())
    opts.progress = [&](const PlanProgress &p) {
      const std::lock_guard<std::mutex> lock(mutex);
      reports.push_back(p);
      wake.notify_one();
    };

  // The planner runs on its own thread without the GIL; this thread waits for it, hands its
  // progress reports to the Python callback and looks for signals (Ctrl-C) every 50 ms.
  const auto start = std::chrono::steady_clock::now();
  PlanResult result;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      result = planAndImprove(*planner, inst, opts);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    wake.notify_one();
  });
  std::optional<py::error_already_set> pythonError;
  for (bool done = false; !done;) {
    std::deque<PlanProgress> batch;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished || !reports.empty(); });
      done = finished;
      batch.swap(reports);
    }
    if (pythonError)
      continue; // cancelled: wait for the planner to stop
    try {
      for (const PlanProgress &p : batch)
        progress(py::cast(p));
      if (PyErr_CheckSignals() != 0)
        throw py::error_already_set();
    } catch (py::error_already_set &e) {
      pythonError = std::move(e);
      cancel = true;
    }
  }
  worker.join();
  if (pythonError)
    throw std::move(*pythonError);
  if (failure)
    std::rethrow_exception(failure);
  result.stats["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return PySolution{std::move(result.solution), std::move(result.stats)};
}

} // namespace karc::python
