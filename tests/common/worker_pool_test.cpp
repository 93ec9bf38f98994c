// The worker pool runs every part of a task once per run, on as many threads as it has,
// returns only when all have finished, and rethrows the lowest-numbered part's exception.
#include "torq/common/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>

namespace torq {
namespace {

TEST(WorkerPool, RunsEveryPartOnceOnItsOwnThread) {
  WorkerPool pool(3);
  ASSERT_EQ(pool.size(), 3);
  for (int run = 0; run < 200; ++run) {
    std::vector<int> calls(3, 0);
    std::vector<std::thread::id> threads(3);
    pool.run([&](int part) {
      ++calls[part];
      threads[part] = std::this_thread::get_id();
    });
    EXPECT_EQ(calls, std::vector<int>({1, 1, 1}));
    EXPECT_EQ(threads[0], std::this_thread::get_id());  // part 0 is the caller's
    EXPECT_EQ(std::set<std::thread::id>(threads.begin(), threads.end()).size(), 3u);
  }
}

TEST(WorkerPool, ReturnsOnlyWhenEveryPartHasFinished) {
  WorkerPool pool(2);
  std::atomic<int> finished{0};
  pool.run([&](int part) {
    if (part == 1) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ++finished;
  });
  EXPECT_EQ(finished.load(), 2);
}

TEST(WorkerPool, OneThreadRunsInlineAndStartsNone) {
  WorkerPool pool(1);
  std::thread::id where;
  pool.run([&](int part) {
    EXPECT_EQ(part, 0);
    where = std::this_thread::get_id();
  });
  EXPECT_EQ(where, std::this_thread::get_id());
}

TEST(WorkerPool, RethrowsTheLowestPartsExceptionAfterAllFinished) {
  WorkerPool pool(3);
  std::atomic<int> finished{0};
  try {
    pool.run([&](int part) {
      ++finished;
      if (part >= 1) throw std::runtime_error("part " + std::to_string(part));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "part 1");
  }
  EXPECT_EQ(finished.load(), 3);
  // The pool still works after a failed task.
  std::atomic<int> calls{0};
  pool.run([&](int) { ++calls; });
  EXPECT_EQ(calls.load(), 3);
}

TEST(WorkerPool, RefusesNoThreads) { EXPECT_ANY_THROW(WorkerPool(0)); }

}  // namespace
}  // namespace torq
