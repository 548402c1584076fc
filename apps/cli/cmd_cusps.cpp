#include <iostream>

#include "algebra/parallel.hpp"
#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/io/geometry_input.hpp"
#include "apps/engine/cusp_report.hpp"

namespace cuspidal {

int run_cusps(const std::vector<std::string>& argv) {
  FlagSet flags("cusps");
  std::string geometry, L1_text, digits, route, threads;
  bool json = false, explain = false;
  flags.text("--geometry", geometry, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--L1", L1_text, "the slice's leg length L1, an exact number (14.98, 1498/100)")->required();
  flags.text("--digits", digits, "significant digits of the cusp coordinates, 1 to 1000", "15");
  flags.text("--route", route, "elimination route: auto, paper or whitney", "auto");
  flags.text("--threads", threads, "threads of the engine, 1 to 64", "2");
  flags.boolean("--json", json, "write the report as JSON");
  flags.boolean("--explain", explain, "explain the certification in the table");
  if (!flags.parse_args(argv)) return kExitOk;
  CuspOptions opt;
  opt.threads = int_flag(flags, "--threads", threads, 2, 1, 64);
  // The engine's threads start now: a CPU that was idle wakes up while the input is read.
  WorkerPool workers(opt.threads);
  const Geometry g = resolve_geometry(geometry, "--geometry");
  const mpq_class L1 = parse_leg_length(L1_text, "--L1");
  opt.digits = int_flag(flags, "--digits", digits, 15, 1, 1000);
  opt.route = route_flag(route);
  const CuspReport r = compute_cusps(g, L1, L1_text, opt);
  if (json) {
    json::Writer w;
    write_cusp_report_json(w, r, g);
    std::cout << w.str() << "\n";
  } else {
    print_cusp_table(std::cout, r, explain);
  }
  return kExitOk;
}

}  // namespace cuspidal
