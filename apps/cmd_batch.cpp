// Placeholder until the sub-command lands: says so and exits 1 (never a silent success).
#include <iostream>

#include "apps/commands.hpp"

namespace cuspidal {

int run_batch(const std::vector<std::string>&) {
  std::cerr << "cuspidal batch: not implemented yet\n";
  return 1;
}

}  // namespace cuspidal
