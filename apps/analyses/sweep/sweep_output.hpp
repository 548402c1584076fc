// The sweep's outputs: the JSON object of `sweep --json` (a contract), the CSV of slices and
// the readable text.
#pragma once
#include <string>

#include "apps/analyses/sweep/sweep.hpp"

namespace cuspidal {

struct SweepOutputInfo {
  const Geometry* geometry = nullptr;
  std::string from, to;  // exact strings, empty when not given
  RouteChoice route = RouteChoice::Auto;
  std::string rel_tol;
  int threads = 1;
};
void write_sweep_json(std::string* out, const SweepResult& r, const SweepOutputInfo& info, bool with_timings = true);
void write_sweep_csv(std::string* out, const SweepResult& r);
// The transitions (L1_low,L1_high,count_below,count_above,certified,located,method) and the
// intervals of constant count (L1_low,L1_high,count,certified,samples,method) as CSV.
void write_sweep_transitions_csv(std::string* out, const SweepResult& r);
void write_sweep_intervals_csv(std::string* out, const SweepResult& r);
void write_sweep_text(std::string* out, const SweepResult& r, const SweepOutputInfo& info);

}  // namespace cuspidal
