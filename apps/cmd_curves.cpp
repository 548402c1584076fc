// Placeholder until the sub-command lands: says so and exits 1 (never a silent success).
#include <iostream>

#include "apps/commands.hpp"

namespace cuspidal {

int run_curves(const std::vector<std::string>&) {
  std::cerr << "cuspidal curves: not implemented yet\n";
  return 1;
}

}  // namespace cuspidal
