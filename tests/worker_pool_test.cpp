#include "trigrasp/planner/worker_pool.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace trigrasp {
namespace {

// Waits until `count` threads have arrived, or gives up after a generous deadline (a liveness
// guard, not a timing assertion): true when all arrived.
bool Rendezvous(std::atomic<int>* arrived, int count) {
  ++*arrived;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (arrived->load() < count) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

// work() runs once on each of the requested threads, all at the same time, the caller among them.
TEST(RunOnThreads, RunsOnThatManyThreadsAtOnceIncludingTheCaller) {
  for (int threads : {1, 2, 3, 2, 5}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    std::mutex mutex;
    std::set<std::thread::id> ids;
    std::atomic<int> arrived{0};
    std::atomic<int> met{0};
    RunOnThreads(threads, [&] {
      {
        std::lock_guard<std::mutex> lock(mutex);
        ids.insert(std::this_thread::get_id());
      }
      if (Rendezvous(&arrived, threads)) ++met;
    });
    EXPECT_EQ(static_cast<int>(ids.size()), threads);
    EXPECT_EQ(ids.count(std::this_thread::get_id()), 1u);
    EXPECT_EQ(met.load(), threads);
  }
}

TEST(RunOnThreads, RethrowsTheFirstExceptionAfterAllThreadsReturn) {
  std::atomic<int> returned{0};
  std::atomic<int> calls{0};
  EXPECT_THAT(
      [&] {
        RunOnThreads(3, [&] {
          if (calls++ == 0) throw std::runtime_error("from one thread");
          ++returned;
        });
      },
      testing::ThrowsMessage<std::runtime_error>(testing::StrEq("from one thread")));
  EXPECT_EQ(returned.load(), 2);
  // The pool still works afterwards.
  std::atomic<int> after{0};
  RunOnThreads(3, [&] { ++after; });
  EXPECT_EQ(after.load(), 3);
}

// A call from inside work() (the pool is busy) runs on threads of its own instead of waiting.
TEST(RunOnThreads, NestedCallsDoNotWaitForThePool) {
  std::atomic<int> inner{0};
  std::atomic<int> arrived{0};
  std::atomic<int> met{0};
  RunOnThreads(2, [&] {
    RunOnThreads(2, [&] { ++inner; });
    if (Rendezvous(&arrived, 2)) ++met;
  });
  EXPECT_EQ(inner.load(), 4);
  EXPECT_EQ(met.load(), 2);
}

}  // namespace
}  // namespace trigrasp
