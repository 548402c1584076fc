#include "apps/analyses/batch/merge.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "apps/analyses/batch/design_records.hpp"
#include "apps/edges/files/files.hpp"

namespace cuspidal {
namespace batch {

using namespace files;

namespace {

struct Entry {
  Key key;
  Kind kind;
  std::string text;
  bool has_value = false;
  mpq_class L1;  // for the order
  size_t seq = 0;
};

// A finished result beats an error, which beats a timeout (a rerun with a longer timeout).
int rank(Kind k) { return k == Kind::Result ? 0 : k == Kind::Error ? 1 : 2; }

}  // namespace

MergeStats merge_outputs(const std::vector<std::string>& inputs, const std::string& output,
                         const std::function<void(const std::string&)>& warn) {
  std::map<Key, Entry> best;
  size_t seq = 0;
  long lines_in = 0, torn = 0, invalid = 0, duplicates = 0, conflicts = 0;
  // The output is checked before any input is read (a folder, a socket, a missing folder: at once).
  OutputTarget target;
  try {
    target = check_output(output, "output file");
  } catch (const InputError& e) {
    throw RunInputError(RunInput::OutputFile, e.problem());
  }
  for (const auto& path : inputs) {
    LineReader reader(open_input(path, "inputs"), path, kMaxLineBytes, kMaxOutputFileBytes);
    const bool csv = is_csv_output(path);
    std::string line;
    long n = 0;
    bool complete = true, too_long = false;
    while (reader.next(line, &complete, &too_long)) {
      ++n;
      if (!complete) {
        ++torn;
        warn(path + ": ignoring an incomplete last line " + std::to_string(n) +
             " (a killed shard? resume its batch run first)");
        break;
      }
      if (too_long) {
        ++invalid;
        warn(path + ":" + std::to_string(n) + ": a line longer than " + bytes_text(kMaxLineBytes) + ", skipped");
        continue;
      }
      if (csv && is_csv_output_header(line)) continue;
      if (csv) {
        // The row's JSON line (a row that is not one of ours stays as it is: invalid below).
        if (const auto json_line = json_line_of_csv_row(line)) line = *json_line;
      }
      ++lines_in;
      const auto p = parse_output_line(line);
      if (!p) {
        ++invalid;
        warn(path + ":" + std::to_string(n) + ": not a batch output line, skipped");
        continue;
      }
      Entry e{p->key, p->kind, line, false, mpq_class(), seq++};
      if (e.key.has_L1) {
        try {
          e.L1 = parse_exact_number(e.key.L1, "L1");
          e.has_value = true;
        } catch (const InputError&) {
        }
      }
      auto it = best.find(e.key);
      if (it == best.end()) {
        best.emplace(e.key, std::move(e));
        continue;
      }
      ++duplicates;
      if (rank(e.kind) < rank(it->second.kind)) {
        it->second = std::move(e);
      } else if (e.kind == Kind::Result && it->second.kind == Kind::Result &&
                 without_timings(e.text) != without_timings(it->second.text)) {
        ++conflicts;
        warn(path + ":" + std::to_string(n) + ": a different result for line " + std::to_string(e.key.line) + " L1 " +
             e.key.L1 + " than an earlier file; the first is kept");
      }
    }
  }

  std::vector<const Entry*> order;
  for (const auto& [k, e] : best) order.push_back(&e);
  std::sort(order.begin(), order.end(), [](const Entry* a, const Entry* b) {
    if (a->key.line != b->key.line) return a->key.line < b->key.line;
    if (a->key.has_L1 != b->key.has_L1) return !a->key.has_L1;
    if (a->has_value && b->has_value && a->L1 != b->L1) return a->L1 < b->L1;
    if (a->key.L1 != b->key.L1) return a->key.L1 < b->key.L1;
    if (a->key.id_json != b->key.id_json) return a->key.id_json < b->key.id_json;
    return a->seq < b->seq;
  });

  // One write: a regular file all or nothing (a temporary file in its folder, synced, renamed),
  // a device or a FIFO in place.
  const bool csv_out = is_csv_output(output);
  // The count_within_limits column when some line has it (a record with joint limits), the
  // design columns when some line is a design record's.
  CsvColumns columns;
  if (csv_out)
    for (const Entry* e : order) columns = columns.with(columns_of_line(e->text));
  std::string text;
  if (csv_out) text += csv_output_header(columns) + '\n';
  long results = 0, errors = 0, timeouts = 0;
  for (const Entry* e : order) {
    text += (csv_out ? csv_output_row(e->text, columns) : e->text) + '\n';
    (e->kind == Kind::Result ? results : e->kind == Kind::Error ? errors : timeouts)++;
  }
  write_output(target, text);
  MergeStats st;
  st.files = long(inputs.size());
  st.lines_in = lines_in;
  st.lines_out = long(order.size());
  st.results = results;
  st.errors = errors;
  st.timeouts = timeouts;
  st.duplicates = duplicates;
  st.conflicts = conflicts;
  st.invalid = invalid;
  st.torn = torn;
  return st;
}

}  // namespace batch
}  // namespace cuspidal
