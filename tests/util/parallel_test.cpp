// The deterministic parallel map and its first-success variant.
#include "karc/util/parallel.hpp"

#include "karc/util/deadline.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace karc {
namespace {

TEST(Parallel, ForComputesEveryTaskOnce) {
  for (int threads : {1, 2, 4}) {
    std::vector<int> out(100, 0);
    parallelFor(100, threads, [&](int i) { out[static_cast<size_t>(i)] += i; });
    for (int i = 0; i < 100; ++i)
      EXPECT_EQ(out[static_cast<size_t>(i)], i);
  }
}

TEST(Parallel, FirstIsTheLeastSuccessWhateverTheThreads) {
  // Tasks 5 and 9 succeed: the answer is 5 at any thread count, every task below it ran,
  // and at one thread none after it did.
  for (int threads : {1, 2, 4}) {
    std::vector<std::atomic<bool>> ran(12);
    const int first = parallelFirst(12, threads, [&](int i, const std::atomic<bool> *) {
      ran[static_cast<size_t>(i)] = true;
      return i == 5 || i == 9;
    });
    EXPECT_EQ(first, 5);
    for (int i = 0; i <= 5; ++i)
      EXPECT_TRUE(ran[static_cast<size_t>(i)]) << "task " << i << " at " << threads << " threads";
    if (threads == 1)
      for (int i = 6; i < 12; ++i)
        EXPECT_FALSE(ran[static_cast<size_t>(i)]) << "task " << i;
  }
}

TEST(Parallel, FirstWithoutASuccessRunsEveryTask) {
  std::atomic<int> runs{0};
  EXPECT_EQ(parallelFirst(7, 2,
                          [&](int, const std::atomic<bool> *) {
                            ++runs;
                            return false;
                          }),
            -1);
  EXPECT_EQ(runs.load(), 7);
}

TEST(Parallel, ATaskAfterTheFirstSuccessIsCalledOff) {
  // Task 1 runs until it is told to stop, which only task 0's success does (once task 1
  // has started, so that it is called off rather than skipped).
  std::atomic<bool> started{false}, sawStop{false};
  const int first = parallelFirst(2, 2, [&](int i, const std::atomic<bool> *stop) {
    if (i == 0) {
      while (!started)
        std::this_thread::yield();
      return true;
    }
    started = true;
    const Deadline d = Deadline::never().stoppable(stop);
    while (!d.expired())
      std::this_thread::yield();
    sawStop = d.stopped();
    return true;
  });
  EXPECT_EQ(first, 0);
  EXPECT_TRUE(sawStop.load());
}

} // namespace
} // namespace karc
