#include "algebra/parallel.hpp"

#include <flint/flint.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace cuspidal {

void parallel_for(int threads, size_t n, const std::function<void(size_t)>& item) {
  const size_t T = std::min(n, size_t(std::max(1, threads)));
  if (T <= 1) {
    for (size_t k = 0; k < n; ++k) item(k);
    return;
  }
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  size_t failed_at = n;
  std::exception_ptr failure;
  auto work = [&] {
    for (size_t k; (k = next++) < n;) {
      try {
        item(k);
      } catch (...) {
        std::lock_guard<std::mutex> hold(failure_lock);
        if (k < failed_at) failed_at = k, failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(T - 1);
  for (size_t t = 1; t < T; ++t) {
    try {
      pool.emplace_back([&] {
        work();
        flint_cleanup();  // this thread's FLINT/Arb caches
      });
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones running (the caller's at least) do the rest
    }
  }
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace cuspidal
