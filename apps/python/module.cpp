// The extension behind the Python module `cuspidal`: one function that runs a sub-command of
// the command line in this process and returns its exit status and its captured standard
// output and error. The Python side (cuspidal/__init__.py) builds the flags and reads the JSON,
// so the module answers with exactly the command line's keys and checks.
//
// The command runs on a thread of its own, the GIL released; the calling thread waits for it in
// steps of 50 ms and asks Python for its signals at each (PyErr_CheckSignals). A Ctrl-C there
// sets the command's stop flag (apps/cli/interrupt.hpp: EmbeddedStop; the command keeps
// Python's signal handlers, installs none) and the command stops at its next stop point
// (algebra/stop.hpp), within a fraction of a second; the Python exception the signal raised
// (KeyboardInterrupt) is then raised from here. A time limit (`timeout`) sets the same flag at
// its deadline, for the commands that have no --timeout of their own, and raises TimeoutError.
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

#include "apps/cli/commands.hpp"
#include "apps/cli/interrupt.hpp"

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

std::tuple<int, std::string, std::string> run(const std::vector<std::string>& argv, double timeout) {
  if (argv.empty()) throw std::invalid_argument("cuspidal: no command given");
  const cuspidal::Command* command = nullptr;
  for (const auto& c : cuspidal::commands())
    if (argv[0] == c.name) command = &c;
  if (!command) throw std::invalid_argument("cuspidal: unknown command '" + argv[0] + "'");
  if (!(timeout >= 0)) throw std::invalid_argument("timeout: must be >= 0 seconds, got " + std::to_string(timeout));
  const std::vector<std::string> args(argv.begin() + 1, argv.end());

  std::atomic<bool> stop{false};
  Outcome outcome;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::optional<py::error_already_set> raised;  // the exception a signal's Python handler raised
  bool timed_out = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        std::lock_guard<std::mutex> one(g_one_command);
        cuspidal::EmbeddedStop embedded(&stop);
        Capture capture;
        outcome.status = cuspidal::run_guarded(*command, args);
        outcome.out = capture.out();
        outcome.err = capture.err();
      } catch (...) {
        outcome.failure = std::current_exception();
      }
      std::lock_guard<std::mutex> hold(m);
      done = true;
      cv.notify_all();
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    for (;;) {
      {
        std::unique_lock<std::mutex> hold(m);
        if (cv.wait_for(hold, std::chrono::milliseconds(50), [&] { return done; })) break;
      }
      if (stop.load()) continue;  // asked already: wait for the command to stop
      if (timeout > 0 && std::chrono::steady_clock::now() >= deadline) {
        timed_out = true;
        stop = true;
        continue;
      }
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        raised.emplace();  // fetches (and clears) the pending exception, KeyboardInterrupt for a Ctrl-C
        stop = true;
      }
    }
    worker.join();
  }
  if (raised) throw std::move(*raised);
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
  m.attr("__version__") = CUSPIDAL_VERSION;
}
