#include "trigrasp/planner/worker_pool.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace trigrasp {
namespace {

using Clock = std::chrono::steady_clock;

// How long a thread polls before it sleeps: an episode's phases start and end within
// microseconds of each other, and waking a sleeping thread costs tens of microseconds.
constexpr auto kSpin = std::chrono::microseconds(200);

// Polls done() for kSpin, then waits on `cv` under `mutex` until it holds.
template <typename Done>
void SpinThenWait(std::mutex& mutex, std::condition_variable& cv, Done done) {
  const auto until = Clock::now() + kSpin;
  while (Clock::now() < until) {
    if (done()) return;
    std::this_thread::yield();
  }
  std::unique_lock<std::mutex> lock(mutex);
  cv.wait(lock, done);
}

class WorkerPool {
 public:
  static WorkerPool& Instance() {
    static WorkerPool pool;
    return pool;
  }

  // False when the pool is running another job.
  bool TryRun(int threads, const std::function<void()>& work) {
    std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (static_cast<int>(workers_.size()) < threads - 1) {
        const int id = static_cast<int>(workers_.size());
        workers_.emplace_back([this, id] { Loop(id); });
      }
      work_ = &work;
      error_ = nullptr;
      helpers_.store(threads - 1);
      running_.store(threads - 1);
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    Call(work);
    SpinThenWait(mutex_, done_, [&] { return running_.load() == 0; });
    work_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    return true;
  }

  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true);
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

 private:
  void Call(const std::function<void()>& work) {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }

  void Loop(int id) {
    std::uint64_t seen = 0;
    for (;;) {
      // A job for this worker: a new generation that asks for more than `id` helpers.
      auto ready = [&] {
        return stop_.load() || (generation_.load() != seen && id < helpers_.load());
      };
      SpinThenWait(mutex_, wake_, ready);
      if (stop_.load()) return;
      const std::function<void()>* work;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        seen = generation_.load();
        work = work_;
      }
      Call(*work);
      std::lock_guard<std::mutex> lock(mutex_);
      if (running_.fetch_sub(1) == 1) done_.notify_one();
    }
  }

  std::mutex busy_;   // held for the length of a job
  std::mutex mutex_;  // guards the fields below and the condition variables' predicates
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void()>* work_ = nullptr;
  std::exception_ptr error_;
  std::atomic<int> helpers_{0};  // how many workers the current job asks for
  std::atomic<int> running_{0};  // workers of the current job still working
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
};

// The same on threads created for this call.
void RunOnOwnThreads(int threads, const std::function<void()>& work) {
  std::exception_ptr error;
  std::mutex error_mutex;
  auto call = [&] {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(call);
  call();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

void RunOnThreads(int threads, const std::function<void()>& work) {
  if (threads <= 1) {
    work();
    return;
  }
  if (!WorkerPool::Instance().TryRun(threads, work)) RunOnOwnThreads(threads, work);
}

}  // namespace trigrasp
