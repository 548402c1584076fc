// The command line's own pieces: flag parsing and the exit-status convention (2 = bad input,
// named field). Geometry and number input live in apps/io/geometry_input.hpp.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "algebra/exact_number.hpp"
#include "apps/io/geometry_input.hpp"
#include "elimination/route.hpp"

namespace cuspidal {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// --key value, --key=value and boolean --key. Unknown keys are errors.
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
       const std::set<std::string>& boolean);
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string get(const std::string& k) const;  // InputError when missing
  std::string get_or(const std::string& k, const std::string& fallback) const;
  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  int get_int(const std::string& k, int fallback, int lo, int hi) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

// --route auto|paper|whitney (default auto).
RouteChoice route_flag(const Args& args);

}  // namespace cuspidal
