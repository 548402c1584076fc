// The one signal guard of the command line. While a guard lives, the given signals set its
// stop flag instead of killing the process; the long computations (sweep, batch) poll the flag,
// finish or abandon their work and return what was done. The previous dispositions come back
// when the guard ends (a second Ctrl-C after the computation returns behaves as usual).
#pragma once
#include <signal.h>

#include <atomic>
#include <initializer_list>
#include <vector>

namespace cuspidal {

class InterruptGuard {
 public:
  explicit InterruptGuard(std::initializer_list<int> signals = {SIGINT});
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>* stop_flag() const;
  bool interrupted() const { return stop_flag()->load(); }

 private:
  std::vector<std::pair<int, struct sigaction>> previous_;
};

}  // namespace cuspidal
