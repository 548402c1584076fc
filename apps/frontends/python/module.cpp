// The extension behind the Python module `cuspidal`: one function that runs a sub-command of
// the command line in this process and returns its exit status and its captured standard
// output and error. The Python side (cuspidal/__init__.py) builds the flags and reads the JSON,
// so the module answers with exactly the command line's keys and checks.
//
// The command runs on a thread of its own, the GIL released; the calling thread waits for it in
// steps of 50 ms and asks Python for its signals at each (PyErr_CheckSignals). A Ctrl-C there
// sets the command's stop flag (apps/frontends/cli/interrupt.hpp: EmbeddedStop; the command keeps
// Python's signal handlers, installs none) and the command stops at its next stop point
// (algebra/stop.hpp), within a fraction of a second; the Python exception the signal raised
// (KeyboardInterrupt) is then raised from here. A command whose stop point is further away (one
// call of Arb's root finder on a polynomial of high degree can take a second) is left to reach
// it on its own thread after 0.3 s: the KeyboardInterrupt is raised at once, the next call
// waits for it to end (one command at a time), and so does the interpreter's exit (wait_idle,
// registered with atexit). A time limit (`timeout`) sets the same flag at its deadline, for the
// commands that have no --timeout of their own, and raises TimeoutError.
// Whatever the command throws, on whichever of its threads (parallel_for hands a worker's
// exception to the command's thread), reaches Python as an exception: nothing ends the process.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"

namespace py = pybind11;

namespace {

// std::cout and std::cerr into strings for the lifetime of the object (restored on unwind).
class Capture {
 public:
  Capture() : out_(std::cout.rdbuf(o_.rdbuf())), err_(std::cerr.rdbuf(e_.rdbuf())) {}
  ~Capture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  std::string out() const { return o_.str(); }
  std::string err() const { return e_.str(); }

 private:
  std::ostringstream o_, e_;
  std::streambuf* out_;
  std::streambuf* err_;
};

// The capture redirects process-wide streams: one command at a time (a second Python thread's
// call waits here, its own Ctrl-C still answered).
std::mutex g_one_command;

struct Outcome {
  int status = 0;
  std::string out, err;
  std::exception_ptr failure;  // anything the command let out (run_guarded catches the rest)
};

// What the command's thread and its caller share; the thread holds it too, so that a caller
// given its KeyboardInterrupt before the command stopped can return.
struct Call {
  std::atomic<bool> stop{false};
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  Outcome outcome;
};

// Commands still running (stopping) on their threads, for wait_idle.
std::mutex g_live_lock;
std::condition_variable g_live_cv;
int g_live = 0;

// Waits until no command runs (at most `seconds`); true when none does.
bool wait_idle(double seconds) {
  py::gil_scoped_release release;
  std::unique_lock<std::mutex> hold(g_live_lock);
  return g_live_cv.wait_for(hold, std::chrono::duration<double>(seconds), [] { return g_live == 0; });
}

std::tuple<int, std::string, std::string> run(const std::vector<std::string>& argv, double timeout) {
  if (argv.empty()) throw std::invalid_argument("cuspidal: no command given");
  const cuspidal::Command* command = nullptr;
  for (const auto& c : cuspidal::commands())
    if (argv[0] == c.name) command = &c;
  if (!command) throw std::invalid_argument("cuspidal: unknown command '" + argv[0] + "'");
  if (!(timeout >= 0)) throw std::invalid_argument("timeout: must be >= 0 seconds, got " + std::to_string(timeout));
  const std::vector<std::string> args(argv.begin() + 1, argv.end());

  auto call = std::make_shared<Call>();
  std::optional<py::error_already_set> raised;  // the exception a signal's Python handler raised
  bool timed_out = false;
  {
    py::gil_scoped_release release;
    {
      std::lock_guard<std::mutex> hold(g_live_lock);
      ++g_live;
    }
    std::thread worker([call, command, args] {
      Outcome& outcome = call->outcome;
      try {
        std::lock_guard<std::mutex> one(g_one_command);
        cuspidal::EmbeddedStop embedded(&call->stop);
        Capture capture;
        outcome.status = cuspidal::run_guarded(*command, args);
        outcome.out = capture.out();
        outcome.err = capture.err();
      } catch (...) {
        outcome.failure = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> hold(call->m);
        call->done = true;
        call->cv.notify_all();
      }
      std::lock_guard<std::mutex> hold(g_live_lock);
      --g_live;
      g_live_cv.notify_all();
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    std::chrono::steady_clock::time_point interrupted_at{};
    bool finished = false;
    for (;;) {
      {
        std::unique_lock<std::mutex> hold(call->m);
        if (call->cv.wait_for(hold, std::chrono::milliseconds(50), [&] { return call->done; })) {
          finished = true;
          break;
        }
      }
      if (raised) {
        // Asked by a signal: the command has 0.3 s to stop, then the caller gets its exception.
        if (std::chrono::steady_clock::now() - interrupted_at > std::chrono::milliseconds(300)) break;
        continue;
      }
      if (call->stop.load()) continue;  // the time limit: wait for the command's answer
      if (timeout > 0 && std::chrono::steady_clock::now() >= deadline) {
        timed_out = true;
        call->stop = true;
        continue;
      }
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        raised.emplace();  // fetches (and clears) the pending exception, KeyboardInterrupt for a Ctrl-C
        call->stop = true;
        interrupted_at = std::chrono::steady_clock::now();
      }
    }
    if (finished) worker.join();
    else worker.detach();  // still stopping: it ends on its own (wait_idle)
  }
  if (raised) throw std::move(*raised);
  const Outcome& outcome = call->outcome;
  if (outcome.failure) {
    try {
      std::rethrow_exception(outcome.failure);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cuspidal ") + command->name + ": internal error: " + e.what());
    } catch (...) {
      throw std::runtime_error(std::string("cuspidal ") + command->name + ": internal error (an unknown exception)");
    }
  }
  if (timed_out && outcome.status == 130) {
    std::ostringstream why;
    why << "cuspidal " << argv[0] << ": stopped by timeout=" << timeout << " s; nothing is returned";
    PyErr_SetString(PyExc_TimeoutError, why.str().c_str());
    throw py::error_already_set();
  }
  return {outcome.status, outcome.out, outcome.err};
}

}  // namespace

PYBIND11_MODULE(_cuspidal, m) {
  m.doc() = "cuspidal's command line, run in process (use the functions of the cuspidal package)";
  m.def("run", &run, py::arg("argv"), py::arg("timeout") = 0.0,
        "Runs `cuspidal ARGV...` in this process: (exit status, standard output, standard error). "
        "Ctrl-C stops it within a fraction of a second (KeyboardInterrupt); timeout > 0 stops it "
        "after that many seconds (TimeoutError), for the commands without a --timeout of their own.");
  m.def("wait_idle", &wait_idle, py::arg("seconds"),
        "Waits (at most `seconds`) for a command still stopping after a KeyboardInterrupt; True when none runs.");
  m.attr("__version__") = CUSPIDAL_VERSION;
}
