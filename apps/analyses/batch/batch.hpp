// The pieces of `cuspidal batch`, `merge` and `generate` (docs/batch.md is the contract):
// input records (JSON Lines or CSV, one record per line, bad lines become error records),
// the output lines and their keys (line, id, L1), the scan of an existing output for
// resume, shards, the seeded generator of random valid geometries, and the runner
// (a single-threaded parent that forks one worker process per slice, so that a hung or
// crashing slice is abandoned without harm, and that alone appends whole lines to the output).
#pragma once
#include <gmpxx.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <istream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/json.hpp"
#include "kinematics/geometry.hpp"
#include "kinematics/joint_limits.hpp"

namespace cuspidal {
namespace batch {

// ---------------------------------------------------------------- input records

enum class Format { Auto, JsonLines, Csv };
// "auto", "jsonl" (also "json", "ndjson") or "csv"; InputError(field) otherwise.
Format parse_format(const std::string& text, const std::string& field);

struct Slice {
  std::string L1_text;  // as written (or the canonical exact value for range members)
  mpq_class L1;
};

// The range of L1 of a design record (design_records.hpp): from (0 unless given) to `to` (none:
// infinity), with the spellings given (empty: not given).
struct DesignRange {
  mpq_class from = 0;
  std::optional<mpq_class> to;
  std::string from_text, to_text;
};

struct Record {
  long line = 0;          // 1-based line number in the input file
  std::string id_json;    // the id as JSON text ("\"g1\"" or "17"); empty when unreadable
  std::string error;      // non-empty: a bad record (the reason, naming the field)
  std::optional<Geometry> geometry;
  std::vector<Slice> slices;
  // The record's "limits" (the JSON form of limits_from_json, or the --limits spelling as a
  // string; a CSV input's optional `limits` column): its results judge the cusps against them.
  std::optional<JointLimits> limits;
  // "L1": "all": a design record (design_records.hpp): the classification over L1 of `design`
  // instead of slices; its one Slice is {"all", 0}, the key of its one output line.
  std::optional<DesignRange> design;
  bool ok() const { return error.empty(); }
};

struct Input {
  Format format = Format::JsonLines;
  std::vector<Record> records;  // one per non-blank line, in file order (CSV: header excluded)
  long blank_lines = 0;         // ignored
  bool interrupted = false;     // parsing stopped by the stop flag: records is incomplete
  size_t slices = 0;            // of all records
};

// Never throws for a bad record (it becomes Record::error); throws RunInputError(InputFile)
// only for the file as a whole (unreadable, CSV header without a required column).
// stop (optional) is polled while the records are parsed: once set, parsing ends early with
// Input::interrupted (a SIGTERM while a large input is read). shard (optional): only the lines
// of that shard become records (the others are not parsed: a shard of a big input costs its
// share of the memory and the time, not the whole). read_input reads a line at a time and keeps
// only the records' text: its memory is the records', however many blank lines there are.
struct Shard;
// The records one run (one shard) may hold: about 650 MB of them.
constexpr size_t kMaxRecordsPerRun = 500000;
Input parse_input(const std::string& bytes, Format format, const std::string& name_for_detection = "",
                  const std::atomic<bool>* stop = nullptr, const Shard* shard = nullptr);
Input read_input(const std::string& path, Format format, const std::atomic<bool>* stop = nullptr,
                 const Shard* shard = nullptr);

// One JSON Lines record; never throws.
Record record_from_json_line(const std::string& text, long line);
// A JSON object already parsed (JSON Lines) or built from a CSV row; never throws.
Record record_from_value(const json::Value& v, long line);

// L1: a string or number, a list of them, or a range {"from", "to", "slices"}; duplicates (same
// exact value) are dropped, the first spelling kept. Throws InputError(field).
std::vector<Slice> parse_L1_spec(const json::Value& v, const std::string& field);
// A record's L1 list or range (a finer grid over L1 is sweep's business); and the slices one
// run holds (about 120 bytes each: 600 MB at the limit; a bigger input is run as shards).
constexpr long kMaxSlicesPerRecord = 10000;
constexpr size_t kMaxSlicesPerRun = 5000000;

// Strict UTF-8 (no overlongs, no surrogates, <= U+10FFFF). bad_offset: first bad byte.
bool valid_utf8(const std::string& s, size_t* bad_offset = nullptr);

// Splits one CSV line (RFC 4180 quotes, "" inside quotes); throws InputError("csv", ...).
std::vector<std::string> split_csv_line(const std::string& line);

// ---------------------------------------------------------------- output lines

enum class Kind { Result, Error, Timeout };

struct Key {
  long line = 0;
  std::string id_json;  // empty when the record's id was unreadable
  bool has_L1 = false;
  std::string L1;
  bool operator<(const Key& o) const;
  bool operator==(const Key& o) const;
};

struct OutputLine {
  Key key;
  Kind kind = Kind::Result;
  long count = -1;         // a design line: its max_count
  bool certified = false;
  bool design = false;     // a design record's line (a classification stopped by the time limit
                           // is Kind::Timeout: its record's timeout, retried by --retry-timeouts)
};

// nullopt when the text is not a complete, well-formed batch output line.
std::optional<OutputLine> parse_output_line(const std::string& text);

// The key of a record-level error and of a slice.
Key record_key(const Record& r);
Key slice_key(const Record& r, const Slice& s);

// One compact JSON object, no newline. With the record's limits and the judgement of the cusps
// against them: `limits`, `count_within_limits`, each cusp's `within_limits` (and its reason),
// `certified` false when one is undecided (docs/batch.md).
std::string result_line(const Record& r, const Slice& s, const CuspReport& rep, double ms,
                        const LimitsJudgement* within = nullptr);
std::string error_line(long line, const std::string& id_json, const std::string* L1, const std::string& error);
std::string timeout_line(const Record& r, const Slice& s, double timeout_s, double ms);

// Orders keys as merge writes them: by input line, record errors first, then L1 by exact
// value (then spelling, then id).
bool merge_order(const Key& a, const Key& b);

// ---------------------------------------------------------------- shards

struct Shard {
  long k = 1, n = 1;
  // The record on input line `line` belongs to shard ((line - 1) mod n) + 1.
  bool contains(long line) const { return (line - 1) % n == k - 1; }
};
Shard parse_shard(const std::string& text, const std::string& field);  // "K/N", 1 <= K <= N; InputError(field)

// ---------------------------------------------------------------- existing output (resume)

struct ScannedLine {
  std::string text;  // without the newline
  OutputLine parsed;
};

struct ExistingOutput {
  std::vector<ScannedLine> lines;  // complete, well-formed, first occurrence of each key, in file order
  unsigned long long complete_bytes = 0;  // bytes up to and including the last newline
  unsigned long long total_bytes = 0;
  long invalid_lines = 0;    // complete lines that are not batch records (dropped on resume)
  long duplicate_lines = 0;  // complete lines whose key was already seen (dropped on resume)
  bool torn_tail() const { return total_bytes > complete_bytes; }
  bool clean() const { return invalid_lines == 0 && duplicate_lines == 0; }
};
ExistingOutput scan_output(std::istream& in);

// An ExistingOutput built a complete line at a time (scan_output is it over a stream; a resumed
// CSV output gives it the JSON lines of its rows). The bytes are the caller's to count.
class OutputScan {
 public:
  void add(const std::string& line);  // a complete line, without its newline
  ExistingOutput& output() { return out_; }

