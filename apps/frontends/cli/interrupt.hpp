// The one signal guard of the command line. While a guard lives, the given signals set its
// stop flag instead of killing the process; the long computations (sweep, batch) poll the flag,
// finish or abandon their work and return what was done. The previous dispositions come back
// when the guard ends (a second Ctrl-C after the computation returns behaves as usual).
// Outside a guard, SIGINT, SIGTERM and SIGHUP end the process as usual, after removing the
// temporary files it is writing (end_with_temporaries_removed).
#pragma once
#include <signal.h>

#include <atomic>
#include <initializer_list>
#include <string>
#include <vector>

#include "algebra/stop.hpp"

namespace cuspidal {

// Holds the signals back (blocked, kept pending) until an InterruptGuard for them is made: called
// first thing in main() for the commands that handle them, so that one arriving while the
// process starts, parses its flags or reads its input is not lost and does not kill it.
void block_stop_signals(std::initializer_list<int> signals);

// From now on the signals, when no guard holds them, remove the temporary files of the writes in
// progress (files::ReplacementFile: the output of generate, path --animate, curves --out, the
// figures, merge) and then end the process by the same signal, with its usual status (130 for
// SIGINT, 143 for SIGTERM, 129 for SIGHUP): a Ctrl-C during a write leaves no FILE.tmp-PID
// behind. A signal the process was started with ignored (nohup, a background job of a script)
// stays ignored. Called first thing in main() for every command.
void end_with_temporaries_removed(std::initializer_list<int> signals);

// The end of a run that a stop request cut short (why != None): the message on stderr, and the
// exit status: 130 for a signal (as a shell reports one), 0 for the time limit (the output says
// what is undecided). kExitOk when it was not stopped.
int stopped_status(const std::string& command, StopToken::Why why);

class InterruptGuard {
 public:
  explicit InterruptGuard(std::initializer_list<int> signals = {SIGINT});
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>* stop_flag() const { return flag_; }
  bool interrupted() const { return stop_flag()->load(); }

 private:
  const std::atomic<bool>* flag_;
  bool embedded_ = false;
  std::vector<std::pair<int, struct sigaction>> previous_;
};

// A program that embeds the commands and keeps its own signal handlers (the Python module):
// while an EmbeddedStop lives on a thread, the InterruptGuards made on that thread install no
// handler and hand out `flag` as their stop flag; the embedding sets it (Python's Ctrl-C, seen
// by the interpreter's thread) and the command stops as on a signal.
class EmbeddedStop {
 public:
  explicit EmbeddedStop(const std::atomic<bool>* flag);
  ~EmbeddedStop();
  EmbeddedStop(const EmbeddedStop&) = delete;
  EmbeddedStop& operator=(const EmbeddedStop&) = delete;

 private:
  const std::atomic<bool>* outer_;
};

}  // namespace cuspidal
