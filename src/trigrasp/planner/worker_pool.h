#pragma once

#include <algorithm>
#include <atomic>
#include <functional>

namespace trigrasp {

// Runs work() on `threads` threads at once, the calling thread among them, and returns when all
// have returned; the first exception thrown is rethrown. The threads other than the caller come
// from a process-wide pool that is started on first use and kept, so a call does not pay for
// creating threads or for warming their thread-local workspaces. Calls made while the pool is busy
// (from several threads, or from inside work()) run on threads of their own instead.
void RunOnThreads(int threads, const std::function<void()>& work);

// Runs body(i) for every i in [0, count) on up to `threads` threads (RunOnThreads), each index
// once, in no fixed order; the first exception thrown is rethrown.
template <typename Body>
void ParallelFor(int count, int threads, Body body) {
  std::atomic<int> next{0};
  RunOnThreads(std::min(threads, count), [&] {
    for (int i = next++; i < count; i = next++) body(i);
  });
}

}  // namespace trigrasp
