// A family of designs (issue 27, `cuspidal family`): one number of a design (a2, a3x, a3y, d1,
// d2, d3, or the platform's scale about B1) takes N exact values, and each member gets the exact
// classification over L1 that `cuspidal design` computes (apps/analyses/sweep/classification.hpp):
// one row per member, exact in L1 at the member's own value of the parameter, and nothing claimed
// between two values. Rows run side by side, each is appended to the output as one JSON line the
// moment it is done, and a killed run resumes from what the output holds (the appended output of
// apps/analyses/batch/lines_output.hpp). See docs/families.md.
#pragma once
#include <gmpxx.h>

#include <array>
#include <memory>
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/plot/plot.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {
namespace family {

// ---------------------------------------------------------------- the parameter

enum class Parameter { A2, A3x, A3y, D1, D2, D3, Scale };
// "a2", "a3x", "a3y", "d1", "d2", "d3", "scale".
const char* parameter_name(Parameter p);

constexpr long kMaxMembers = 10000;

// The values from + k (to - from) / (members - 1), k = 0 .. members - 1 (members = 1: from only).
struct Vary {
  Parameter parameter = Parameter::A3y;
  mpq_class from, to;
  long members = 1;
  std::vector<mpq_class> values() const;
};

// "NAME=FROM..TO:N" with exact FROM and TO, 1 <= N <= kMaxMembers, FROM < TO unless N = 1
// ("a3y=9..10.2:3", "scale=1/2..2:7", "d3=20.84..20.84:1"); InputError(field) otherwise.
Vary parse_vary(const std::string& text, const std::string& field);

// One member: the base with the parameter set to `value` (for scale: d1, d2, d3 times it).
struct Member {
  mpq_class value;
  std::string value_text;        // exact: the shortest decimal, else p/q
  GeometryInput input;           // the member's six numbers (the base's text where unchanged)
  std::optional<Geometry> geometry;
  std::string error;             // not a design (Geometry::from_strings's message, naming the field)
};
Member make_member(const Geometry& base, Parameter p, const mpq_class& value);

// The special classes a design belongs to, decided exactly from its numbers (the platform's B3 is
// (p, q) with q = sqrt(q^2) >= 0 in its frame, the base's A3 = (a3x, a3y)): "similar" (the base
// directly similar to the platform, A_i <-> B_i, ratio a2/d1 != 1: a3x d1 = a2 p and
// a3y d1 = a2 q, q > 0), "congruent" (the same with a2 = d1), "mirror-similar" /
// "mirror-congruent" (a3y d1 = -a2 q), "collinear-base" (a3y = 0), "flat-platform" (q = 0: no
// triangle, so none of the four before). Empty for a
// general design. The slice engine finds the singular lines alpha = 0, pi of a similar or
// congruent design on its own (elimination/special_lines.hpp); the tests check the two agree.
std::vector<std::string> special_classes(const Geometry& g);

// ---------------------------------------------------------------- rows

struct RowInterval {
  std::string L1_low, L1_high;  // exact strings; L1_high may be "inf"
  bool low_included = true, high_included = true;
  int count = -1;
  bool certified = false;
};

// One row, as written (line) and as read back from it.
struct Row {
  std::string line;              // the JSON line, without its newline (parse_row; run's rows leave it empty)
  std::string vary;              // the parameter's name
  mpq_class value;
  std::string value_text;
  std::array<std::string, 6> geometry;  // the member's six numbers as written in the row
  std::string error;             // an invalid member (no classification)
  std::vector<std::string> special;
  std::string L1_from, L1_to;    // the range of L1 classified
  bool certified = false;
  bool stopped_by_time = false;
  int max_count = -1;
  std::vector<RowInterval> intervals;
  std::vector<std::pair<std::string, std::string>> max_count_intervals;  // (L1_low, L1_high)
  std::string uncertified_reason;  // why not certified (empty when certified)
  std::string limits;            // the joint limits the row counted within (limits_key; empty: none)
  // The counts of the intervals in order (-1 for one not certified): the row's sequence.
  std::vector<int> counts() const;
  // The key of the row in an output: parameter and exact value (row_key).
  std::string key() const;
};

// The joint limits as a row compares them on --resume: "L2=10..30,L3=5..inf" with the bounds as
// written (empty: none).
std::string limits_key(const JointLimits& limits);

// "a3y=48/5": the parameter and the exact value, canonical (one key per value however spelled).
std::string row_key(Parameter p, const mpq_class& value);
// The member's six numbers as its row writes them (the shortest exact decimal, else p/q; a text
// that is no number as it is).
std::array<std::string, 6> written_geometry(const Member& m);

// The row of a member: its JSON line. `c` is the member's classification (null for an invalid
// member); its payload `design` is what `cuspidal design --json` writes for the member (`sweep`
// for a range of L1 other than (0, inf)), compacted to one line; ms: the row's wall time.
std::string row_line(const Member& m, Parameter p, const Classification* c, const ClassificationOptions& opt, double ms);
// The line of a member whose row failed for a reason other than its input (an internal error).
std::string failed_row_line(const Member& m, Parameter p, const std::string& why);
// A row read back; nullopt when the line is not a well-formed row.
std::optional<Row> parse_row(const std::string& line);

// ---------------------------------------------------------------- running a family

struct Request {
  Geometry base;
  std::string base_spec;         // --geometry as given (the figure's title)
  Vary vary;
  // The classification of every member: the range of L1, digits, route, and a time limit per row
  // (timeout_s). Its threads are chosen per row; its stop flag stops the family.
  ClassificationOptions classification;
  int threads = 1;               // rows side by side (a row alone on more threads uses them)
  std::string output;            // JSON Lines, one row per line; empty: no file
  bool resume = false;           // keep the rows the output holds, compute the others
  bool retry_timeouts = false;   // resume: compute again the rows stopped by the time limit
  batch::FsyncPolicy fsync = batch::FsyncPolicy::Periodic;
  std::function<void(long done, long total)> progress;  // rows of this run, called under a lock
};

struct Column;  // apps/analyses/family/column.hpp

struct Result {
  std::vector<Row> rows;         // the family's rows, by increasing value (this run's and the output's)
  long members = 0;
  long computed = 0;             // rows computed by this run
  long already_done = 0;         // rows found in the output
  long missing = 0;              // members without a row (the run was stopped)
  long stale_rows = 0;           // rows in the output of values outside this family
  long retried_timeouts = 0;     // rows stopped by the time limit, dropped to be computed again
  long dropped_torn_bytes = 0, dropped_invalid_lines = 0, dropped_duplicate_lines = 0;
  bool interrupted = false;
  double seconds = 0;
  // --at-L1 X: the column, exact in the parameter at L1 = X (classify_column); written under the
  // key `column` of the summary, as a section of the text, and marked on the map.
  std::shared_ptr<const Column> column;
};

// Runs the family; RunInputError for an output that cannot serve or a resumed output holding a
// row of another family at one of this family's values; std::runtime_error when the output
// cannot be written.
Result run(const Request& request);

// ---------------------------------------------------------------- the summary and the map

void write_summary_json(std::string* out, const Request& request, const Result& result);
void write_summary_text(std::string* out, const Request& request, const Result& result);

// x = L1 (a plain axis), y = the parameter, colour = count: each row a band at its value (every
// interval at least a few pixels wide), the area between rows pale (not computed).
plot::Figure family_map(const Request& request, const Result& result);
bool plot_family(const Request& request, const Result& result, const std::string& path, std::string* why);

}  // namespace family
}  // namespace cuspidal
