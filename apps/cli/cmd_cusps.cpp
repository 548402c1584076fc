#include <iostream>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/engine/cusp_report.hpp"

namespace cuspidal {

int run_cusps(const std::vector<std::string>& argv) {
  Args args(argv, {"geometry", "L1", "digits", "route", "threads"}, {"json", "explain"});
  const Geometry g = resolve_geometry(args.get("geometry"));
  const std::string L1_text = args.get("L1");
  const mpq_class L1 = parse_leg_length(L1_text, "--L1");
  CuspOptions opt;
  opt.digits = args.get_int("digits", 15, 1, 1000);
  opt.route = route_flag(args);
  opt.threads = args.get_int("threads", 2, 1, 64);
  const CuspReport r = compute_cusps(g, L1, L1_text, opt);
  if (args.flag("json")) {
    json::Writer w;
    write_cusp_report_json(w, r, g);
    std::cout << w.str() << "\n";
  } else {
    print_cusp_table(std::cout, r, args.flag("explain"));
  }
  return kExitOk;
}

}  // namespace cuspidal
