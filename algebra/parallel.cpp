#include "algebra/parallel.hpp"

#include "algebra/stop.hpp"

#include <flint/flint.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <system_error>

namespace cuspidal {
namespace {

thread_local WorkerPool* this_thread_pool = nullptr;

// The items not yet taken, each on the calling thread; the first failure (lowest index) kept.
void take(std::atomic<size_t>& next, size_t n, const std::function<void(size_t)>& item, std::mutex& failure_lock,
          size_t* failed_at, std::exception_ptr* failure) {
  for (size_t k; (k = next++) < n;) {
    try {
      item(k);
    } catch (...) {
      std::lock_guard<std::mutex> hold(failure_lock);
      if (k < *failed_at) *failed_at = k, *failure = std::current_exception();
    }
  }
}

// Every item in order on the calling thread; the first failure rethrown at the end (as with
// threads: the same items run whatever the thread count).
void in_order(size_t n, const std::function<void(size_t)>& item) {
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  size_t failed_at = n;
  std::exception_ptr failure;
  take(next, n, item, failure_lock, &failed_at, &failure);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

void parallel_for(int threads, size_t n, const std::function<void(size_t)>& caller_item) {
  const size_t T = std::min(n, size_t(std::max(1, threads)));
  if (T <= 1) return in_order(n, caller_item);
  // The caller's stop request (algebra/stop.hpp) holds on every thread that runs an item.
  const StopToken* token = current_stop_token();
  const std::function<void(size_t)> with_token = [&](size_t k) {
    StopScope scope(token);
    caller_item(k);
  };
  const std::function<void(size_t)>& item = token ? with_token : caller_item;
  if (WorkerPool* pool = WorkerPool::of_this_thread()) {
    pool->run(int(T), n, item);
    return;
  }
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  size_t failed_at = n;
  std::exception_ptr failure;
  std::vector<std::thread> pool;
  pool.reserve(T - 1);
  for (size_t t = 1; t < T; ++t) {
    try {
      pool.emplace_back([&] {
        take(next, n, item, failure_lock, &failed_at, &failure);
        flint_cleanup();  // this thread's FLINT/Arb caches
      });
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones running (the caller's at least) do the rest
    }
  }
  take(next, n, item, failure_lock, &failed_at, &failure);
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

WorkerPool::WorkerPool(int threads) : outer_(this_thread_pool) {
  // Busy-waiting threads that share a CPU with the caller take turns with it: no more workers
  // than the other CPUs the process may use, and each kept off the caller's CPU. (Left to the
  // scheduler, a new thread started on the caller's CPU and ran there until it was moved: a
  // whole process took 27.4-27.8 ms instead of 24.7-25.2.)
  int cpus = std::max(1, int(std::thread::hardware_concurrency()));
  cpu_set_t others;
  CPU_ZERO(&others);
  if (sched_getaffinity(0, sizeof others, &others) == 0) {
    cpus = CPU_COUNT(&others);
    const int here = sched_getcpu();
    if (here >= 0 && here < CPU_SETSIZE) CPU_CLR(here, &others);
  }
  for (int t = 1; t < std::min(threads, cpus); ++t) {
    try {
      workers_.emplace_back([this] { worker_loop(); });
    } catch (const std::system_error&) {
      break;  // fewer workers: the caller's thread does the rest
    }
    if (CPU_COUNT(&others) > 0) pthread_setaffinity_np(workers_.back().native_handle(), sizeof others, &others);
  }
  this_thread_pool = this;
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? int(n) : 1;
}

WorkerPool::~WorkerPool() {
  this_thread_pool = outer_;
  {
    std::lock_guard<std::mutex> hold(lock_);
    stop_ = true;
    ++generation_;
  }
  wake_.notify_all();
  for (auto& th : workers_) th.join();
}

WorkerPool* WorkerPool::of_this_thread() { return this_thread_pool; }
void WorkerPool::forget_in_child() { this_thread_pool = nullptr; }

void WorkerPool::worker_loop() {
  using Clock = std::chrono::steady_clock;
  unsigned long seen = 0;
  for (;;) {
    // Busy-wait for the next job (a CPU kept busy answers at once), then sleep.
    const auto spin_until = Clock::now() + std::chrono::milliseconds(kSpinMillis);
    for (unsigned spins = 1; generation_.load(std::memory_order_acquire) == seen; ++spins)
      if ((spins & 1023) == 0 && Clock::now() > spin_until) {
        std::unique_lock<std::mutex> hold(lock_);
        wake_.wait(hold, [&] { return generation_.load(std::memory_order_acquire) != seen; });
        break;
      }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) break;
    Job job;
    {
      // Join only the job of this generation, while it is open and short of takers: a worker
      // that wakes late never touches a finished job (its items may be gone).
      std::lock_guard<std::mutex> hold(lock_);
      if (!job_.open || job_.generation != seen || joined_ >= job_.takers) continue;
      ++joined_;
      active_.fetch_add(1, std::memory_order_acq_rel);
      job = job_;
    }
    take(next_, job.n, *job.item, failure_lock_, &failed_at_, &failure_);
    active_.fetch_sub(1, std::memory_order_acq_rel);
  }
  flint_cleanup();  // this thread's FLINT/Arb caches
}

void WorkerPool::run(int threads, size_t n, const std::function<void(size_t)>& item) {
  const size_t takers = std::min(workers_.size(), size_t(std::max(1, threads)) - 1);
  if (takers == 0 || n <= 1) return in_order(n, item);
  {
    std::lock_guard<std::mutex> hold(lock_);
    const unsigned long g = generation_.load() + 1;
    job_ = {&item, n, takers, g, true};
    joined_ = 0;
    next_ = 0;
    failed_at_ = n;
    failure_ = nullptr;
    generation_.store(g, std::memory_order_release);
  }
  wake_.notify_all();
  take(next_, n, item, failure_lock_, &failed_at_, &failure_);
  {
    std::lock_guard<std::mutex> hold(lock_);
    job_.open = false;  // no worker joins from now on
  }
  while (active_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
  if (failure_) std::rethrow_exception(failure_);
}

}  // namespace cuspidal
