// Design records of a batch (issue 27, docs/batch.md "Design records"): a record whose L1 is
// "all" asks for the classification over L1 of `cuspidal design` (or, with `from`/`to`, of
// `cuspidal sweep --method critical-values` on that range) instead of slices. Its one output line
// carries that classification as `design --json` writes it (write_classification_json, on one
// line) under the key `design`, with a summary beside it (max_count, interval_count, certified,
// stopped_by_time) for scans, the CSV form and the run's summary. Everything else (one line per
// record, resume, shards, merge, worker processes, timeouts) is the batch's own machinery.
#pragma once
#include <string>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/sweep/classification.hpp"

namespace cuspidal {
namespace batch {

// The L1 spelling of a design record (and the L1 of its output line's key).
constexpr const char* kDesignL1 = "all";

// The range of a design record from its keys `from` (>= 0; default 0) and `to` (> from, or
// "inf"; default inf), strings or JSON numbers, an empty string meaning the default (an empty
// CSV cell); with the record's limits, L1's joint range must leave an interval of it. Throws
// InputError naming the key (from, to, limits).
DesignRange parse_design_range(const json::Value& record, const std::optional<JointLimits>& limits);

// The classification a design record asks for: its range and limits, design's defaults
// (digits 12, one thread), the batch's --route, and the batch's --timeout as the
// classification's own time limit (it then stops itself and says what is undecided).
ClassificationOptions design_options(const Record& r, const CuspOptions& engine, double timeout_s);

// The record's line: id, line, geometry, L1 ("all"), from/to when given, limits when given,
// max_count, interval_count, certified, stopped_by_time, uncertified_reason when not certified,
// design (the classification's JSON, compacted), time_ms.
std::string design_line(const Record& r, const Classification& c, const ClassificationOptions& options, double ms);

// The classification of a design record, computed (in a worker): its line. Throws as the
// classification does (the runner turns that into an error line).
std::string compute_design_line(const Record& r, const CuspOptions& engine, double timeout_s);

// How long after --timeout S the worker of a design record is killed when the classification
// has not stopped itself (it polls its deadline; this is the safety net): S / 10 + 5 s.
double design_kill_after_s(double timeout_s);

// A line with the timings removed (its time_ms and a design's timings_ms): two runs of one input
// give lines equal under it (merge compares results so).
std::string without_timings(const std::string& line);

}  // namespace batch
}  // namespace cuspidal
