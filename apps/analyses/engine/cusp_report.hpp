// Output of a CuspReport: the JSON object of `cusps --json` (a contract: keys are checked from
// outside), the readable table, and the --explain log.
#pragma once
#include <ostream>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/json.hpp"

namespace cuspidal {

void write_cusp_points_json(json::Writer& w, const CuspReport& r);
void write_cusp_report_json(json::Writer& w, const CuspReport& r, const Geometry& g, bool with_timings = true);
void print_cusp_table(std::ostream& out, const CuspReport& r, bool explain);

}  // namespace cuspidal
