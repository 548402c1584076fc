// The family: its parameter and members, the special classes, and the run (rows side by side,
// appended as they finish, resumed from the output).
#include "apps/analyses/family/family.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "algebra/exact_number.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stopwatch.hpp"
#include "apps/analyses/batch/lines_output.hpp"
#include "apps/analyses/sweep/sweep.hpp"

namespace cuspidal {
namespace family {

namespace {

constexpr std::array<std::pair<const char*, Parameter>, 7> kParameters = {{{"a2", Parameter::A2},
                                                                            {"a3x", Parameter::A3x},
                                                                            {"a3y", Parameter::A3y},
                                                                            {"d1", Parameter::D1},
                                                                            {"d2", Parameter::D2},
                                                                            {"d3", Parameter::D3},
                                                                            {"scale", Parameter::Scale}}};

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

const char* parameter_name(Parameter p) {
  for (const auto& [name, q] : kParameters)
    if (q == p) return name;
  return "?";
}

std::vector<mpq_class> Vary::values() const {
  std::vector<mpq_class> out;
  if (members <= 1) return {from};
  for (long k = 0; k < members; ++k) {
    mpq_class step(k, members - 1);
    step.canonicalize();
    out.push_back(from + (to - from) * step);
  }
  return out;
}

Vary parse_vary(const std::string& text, const std::string& field) {
  const std::string form =
      "expected NAME=FROM..TO:N with NAME one of a2, a3x, a3y, d1, d2, d3, scale (e.g. a3y=9..11:5), got '" +
      shown(text) + "'";
  const size_t eq = text.find('=');
  if (eq == std::string::npos) throw InputError(field, form);
  const std::string name = trimmed(text.substr(0, eq));
  Vary v;
  bool known = false;
  for (const auto& [n, p] : kParameters)
    if (name == n) {
      v.parameter = p;
      known = true;
    }
  if (!known)
    throw InputError(field, "unknown parameter '" + shown(name) + "' (expected a2, a3x, a3y, d1, d2, d3 or scale)");
  const std::string rest = text.substr(eq + 1);
  const size_t dots = rest.find("..");
  const size_t colon = rest.rfind(':');
  if (dots == std::string::npos || colon == std::string::npos || colon < dots + 2) throw InputError(field, form);
  const std::string from = trimmed(rest.substr(0, dots)), to = trimmed(rest.substr(dots + 2, colon - dots - 2)),
                    n = trimmed(rest.substr(colon + 1));
  if (from.empty() || to.empty() || n.empty()) throw InputError(field, form);
  v.from = parse_exact_number(from, field);
  v.to = parse_exact_number(to, field);
  if (!all_digits(n) || n.size() > 6 || std::stol(n) < 1 || std::stol(n) > kMaxMembers)
    throw InputError(field, "the number of members N must be an integer from 1 to " + std::to_string(kMaxMembers) +
                                ", got '" + shown(n) + "'");
  v.members = std::stol(n);
  if (v.members > 1 && !(v.from < v.to))
    throw InputError(field, "FROM must be below TO when N > 1, got " + from + ".." + to);
  return v;
}

Member make_member(const Geometry& base, Parameter p, const mpq_class& value) {
  Member m;
  m.value = value;
  m.value_text = exact_decimal_or_fraction(value);
  m.input = base.input();
  if (p == Parameter::Scale) {
    for (int i = 3; i < 6; ++i)
      m.input.text[size_t(i)] = exact_decimal_or_fraction(parse_exact_number(base.input().text[size_t(i)],
                                                                             GeometryInput::kKeys[size_t(i)]) * value);
  } else {
    m.input.text[size_t(p)] = m.value_text;
  }
  try {
    m.geometry = Geometry::from_strings(m.input);
  } catch (const InputError& e) {
    m.error = e.what();
  }
  return m;
}

std::vector<std::string> special_classes(const Geometry& g) {
  std::vector<std::string> out;
  const mpq_class p = g.p(), q2 = g.q_squared();
  const mpq_class r = g.a2() / g.d1();  // the ratio of a similarity A_i - A1 = r R (B_i - B1)
  // A3 = r (p, +-q): a3x = r p and a3y^2 = r^2 q^2, the sign of a3y the orientation.
  // (A flat platform, q = 0, is no triangle to be similar to: its base is then collinear, and the
  // engine takes Whitney's route with no singular line.)
  if (q2 > 0 && g.a3x() == r * p && g.a3y() * g.a3y() == r * r * q2) {
    const bool mirror = g.a3y() < 0;
    out.push_back(std::string(mirror ? "mirror-" : "") + (r == 1 ? "congruent" : "similar"));
  }
  if (g.a3y() == 0) out.push_back("collinear-base");
  if (q2 == 0) out.push_back("flat-platform");
  return out;
}

// ---------------------------------------------------------------- the run

namespace {

std::string geometry_mismatch(const Row& row, const std::array<std::string, 6>& here) {
  for (size_t i = 0; i < 6; ++i)
    if (row.geometry[i] != here[i])
      return std::string(GeometryInput::kKeys[i]) + " = " + shown(row.geometry[i]) + " there, " + shown(here[i]) +
             " here";
  return "";
}

}  // namespace

Result run(const Request& req) {
  const auto t0 = SteadyClock::now();
  Result res;
  const Parameter p = req.vary.parameter;
  const std::vector<mpq_class> values = req.vary.values();
  std::vector<Member> members;
  members.reserve(values.size());
  for (const auto& v : values) members.push_back(make_member(req.base, p, v));
  res.members = long(members.size());
  std::map<std::string, size_t> index_of;
  for (size_t i = 0; i < members.size(); ++i) index_of[row_key(p, members[i].value)] = i;
  // As the rows' payload writes the range (sweep_number).
  const std::string L1_from = sweep_number(req.classification.from);
  const std::string L1_to = req.classification.to ? sweep_number(*req.classification.to) : "inf";

  std::vector<bool> done(members.size(), false);
  std::vector<std::optional<Row>> rows(members.size());
  std::optional<batch::LineAppender> out;
  if (!req.output.empty()) {
    // A row to compute again (stopped by the time limit, with retry_timeouts) is not kept: the
    // repair drops it from the file like a line that is not a row.
    long retried = 0;
    std::map<std::string, Row> found;  // the first row of each key, without its line
    batch::AppendedOutput opened = batch::open_appended_output(
        req.output, req.resume, req.fsync, [&](const std::string& line) -> std::optional<std::string> {
          std::optional<Row> r = parse_row(line);
          if (!r) return std::nullopt;
          if (req.retry_timeouts && r->stopped_by_time) {
            ++retried;
            return std::nullopt;
          }
          std::string key = r->key();
          r->line.clear();
          found.emplace(key, std::move(*r));
          return key;
        });
    res.retried_timeouts = retried;
    res.dropped_torn_bytes = opened.kept.dropped_torn_bytes;
    res.dropped_invalid_lines = opened.kept.invalid_lines - retried;
    res.dropped_duplicate_lines = opened.kept.duplicate_lines;
    for (const std::string& key : opened.kept.keys) {
      const Row* r = &found.at(key);
      const auto at = index_of.find(key);
      if (at == index_of.end()) {
        ++res.stale_rows;
        continue;
      }
      const size_t i = at->second;
      std::string why = geometry_mismatch(*r, written_geometry(members[i]));
      if (why.empty() && r->error.empty() && (r->L1_from != L1_from || r->L1_to != L1_to))
        why = "L1 in (" + r->L1_from + ", " + r->L1_to + ") there, (" + L1_from + ", " + L1_to + ") here";
      if (why.empty() && r->error.empty() && r->limits != limits_key(req.classification.limits))
        why = "joint limits " + (r->limits.empty() ? std::string("none") : r->limits) + " there, " +
              (req.classification.limits.any() ? limits_key(req.classification.limits) : std::string("none")) + " here";
      if (!why.empty())
        throw batch::RunInputError(batch::RunInput::Resume,
                                   "the output '" + req.output + "' holds the row " + r->vary + " = " + r->value_text +
                                       " of another family (" + why +
                                       "): resume with the same --geometry, --L1 and --limits, or write a new output");
      rows[i] = *r;
      done[i] = true;
      ++res.already_done;
    }
    out.emplace(std::move(opened.file));
  }

  std::mutex lock;  // the output, rows, the progress
  long finished = 0;
  const auto emit = [&](size_t i, const std::string& line) {
    std::optional<Row> r = parse_row(line);
    if (!r) throw std::logic_error("family: a row that does not read back: " + line.substr(0, 200));
    r->line.clear();  // the output has it; a family of 10^4 rows is not held twice
    std::lock_guard<std::mutex> g(lock);
    if (out) out->append(line);
    rows[i] = std::move(r);
    done[i] = true;
    ++finished;
    if (req.progress) req.progress(finished, long(members.size()) - res.already_done);
  };
  std::vector<size_t> tasks;
  for (size_t i = 0; i < members.size(); ++i) {
    if (done[i]) continue;
    if (!members[i].geometry) emit(i, row_line(members[i], p, nullptr, req.classification, 0));
    else tasks.push_back(i);
  }
  const std::atomic<bool>* stop = req.classification.stop;
  const int outer = std::max(1, std::min(req.threads, int(tasks.size())));
  const int inner = std::max(1, req.threads / outer);
  CuspOptions engine_options;
  engine_options.route = req.classification.route;
  parallel_for(outer, tasks.size(), [&](size_t k) {
    if (stop && stop->load()) return;
    const Member& m = members[tasks[k]];
    const auto start = SteadyClock::now();
    std::string line;
    try {
      ClassificationOptions o = req.classification;
      o.threads = inner;
      o.progress = nullptr;
      const Classification c = classify_over_L1(*m.geometry, o, counter_for(*m.geometry, engine_options, o.limits));
      if (c.interrupted) return;  // stopped by a signal: no row, the resume computes it
      line = row_line(m, p, &c, o, ms_since(start));
    } catch (const std::bad_alloc&) {
      line = failed_row_line(m, p, "out of memory");
    } catch (const InputError& e) {
      line = failed_row_line(m, p, e.what());
    } catch (const std::exception& e) {
      line = failed_row_line(m, p, std::string("internal error: ") + e.what());
    }
    emit(tasks[k], line);
  });
  res.computed = finished;  // the rows this run wrote, invalid members' included
  if (out) out->sync();
  for (size_t i = 0; i < members.size(); ++i) {
    if (rows[i]) res.rows.push_back(std::move(*rows[i]));
    else ++res.missing;
  }
  std::sort(res.rows.begin(), res.rows.end(), [](const Row& a, const Row& b) { return a.value < b.value; });
  res.interrupted = stop && stop->load() && res.missing > 0;
  res.seconds = ms_since(t0) / 1000;
  return res;
}

}  // namespace family
}  // namespace cuspidal
