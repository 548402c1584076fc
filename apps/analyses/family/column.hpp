// A column of a family map (issue 27, `cuspidal family --at-L1 X`, docs/families.md, "Columns"):
// at a fixed L1 = X, the number of cusps as a function of the design parameter, every value of
// the parameter's range decided, by the critical-value method of the classification over L1
// (apps/analyses/sweep/classification.hpp) with the parameter u in place of L1: Q(t1, u) built
// and proved by the slice family of elimination/parameter_family.hpp, its critical polynomials
// in u (discriminant, seam, loci, content) and the special members (a collinear base, coincident
// base points, a base similar to the platform: polynomial conditions in u) as critical values,
// the slice engine's count on the member design at L1 = X in each gap and at each rational
// critical value. Supported: a2, a3x, a3y and scale; d1, d2, d3 are refused (the field K moves).
#pragma once
#include <gmpxx.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/analyses/family/family.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/edges/plot/plot.hpp"
#include "elimination/parameter_family.hpp"

namespace cuspidal {
namespace family {

// The variable of a column for a parameter; nullopt with *why_not for d1, d2, d3.
std::optional<DesignVariable> column_variable(Parameter p, std::string* why_not);

struct ColumnRequest {
  explicit ColumnRequest(Geometry g) : base(std::move(g)) {}
  Geometry base;
  Parameter parameter = Parameter::A3y;
  mpq_class from, to;     // the family's range of the parameter (closed), from < to
  mpq_class L1;           // X > 0
  int digits = 12;        // of the critical values' isolating intervals
  int threads = 1;
  RouteChoice route = RouteChoice::Auto;
  const std::atomic<bool>* stop = nullptr;
  double timeout_s = 0;
};

// One piece of the column in the parameter's own units (for scale: s, not u = 1/s), increasing.
struct ColumnInterval {
  mpq_class lo, hi;
  bool lo_included = true, hi_included = true;
  int count = -1;
  bool certified = false;
  // Critical values inside whose own count is not decided: their brackets in the parameter.
  std::vector<std::pair<mpq_class, mpq_class>> undecided;
  std::vector<std::string> undecided_reasons;
  std::vector<mpq_class> samples;  // where the engine counted (values of the parameter)
};

struct ColumnCritical {
  mpq_class lo, hi;  // the bracket in the parameter (lo == hi: exact)
  std::vector<std::string> kinds;
  long degree = 0;
  bool certified = false;
  int count = -1;
  std::string reason;
  int count_below = -1, count_above = -1;  // the gaps' counts on either side (-1: not certified)
};

struct Column {
  std::string variable;   // "a2", "a3x", "a3y", "scale"
  mpq_class L1, from, to;
  long offset = 0;        // value = offset + u (scale: value = 1/u)
  Classification c;       // in u (the engine's own record)
  std::vector<ColumnInterval> intervals;
  std::vector<ColumnCritical> critical;  // the inner critical values, increasing in the parameter
  bool certified = false;
  std::string failure;
  double ms = 0;
  int max_count() const;
};

Column classify_column(const ColumnRequest& request);

// The key `column` of the family's JSON summary (its object), and the text section.
void write_column_json(json::Writer& w, const Column& c);
void write_column_text(std::string* out, const Column& c);

}  // namespace family
}  // namespace cuspidal
