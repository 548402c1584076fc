#include "apps/frontends/cli/commands.hpp"

#include <iostream>
#include <new>

#include "apps/frontends/cli/args.hpp"

namespace cuspidal {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"cusps", "certified cusp points of one slice L1 = const", run_cusps},
      {"dk", "certified direct kinematics at a joint point (L1, L2, L3)", run_dk},
      {"curves", "singular curves of a slice, regions and cusps, as SVG/PNG/CSV/JSON", run_curves},
      {"path", "certified non-singular paths between the assembly modes of a joint point (around cusps)", run_path},
      {"sweep", "certified cusp count as a function of L1, with located transitions", run_sweep},
      {"design", "the complete certified cusp classification of a design over every L1 > 0", run_design},
      {"family", "one number of a design over exact values: each member classified over L1, resumable rows, a map",
       run_family},
      {"batch", "batch verification of many geometries (JSON Lines/CSV), resumable, shardable", run_batch},
      {"merge", "join the outputs of batch shards", run_merge},
      {"generate", "seeded random valid geometries for screening and tests", run_generate},
  };
  return list;
}

std::string summary_of(const std::string& name) {
  for (const auto& c : commands())
    if (name == c.name) return c.summary;
  return "";
}

int run_guarded(const Command& c, const std::vector<std::string>& args) {
  try {
    return c.run(args);
  } catch (const InputError& e) {
    std::cerr << "cuspidal " << c.name << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "cuspidal " << c.name << ": out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "cuspidal " << c.name << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace cuspidal
