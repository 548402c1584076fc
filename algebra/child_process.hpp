// One long library call made stoppable: a single call into FLINT or Arb (an exact gcd or a root
// isolation of a polynomial of degree ~800 with 10^4-digit coefficients, as nearly special designs
// produce) can run for minutes and cannot be interrupted from inside. A process can: the call runs
// in a forked child while the caller polls its stop token (algebra/stop.hpp), and a stop kills
// the child within the polling interval. The answer does not depend on where it was computed.
#pragma once
#include <functional>
#include <string>

namespace cuspidal {

// Runs work() in a child process and returns the text it produced. While it runs, the calling
// thread checks its stop token every 20 ms; a stop kills the child (SIGKILL) and throws Stopped.
// Throws std::runtime_error with the child's message when work() threw, or when the child died.
// In the child, parallel_for starts threads of its own (the caller's WorkerPool does not exist
// there).
// report(text) in the child reaches on_report(text) in the caller's thread (a progress line).
using ChildReport = std::function<void(const std::string&)>;
std::string run_in_child(const std::function<std::string(const ChildReport& report)>& work,
                         const ChildReport& on_report = {});

}  // namespace cuspidal