 private:
  ExistingOutput out_;
  std::set<Key> seen_;
};

// ---------------------------------------------------------------- generate

struct GeneratedGeometry {
  std::string id;
  std::array<std::string, 6> text;  // a2, a3x, a3y, d1, d2, d3: exact 2-decimal strings
  std::string L1;                   // 2-decimal string (when no L1 is imposed)
};
// Deterministic for a seed on every platform (own splitmix64, no std:: distributions):
// a2 in [10, 20], a3x in [-5, 15], a3y in [5, 15], d_i in [10, 25] with the strict triangle
// inequality (a proper platform triangle), L1 in [10, 25] — the sizes of zein2006.
std::vector<GeneratedGeometry> generate_geometries(long count, std::uint64_t seed);
// The same records one at a time (constant memory, for `generate --count` in the millions).
void for_each_generated_geometry(long count, std::uint64_t seed, const std::function<void(const GeneratedGeometry&)>& emit);
// One JSON Lines record; L1_json: raw JSON for the L1 value (empty: the geometry's own L1).
std::string generated_json_line(const GeneratedGeometry& g, const std::string& L1_json = "");

// ---------------------------------------------------------------- the runner

enum class FsyncPolicy { Always, Periodic, Never };

// How far a run is, for a progress display.
struct Progress {
  long finished = 0, total = 0;  // output lines of this run's work
  long computed = 0;             // slices run by workers so far
  long errors = 0, timeouts = 0; // in the whole output so far
  double seconds = 0;
};

struct Options {
  std::string input, output;
  Format format = Format::Auto;
  int threads = 1;
  double timeout_s = 0;  // 0: no limit (a design record's classification stops itself then)
  bool resume = false;
  bool retry_timeouts = false;  // resume: compute the timeouts in the output again
  bool retry_errors = false;    // resume: compute the errors in the output again
  Shard shard;
  CuspOptions cusp;
  FsyncPolicy fsync = FsyncPolicy::Periodic;
  long memory_limit_mb = 0;  // 0: none; else RLIMIT_AS of each worker
  // Set (e.g. by a signal): kill the workers, keep the whole lines written, return.
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const Progress&)> progress;  // called from run's thread, often
};

struct Stats {
  long records = 0;          // records (non-blank lines) of this shard
  long bad_records = 0;
  long slices = 0;           // slices of this shard's good records (a design record counts one)
  long designs = 0;          // design records among them
  long already_done = 0;     // slices found in the output on resume
  long computed = 0;         // slices run by this invocation
  long dropped_torn_bytes = 0, dropped_invalid_lines = 0, dropped_duplicate_lines = 0;
  long stale_lines = 0;      // lines in the output that match no key of this run
  // The whole output at the end:
  long out_results = 0, out_certified = 0, out_errors = 0, out_timeouts = 0;
  std::map<long, long> histogram;  // count -> number of results (slices)
  long out_designs = 0;            // design lines among the results and timeouts
  std::map<long, long> design_histogram;  // max_count -> number of design results
  double seconds = 0;
  bool interrupted = false;
};

// Which of a run's inputs is bad, in the batch's own terms (apps/frontends/cli names the flag).
enum class RunInput { InputFile, OutputFile, Resume };
class RunInputError : public InputError {
 public:
  RunInputError(RunInput which, const std::string& problem);
  RunInput which() const { return which_; }
  const std::string& problem() const { return problem_; }

 private:
  RunInput which_;
  std::string problem_;
};

// Runs a batch; throws RunInputError for a bad input or output file, std::runtime_error when
// the output cannot be written.
Stats run(const Options& opt);

// Number of CPUs this process may use (sched_getaffinity), at least 1.
int available_cpus();

}  // namespace batch
}  // namespace cuspidal
