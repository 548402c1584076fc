// Fork-join over independent work items, for the parallel steps of one computation (the primes
// of a resultant, the loci beside Eq. 11, the parts of a slice's last step).
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cuspidal {

// Items 0..n-1, each taken once by one of up to `threads` threads, the caller's thread among
// them (threads <= 1: in order, on the caller's thread). An item writes only its own results,
// so what is computed never depends on the thread count or on the schedule. If items throw, every
// item still runs and the exception of the lowest-numbered one is rethrown at the end. The extra
// threads are those of the calling thread's WorkerPool if it has one (then `threads` only caps
// how many take part), else threads started for this call, which free their FLINT/Arb caches
// when they end.
void parallel_for(int threads, size_t n, const std::function<void(size_t)>& item);

// The CPUs this process may use (its affinity mask: taskset, cgroup cpusets, a Slurm allocation
// that binds tasks), at least 1: every command's default thread count.
int available_cpus();

// Worker threads kept for the parallel steps of one computation, used by parallel_for on the
// thread that made the pool, for the pool's lifetime. Why keep them: on the 2-vCPU machines
// measured (docs/benchmarks.md), a CPU that has been idle takes 1 to 4 ms to run a new thread,
// as long as a slice's whole parallel step. The pool's threads start at once, so that this wake
// up overlaps the caller's serial work, and between steps they busy-wait (for at most
// kSpinMillis, then they sleep) so that their CPUs do not go idle again.
class WorkerPool {
 public:
  static constexpr int kSpinMillis = 50;
  // threads - 1 workers, at most one fewer than the CPUs the process may use; they run on
  // those CPUs other than the caller's (the caller itself is not pinned).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }
  // parallel_for on this pool: up to `threads` of its threads (the caller's included).
  void run(int threads, size_t n, const std::function<void(size_t)>& item);
  // The pool of the calling thread, if it made one (nullptr otherwise).
  static WorkerPool* of_this_thread();
  // In a forked child (algebra/child_process): the pool's threads were not copied, so the
  // calling thread forgets it (parallel_for then starts threads of its own).
  static void forget_in_child();

 private:
  struct Job {
    const std::function<void(size_t)>* item = nullptr;
    size_t n = 0;
    size_t takers = 0;  // how many workers may join (the caller aside)
    unsigned long generation = 0;
    bool open = false;  // workers may still join
  };
  void worker_loop();

  std::vector<std::thread> workers_;
  std::mutex lock_;  // guards job_ and joined_
  std::condition_variable wake_;
  std::atomic<unsigned long> generation_{0};  // bumped for each job, and to stop
  std::atomic<bool> stop_{false};
  Job job_;
  size_t joined_ = 0;              // workers that joined the current job
  std::atomic<size_t> active_{0};  // of them, those still taking items
  std::atomic<size_t> next_{0};    // the next item of the current job
  std::mutex failure_lock_;
  size_t failed_at_ = 0;
  std::exception_ptr failure_;
  WorkerPool* outer_ = nullptr;  // the calling thread's pool before this one
};

}  // namespace cuspidal
