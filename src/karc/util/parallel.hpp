// Deterministic parallel map: task i always computes result i, whatever the thread
// count, so results never depend on scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace karc {

/// Number of worker threads for a `--threads N` value (0: all cores).
inline int resolveThreads(int requested) {
  if (requested > 0)
    return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Run fn(i) for i in [0, n) on up to `threads` threads; rethrows the first exception.
template <class Fn> void parallelFor(int n, int threads, Fn &&fn) {
  threads = std::min(threads, n);
  if (threads <= 1) {
    for (int i = 0; i < n; ++i)
      fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (int i; (i = next.fetch_add(1)) < n;) {
      if (failed)
        return;
      try {
        fn(i);
      } catch (...) {
        if (!failed.exchange(true))
          error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(worker);
  for (auto &t : pool)
    t.join();
  if (error)
    std::rethrow_exception(error);
}

/// Run fn(i, stop), which says whether task i succeeded, for i in [0, n) on up to
/// `threads` threads; return the least i that succeeded (-1: none). Once task i has
/// succeeded no task after it starts, and those running have their `stop` flag set (a
/// task sees it through Deadline::stoppable and may end early): their results could not
/// be the least. So whatever the thread count the same least task succeeds, and every
/// task before it has run to its end.
template <class Fn> int parallelFirst(int n, int threads, Fn &&fn) {
  std::atomic<int> first{n};
  std::vector<std::atomic<bool>> stop(static_cast<size_t>(std::max(n, 0)));
  parallelFor(n, threads, [&](int i) {
    if (i > first.load() || !fn(i, &stop[static_cast<size_t>(i)]))
      return;
    for (int f = first.load(); i < f && !first.compare_exchange_weak(f, i);) {
    }
    for (int j = i + 1; j < n; ++j)
      stop[static_cast<size_t>(j)] = true;
  });
  const int f = first.load();
  return f < n ? f : -1;
}

} // namespace karc
