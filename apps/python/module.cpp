// The extension behind the Python module `cuspidal`: one function that runs a sub-command of
// the command line in this process and returns its exit status and its captured standard
// output and error. The Python side (cuspidal/__init__.py) builds the flags and reads the JSON,
// so the module answers with exactly the command line's keys and checks.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "apps/cli/commands.hpp"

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

// The GIL stays held: the capture redirects process-wide streams, so calls are serialised.
std::tuple<int, std::string, std::string> run(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("cuspidal: no command given");
  for (const auto& c : cuspidal::commands())
    if (argv[0] == c.name) {
      Capture capture;
      const int status = cuspidal::run_guarded(c, std::vector<std::string>(argv.begin() + 1, argv.end()));
      return {status, capture.out(), capture.err()};
    }
  throw std::invalid_argument("cuspidal: unknown command '" + argv[0] + "'");
}

}  // namespace

PYBIND11_MODULE(_cuspidal, m) {
  m.doc() = "cuspidal's command line, run in process (use the functions of the cuspidal package)";
  m.def("run", &run, py::arg("argv"),
        "Runs `cuspidal ARGV...` in this process: (exit status, standard output, standard error).");
  m.attr("__version__") = CUSPIDAL_VERSION;
}
