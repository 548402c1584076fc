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

// Holds the signals back (blocked, kept pending) until an InterruptGuard for them is made: called
// first thing in main() for the commands that handle them, so that one arriving while the
// process starts, parses its flags or reads its input is not lost and does not kill it.
void block_stop_signals(std::initializer_list<int> signals);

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
