// Fork-join over independent work items, for the parallel steps of one computation (the primes
// of a resultant, the terms of Eq. 11, the two halves of a slice's last step).
#pragma once
#include <cstddef>
#include <functional>

namespace cuspidal {

// Items 0..n-1, each taken once by one of up to `threads` threads, the caller's thread among
// them (threads <= 1: in order, on the caller's thread). An item writes only its own results,
// so what is computed never depends on the thread count or on the schedule. If items throw, the
// exception of the lowest-numbered one is rethrown once every thread has ended. Each extra
// thread frees its FLINT/Arb caches when it ends.
void parallel_for(int threads, size_t n, const std::function<void(size_t)>& item);

}  // namespace cuspidal
