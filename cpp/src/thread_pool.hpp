/// @file thread_pool.hpp
/// A small persistent pool for the PSO, the direct sweep and the Problem's build (the grid, then its
/// tables on the same workers): one parallel-for at a time, dynamic schedule, exceptions carried back
/// to the caller. Private to the core (not installed).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace tetraj {
namespace detail {

/// `workers` workers: the calling thread is worker 0, workers 1.. are std::threads created once.
/// Between calls to run() a worker first spins for a short while (the PSO calls run() once per
/// iteration, a few hundred microseconds apart, and a futex wake-up costs tens of microseconds on a
/// virtual machine), then parks on a condition variable; the caller waits for the workers the same
/// way. Not reentrant: run() is called by one thread at a time (the owner).
class ThreadPool {
 public:
  /// @param workers >= 1 (validated by the caller). Spawns workers - 1 threads.
  explicit ThreadPool(int workers)
      : errors_(static_cast<std::size_t>(workers)), failed_(static_cast<std::size_t>(workers), -1) {
    threads_.reserve(static_cast<std::size_t>(workers - 1));
    try {
      for (int w = 1; w < workers; ++w) threads_.emplace_back([this, w] { worker_main(w); });
    } catch (...) {
      // Thread creation failed (resource limit): stop the ones already started before rethrowing.
      shutdown();
      throw;
    }
  }

  ~ThreadPool() { shutdown(); }

  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Number of workers, including the calling thread.
  int size() const { return static_cast<int>(errors_.size()); }

  /// body(i, worker) for i in [0, n). Dynamic (guided) schedule: the workers take the next indices from a
  /// shared counter (particles differ in cost, so fixed blocks left one thread idle), each index exactly
  /// once; body(i, ...) must depend on i only, not on which worker runs it (the worker index selects scratch
  /// memory). A worker stops at its first exception; after all are done the exception of the lowest
  /// failing index is rethrown, whatever the number of workers. (Indices below it have all run: each
  /// was taken before it, by a worker that either finished it or failed on an even lower one.)
  template <class Body>
  void run(int n, Body& body) {
    Task task;
    task.n = n;
    task.context = &body;
    task.call = [](void* context, int i, int worker) { (*static_cast<Body*>(context))(i, worker); };
    for (auto& e : errors_) e = nullptr;
    for (auto& f : failed_) f = -1;
    next_.store(0, std::memory_order_relaxed);
    task_ = task;
    pending_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
    {
      // Under the mutex, so that a worker that found no new generation and is about to sleep
      // cannot miss this one; the release store publishes task_ and errors_.
      std::lock_guard<std::mutex> lock(mutex_);
      generation_.fetch_add(1, std::memory_order_release);
    }
    start_.notify_all();
    execute(0);
    if (!spin_until([this] { return pending_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
    }
    int first = -1;
    for (std::size_t w = 0; w < errors_.size(); ++w)
      if (errors_[w] && (first < 0 || failed_[w] < failed_[static_cast<std::size_t>(first)]))
        first = static_cast<int>(w);
    if (first >= 0) std::rethrow_exception(errors_[static_cast<std::size_t>(first)]);
  }

 private:
  // Type-erased reference to the caller's body: no allocation per run().
  struct Task {
    int n = 0;
    void* context = nullptr;
    void (*call)(void* context, int i, int worker) = nullptr;
  };

  // Guided schedule: a worker takes a run of (n - next) / (2 workers) indices at once (at least 1), so
  // that the shared counter changes hands between the cores a dozen times per run() of 50 particles
  // instead of 50 (each hand-over moves its cache line: ~0.1 us on a VM), while the runs still shrink
  // to single indices at the end, where the workers even out. Within a run the indices go up, so the
  // lowest-failing-index argument of run() holds as it did index by index.
  void execute(int worker) {
    const int n = task_.n, share = 2 * size();
    int i = next_.load(std::memory_order_relaxed);
    for (;;) {
      int take = 0;
      do {
        if (i >= n) return;
        take = std::max(1, (n - i) / share);
      } while (!next_.compare_exchange_weak(i, i + take, std::memory_order_relaxed));
      for (const int end = i + take; i < end; ++i) {
        try {
          task_.call(task_.context, i, worker);
        } catch (...) {
          errors_[static_cast<std::size_t>(worker)] = std::current_exception();
          failed_[static_cast<std::size_t>(worker)] = i;
          return;
        }
      }
      i = next_.load(std::memory_order_relaxed);
    }
  }

  // Spin (with the CPU's pause hint) until done() or for about 100 microseconds.
  template <class Done>
  static bool spin_until(Done&& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(100);
    for (int i = 1;; ++i) {
      if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#else
      std::this_thread::yield();
#endif
      if (i % 64 == 0 && std::chrono::steady_clock::now() > deadline) return done();
    }
  }

  void worker_main(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
      auto ready = [&] {
        return stop_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
      };
      if (!spin_until(ready)) {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, ready);
      }
      if (stop_.load(std::memory_order_acquire)) return;
      seen = generation_.load(std::memory_order_acquire);
      // task_ and errors_[worker] were published by the release increment of generation_, and the
      // caller reads them back only after pending_ reaches 0 (acquire): race-free without the lock.
      execute(worker);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mutex_);  // the caller cannot miss the wake-up below
        done_.notify_one();
      }
    }
  }

  void shutdown() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true, std::memory_order_release);
    }
    start_.notify_all();
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
    threads_.clear();
  }

  std::vector<std::exception_ptr> errors_;  // one per worker, written only by that worker
  std::vector<int> failed_;                 // the index each worker failed on (-1: none)
  std::atomic<int> next_{0};                // the next index to take
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  Task task_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace detail
}  // namespace tetraj
