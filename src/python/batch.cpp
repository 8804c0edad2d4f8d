#include "batch.h"

#include <pybind11/pybind11.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::python {

namespace py = pybind11;

int ResolveThreads(int threads) {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void RunInterruptible(long count, int threads, long chunk, const std::function<void(long)>& body) {
  if (count <= 0) return;
  chunk = std::max(1L, chunk);
  const long chunks = (count + chunk - 1) / chunk;
  const int workers = static_cast<int>(std::min<long>(ResolveThreads(threads), chunks));
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<long> next{0};
  std::atomic<bool> stop{false};
  bool interrupted = false;  // written by the calling thread only
  {
    py::gil_scoped_release release;
    using Clock = std::chrono::steady_clock;
    constexpr auto kCheckEvery = std::chrono::milliseconds(10);
    auto last_check = Clock::now();
    // Whether the calling thread saw a signal whose handler raised; the exception stays set in
    // its thread state and is raised below.
    const auto signalled = [&] {
      if (Clock::now() - last_check < kCheckEvery) return false;
      last_check = Clock::now();
      py::gil_scoped_acquire acquire;
      return PyErr_CheckSignals() != 0;
    };
    RunOnThreads(workers, [&] {
      const bool on_caller = std::this_thread::get_id() == caller;
      for (long c = next++; c < chunks; c = next++) {
        for (long i = c * chunk; i < std::min(count, (c + 1) * chunk); ++i) {
          if (on_caller && signalled()) {
            interrupted = true;
            stop = true;
          }
          if (stop.load(std::memory_order_relaxed)) return;
          try {
            body(i);
          } catch (...) {
            stop = true;
            throw;
          }
        }
      }
    });
  }
  if (interrupted) throw py::error_already_set();
}

}  // namespace trigrasp::python
