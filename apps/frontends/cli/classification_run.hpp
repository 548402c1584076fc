// The one front end of the classification over L1 (apps/analyses/sweep/classification.hpp): `design`
// (L1 in (0, inf)) and `sweep --method critical-values` (a range) are the same computation,
// spelled two ways for users; both end here.
#pragma once
#include <string>

#include "apps/frontends/cli/args.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

// The flags the two spellings share, read into options (range aside).
struct ClassificationFlags {
  std::string digits, threads, route, timeout;
  bool at_events = false;
  std::string limits;  // --limits as given (empty: the geometry file's, else none)
  std::string spec;    // --geometry as given (a file may carry "limits")
};
ClassificationOptions classification_options(const FlagSet& flags, const ClassificationFlags& f);

struct ClassificationRun {
  std::string command;  // "design" or "sweep": the JSON's "command" and the messages' prefix
  std::string spec;     // --geometry as given: the chart's title
  bool json = false;
  bool csv = false;  // the intervals as CSV (write_classification_csv) instead of the text
  std::string plot_path;  // empty: no chart
  std::string export_path;  // empty: no export (design --export: the exact polynomials)
  std::string command_line; // for the export's header
  std::string progress_flag;
  bool no_progress = false;
};

// Runs the classification (Ctrl-C and SIGTERM stop it; InputError naming --limits when L1's joint
// range leaves nothing of the range), writes it to stdout (text or JSON) and
// the chart; the exit status: 0, 130 when interrupted, kExitInternal when the chart fails.
int run_classification(const Geometry& g, ClassificationOptions opt, const ClassificationRun& run);

}  // namespace cuspidal
