// Batch records: input lines -> Record (never throws for a bad line), output lines and their
// keys, shards, the scan of an existing output for a resumed run, and the seeded generator.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <tuple>

#include "apps/edges/files/files.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "apps/analyses/engine/cusp_report.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/design_records.hpp"

namespace cuspidal {
namespace batch {

namespace {

constexpr size_t kMaxIdBytes = 1024;
constexpr size_t kMaxErrorBytes = 600;

// Error texts echo input; keep them short and valid UTF-8 so the output line always is.
std::string sanitize(const std::string& s) {
  std::string t = s.size() > kMaxErrorBytes ? s.substr(0, kMaxErrorBytes) + "..." : s;
  std::string out;
  size_t i = 0;
  while (i < t.size()) {
    size_t bad = 0;
    const std::string rest = t.substr(i);
    if (valid_utf8(rest, &bad)) {
      out += rest;
      break;
    }
    out += rest.substr(0, bad);
    out += '?';
    i += bad + 1;
  }
  return out;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

bool blank(const std::string& s) { return trim(s).empty(); }

std::string ends_with_ext(const std::string& name) {
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || name.find('/', dot) != std::string::npos) return "";
  std::string e = name.substr(dot + 1);
  for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

json::Value string_value(const std::string& s) {
  json::Value v;
  v.type = json::Value::String;
  v.text = s;
  return v;
}

// A CSV L1 cell: "14.98", "1;2;3" (a list) or "from..to:slices" (a range), mixed freely.
json::Value csv_L1_value(const std::string& cell) {
  std::vector<json::Value> items;
  std::string item;
  std::stringstream ss(cell);
  while (std::getline(ss, item, ';')) {
    item = trim(item);
    if (item.empty()) continue;
    const size_t dots = item.find("..");
    if (dots == std::string::npos) {
      items.push_back(string_value(item));
      continue;
    }
    const size_t colon = item.find(':', dots);
    if (colon == std::string::npos)
      throw InputError("L1", "range '" + item + "' must be written from..to:slices, e.g. 14..16:5");
    json::Value r;
    r.type = json::Value::Object;
    r.object.emplace_back("from", string_value(trim(item.substr(0, dots))));
    r.object.emplace_back("to", string_value(trim(item.substr(dots + 2, colon - dots - 2))));
    r.object.emplace_back("slices", string_value(trim(item.substr(colon + 1))));
    items.push_back(r);
  }
  if (items.empty()) throw InputError("L1", "empty (expected e.g. 14.98, 1;2;3 or 14..16:5)");
  if (items.size() == 1) return items[0];
  json::Value a;
  a.type = json::Value::Array;
  a.array = std::move(items);
  return a;
}

// One run holds its records in memory (about 1.3 KB each): beyond kMaxRecordsPerRun the input
// is split into shards, each run with its own part.
void check_record_count(const Input& in) {
  if (in.records.size() >= kMaxRecordsPerRun)
    throw RunInputError(RunInput::InputFile, "more than " + std::to_string(kMaxRecordsPerRun) +
                                                 " records for one run: split it with --shard K/N (docs/batch.md)");
  if (in.slices >= kMaxSlicesPerRun)
    throw RunInputError(RunInput::InputFile, "more than " + std::to_string(kMaxSlicesPerRun) +
                                                 " slices for one run: split it with --shard K/N (docs/batch.md)");
}

void add_record(Input& in, Record r) {
  in.slices += r.slices.size();
  in.records.push_back(std::move(r));
}

// A line beyond the line limit is an error record; it is not parsed.
Record too_long_record(long line, size_t bytes) {
  Record r;
  r.line = line;
  r.error = "the line has " + std::to_string(bytes) + " bytes, more than the limit of " +
            files::bytes_text(files::kMaxLineBytes);
  return r;
}

constexpr const char* kRequiredColumns[] = {"id", "a2", "a3x", "a3y", "d1", "d2", "d3", "L1"};

}  // namespace

// ---------------------------------------------------------------- input

Format parse_format(const std::string& text, const std::string& field) {
  if (text == "auto") return Format::Auto;
  if (text == "jsonl" || text == "json" || text == "ndjson") return Format::JsonLines;
  if (text == "csv") return Format::Csv;
  throw InputError(field, "expected auto, jsonl or csv, got '" + text + "'");
}

bool valid_utf8(const std::string& s, size_t* bad_offset) {
  size_t i = 0;
  const size_t n = s.size();
  auto fail = [&](size_t at) {
    if (bad_offset) *bad_offset = at;
    return false;
  };
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len;
    unsigned cp;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07;
    } else {
      return fail(i);
    }
    if (i + len > n) return fail(i);
    for (int k = 1; k < len; ++k) {
      const unsigned char cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return fail(i);
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) return fail(i);
    if (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) return fail(i);
    i += len;
  }
  return true;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  size_t i = 0;
  const size_t n = line.size();
  while (true) {
    // one field
    size_t b = i;
    while (b < n && (line[b] == ' ' || line[b] == '\t')) ++b;
    if (b < n && line[b] == '"') {
      i = b + 1;
      cur.clear();
      while (true) {
        if (i >= n) throw InputError("csv", "unterminated quoted field (opened at byte " + std::to_string(b + 1) + ")");
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            cur += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cur += line[i++];
      }
      while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i < n && line[i] != ',')
        throw InputError("csv", "unexpected text after a quoted field at byte " + std::to_string(i + 1));
      fields.push_back(cur);
    } else {
      const size_t e = line.find(',', i);
      const std::string raw = line.substr(i, e == std::string::npos ? std::string::npos : e - i);
      if (raw.find('"') != std::string::npos)
        throw InputError("csv", "quote inside an unquoted field at byte " + std::to_string(i + raw.find('"') + 1));
      fields.push_back(trim(raw));
      i = e == std::string::npos ? n : e;
    }
    if (i >= n) break;
    ++i;  // the comma
  }
  return fields;
}

std::vector<Slice> parse_L1_spec(const json::Value& v, const std::string& field) {
  std::vector<Slice> out;
  std::set<mpq_class> seen;
  auto push = [&](const std::string& text, const mpq_class& q, const std::string& f) {
    if (!seen.insert(q).second) return;
    if (long(out.size()) >= kMaxSlicesPerRecord)
      throw InputError(f, "more than " + std::to_string(kMaxSlicesPerRecord) + " slices in one record");
    out.push_back(Slice{text, q});
  };
  const char* kExpected =
      "expected an exact number (string or JSON number), a list of them or a range {\"from\", \"to\", \"slices\"}";
  auto add_value = [&](const json::Value& x, const std::string& f) {
    if (x.type != json::Value::String && x.type != json::Value::Number) throw InputError(f, kExpected);
    if (x.type == json::Value::String && x.text == kDesignL1)
      throw InputError(f, "\"all\" (a design record: every L1) is the whole value of L1, not a member of a list");
    push(x.text, parse_leg_length(x.text, f), f);
  };
  auto add_range = [&](const json::Value& o, const std::string& f) {
    for (const auto& [k, val] : o.object)
      if (k != "from" && k != "to" && k != "slices")
        throw InputError(f, "unknown key '" + sanitize(k) + "' in a range (expected from, to, slices)");
    const json::Value* from = o.find("from");
    const json::Value* to = o.find("to");
    const json::Value* slices = o.find("slices");
    if (!from || !to || !slices) throw InputError(f, "a range needs the keys from, to and slices");
    for (const auto* x : {from, to})
      if (x->type != json::Value::String && x->type != json::Value::Number)
        throw InputError(f, "range ends must be exact numbers");
    const mpq_class a = parse_leg_length(from->text, f + ".from");
    const mpq_class b = parse_leg_length(to->text, f + ".to");
    if (slices->type != json::Value::String && slices->type != json::Value::Number)
      throw InputError(f + ".slices", "must be a positive integer");
    const std::string st = trim(slices->text);
    if (!all_digits(st) || st.size() > 7)
      throw InputError(f + ".slices", "must be a positive integer up to " + std::to_string(kMaxSlicesPerRecord) +
                                          ", got '" + sanitize(slices->text) + "'");
    const long n = std::stol(st);
    if (n < 1 || n > kMaxSlicesPerRecord)
      throw InputError(f + ".slices", "must be between 1 and " + std::to_string(kMaxSlicesPerRecord));
    if (n == 1) {
      push(exact_decimal_or_fraction(a), a, f);
      return;
    }
    for (long k = 0; k < n; ++k) {
      mpq_class step(k, n - 1);
      step.canonicalize();
      const mpq_class x = a + (b - a) * step;
      push(exact_decimal_or_fraction(x), x, f);
    }
  };
  if (v.type == json::Value::String || v.type == json::Value::Number) {
    add_value(v, field);
  } else if (v.type == json::Value::Array) {
    if (v.array.empty()) throw InputError(field, "empty list");
    for (size_t i = 0; i < v.array.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      if (v.array[i].type == json::Value::Object) add_range(v.array[i], f);
      else add_value(v.array[i], f);
    }
  } else if (v.type == json::Value::Object) {
    add_range(v, field);
  } else {
    throw InputError(field, kExpected);
  }
  return out;
}

Record record_from_value(const json::Value& v, long line) {
  Record r;
  r.line = line;
  try {
    if (v.type != json::Value::Object)
      throw InputError("record", "expected a JSON object with keys id, a2, a3x, a3y, d1, d2, d3, L1");
    const json::Value* id = v.find("id");
    if (!id) throw InputError("id", "missing key");
    if (id->type == json::Value::String) {
      if (id->text.empty()) throw InputError("id", "empty");
      if (id->text.size() > kMaxIdBytes) throw InputError("id", "longer than " + std::to_string(kMaxIdBytes) + " bytes");
      if (!valid_utf8(id->text)) throw InputError("id", "not valid UTF-8 (a bad \\u escape?)");
      r.id_json = json::quote(id->text);
    } else if (id->type == json::Value::Number) {
      if (id->text.size() > kMaxIdBytes) throw InputError("id", "longer than " + std::to_string(kMaxIdBytes) + " bytes");
      r.id_json = id->text;
    } else {
      throw InputError("id", "must be a string or a number");
    }
    GeometryInput gi;
    const json::Value* gv = v.find("geometry");
    if (gv) {
      for (const char* k : GeometryInput::kKeys)
        if (v.find(k)) throw InputError("geometry", std::string("give either geometry or the six keys, not both (") + k + ")");
      if (gv->type == json::Value::String) {
        const auto preset = preset_json(gv->text);
        if (!preset) {
          std::string names;
          for (const auto& p : preset_names()) names += (names.empty() ? "" : ", ") + p;
          throw InputError("geometry", "unknown preset '" + sanitize(gv->text) + "' (presets: " + names + ")");
        }
        gi = geometry_from_json(json::parse(*preset), gv->text);
      } else {
        gi = geometry_from_json(*gv, "geometry");
      }
    } else {
      gi = geometry_from_json(v, "line " + std::to_string(line));
    }
    r.geometry = Geometry::from_strings(gi);
    const json::Value* L1 = v.find("L1");
    if (!L1) throw InputError("L1", "missing key");
    // "L1": "all": a design record (design_records.hpp), its range keys read below.
    const bool design = L1->type == json::Value::String && L1->text == kDesignL1;
    if (!design) r.slices = parse_L1_spec(*L1, "L1");
    // Joint limits: the JSON form ({"L2": ["5", "30"]} or one range ["5", "30"]) or the flag's
    // spelling as a string ("5..30", "L2=5..30"); an empty string (an empty CSV cell) is none.
    if (const json::Value* l = v.find("limits")) {
      if (l->type == json::Value::String) {
        if (!l->text.empty()) r.limits = parse_limits(l->text, "limits");
      } else {
        r.limits = limits_from_json(*l, "limits");
      }
    }
    if (design) {
      r.design = parse_design_range(v, r.limits);
      r.slices = {Slice{kDesignL1, 0}};
    }
  } catch (const InputError& e) {
    r.error = sanitize(e.what());
  } catch (const std::exception& e) {
    r.error = sanitize(std::string("internal error: ") + e.what());
  }
  if (!r.error.empty()) {
    r.geometry.reset();
    r.slices.clear();
    r.limits.reset();
    r.design.reset();
  }
  return r;
}

Record record_from_json_line(const std::string& text, long line) {
  Record r;
  r.line = line;
  size_t bad = 0;
  if (!valid_utf8(text, &bad)) {
    r.error = "invalid UTF-8 at byte " + std::to_string(bad + 1) + " of the line";
    return r;
  }
  json::Value v;
  try {
    v = json::parse(text);
  } catch (const json::ParseError& e) {
    r.error = sanitize(e.what());
    return r;
  }
  return record_from_value(v, line);
}

namespace {

// A run's input, a line at a time: the records of its shard are kept (their text, in one
// block), a blank line or another shard's line only counted, so that the memory is the
// records', not the lines'. Once every line is in, the kept texts become records.
class InputReader {
 public:
  InputReader(Format format, const std::string& name, const std::atomic<bool>* stop, const Shard* shard)
      : stop_(stop), shard_(shard) {
    in_.format = format;
    if (format == Format::Auto) {
      const std::string ext = ends_with_ext(name);
      if (ext == "csv") in_.format = Format::Csv;
      else if (ext == "jsonl" || ext == "ndjson" || ext == "json") in_.format = Format::JsonLines;
    }
  }

  // The next line (without '\n' and a '\r' before it), its length in the file (a line beyond
  // files::kMaxLineBytes comes cut, its text is not used) and whether a '\n' ended it. False:
  // stopped by the stop flag.
  bool line(std::string& text, size_t bytes, bool complete) {
    if (line_ == 0 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) {  // a UTF-8 byte order mark
      text.erase(0, 3);
      bytes -= 3;
      if (!complete && bytes == 0) return true;  // the mark alone: no line
    }
    const long n = ++line_;
    if (stop_ && n % 1024 == 0 && stop_->load()) {
      in_.interrupted = true;
      return false;
    }
    const bool is_blank = bytes <= files::kMaxLineBytes && blank(text);
    // auto: JSON Lines if the first non-blank line (of any shard) starts with '{', else CSV.
    if (in_.format == Format::Auto && !is_blank) in_.format = trim(text)[0] == '{' ? Format::JsonLines : Format::Csv;
    // CSV: the first non-blank line is the header, read in every shard.
    if (in_.format == Format::Csv && !have_header_) {
      if (is_blank) ++in_.blank_lines;
      else read_header(text, bytes, n);
      return true;
    }
    if (shard_ && !shard_->contains(n)) return true;
    if (is_blank) {
      ++in_.blank_lines;
      return true;
    }
    // Too many records for one run: said before any is parsed (the rest only counted).
    if (++filled_ > kMaxRecordsPerRun) {
      std::string().swap(texts_);
      std::vector<Kept>().swap(kept_);
      return true;
    }
    if (bytes > files::kMaxLineBytes) {
      kept_.push_back(Kept{n, 0, 0, bytes});
      return true;
    }
    kept_.push_back(Kept{n, texts_.size(), text.size(), bytes});
    texts_ += text;
    return true;
  }

  Input finish() {
    if (filled_ > kMaxRecordsPerRun)
      throw RunInputError(RunInput::InputFile, "about " + std::to_string(filled_) + " records, more than " +
                                                   std::to_string(kMaxRecordsPerRun) +
                                                   " for one run: split it with --shard K/N (docs/batch.md)");
    if (in_.format == Format::Auto) in_.format = Format::JsonLines;  // nothing but blank lines
    for (size_t i = 0; i < kept_.size() && !in_.interrupted; ++i) {
      if (stop_ && i % 1024 == 1023 && stop_->load()) {
        in_.interrupted = true;
        break;
      }
      const Kept& k = kept_[i];
      check_record_count(in_);
      if (k.bytes > files::kMaxLineBytes) {
        in_.records.push_back(too_long_record(k.line, k.bytes));
        continue;
      }
      const std::string l = texts_.substr(k.at, k.size);
      add_record(in_, in_.format == Format::JsonLines ? record_from_json_line(l, k.line) : csv_record(l, k.line));
    }
    std::string().swap(texts_);
    std::vector<Kept>().swap(kept_);
    return std::move(in_);
  }

 private:
  struct Kept {
    long line;
    size_t at, size;  // in texts_
    size_t bytes;     // in the file (beyond files::kMaxLineBytes: not kept)
  };

  void read_header(const std::string& l, size_t bytes, long n) {
    const std::string where = "the CSV header (line " + std::to_string(n) + ")";
    if (bytes > files::kMaxLineBytes)
      throw RunInputError(RunInput::InputFile, where + " is longer than " + files::bytes_text(files::kMaxLineBytes));
    if (!valid_utf8(l)) throw RunInputError(RunInput::InputFile, where + " is not valid UTF-8");
    try {
      header_ = split_csv_line(l);
    } catch (const InputError& e) {
      throw RunInputError(RunInput::InputFile, "CSV header (line " + std::to_string(n) + "): " + e.what());
    }
    std::set<std::string> names;
    for (const auto& h : header_)
      if (!names.insert(h).second) throw RunInputError(RunInput::InputFile, "CSV header repeats the column '" + h + "'");
    for (const char* c : kRequiredColumns)
      if (!names.count(c))
        throw RunInputError(RunInput::InputFile, std::string("CSV header lacks the column '") + c +
                                                     "' (expected id,a2,a3x,a3y,d1,d2,d3,L1 in any order)");
    have_header_ = true;
  }

  // One CSV row (under the header) as a record; never throws.
  Record csv_record(const std::string& l, long n) const {
    Record r;
    r.line = n;
    size_t bad = 0;
    if (!valid_utf8(l, &bad)) {
      r.error = "invalid UTF-8 at byte " + std::to_string(bad + 1) + " of the line";
      return r;
    }
    std::vector<std::string> cells;
    try {
      cells = split_csv_line(l);
    } catch (const InputError& e) {
      r.error = sanitize(e.what());
      return r;
    }
    if (cells.size() != header_.size()) {
      r.error = "csv: expected " + std::to_string(header_.size()) + " fields as in the header, got " +
                std::to_string(cells.size());
      return r;
    }
    json::Value obj;
    obj.type = json::Value::Object;
    std::string L1_error;
    for (size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] == "L1") {
        try {
          obj.object.emplace_back("L1", csv_L1_value(cells[i]));
        } catch (const InputError& e) {
          L1_error = sanitize(e.what());
        }
      } else {
        obj.object.emplace_back(header_[i], string_value(cells[i]));
      }
    }
    r = record_from_value(obj, n);
    // The L1 cell was there but malformed: say so, not "missing key".
    if (!L1_error.empty() && (r.ok() || r.error.rfind("L1: missing key", 0) == 0)) {
      r.error = L1_error;
      r.geometry.reset();
      r.slices.clear();
    }
    return r;
  }

  Input in_;
  const std::atomic<bool>* stop_;
  const Shard* shard_;
  long line_ = 0;
  size_t filled_ = 0;
  bool have_header_ = false;
  std::vector<std::string> header_;
  std::string texts_;
  std::vector<Kept> kept_;
};

}  // namespace

Input parse_input(const std::string& raw, Format format, const std::string& name, const std::atomic<bool>* stop,
                  const Shard* shard) {
  InputReader reader(format, name, stop, shard);
  // Lines: split on '\n', one trailing '\r' stripped; the last line needs no newline.
  size_t start = 0;
  std::string text;
  while (start < raw.size()) {
    size_t e = raw.find('\n', start);
    const bool complete = e != std::string::npos;
    if (!complete) e = raw.size();
    size_t size = e - start;
    if (size > 0 && raw[start + size - 1] == '\r') --size;
    text.assign(raw, start, std::min(size, files::kMaxLineBytes + 1));
    if (!reader.line(text, size, complete)) break;
    start = e + 1;
  }
  return reader.finish();
}

Input read_input(const std::string& path, Format format, const std::atomic<bool>* stop, const Shard* shard) {
  InputReader reader(format, path, stop, shard);
  try {
    files::Fd fd = files::open_input(path, "input file");
    struct stat st;
    if (::fstat(fd.get(), &st) == 0 && S_ISREG(st.st_mode) && size_t(st.st_size) > files::kMaxRecordsFileBytes)
      throw InputError("input file", "'" + shown(path) + "' is larger than the limit of " +
                                         files::bytes_text(files::kMaxRecordsFileBytes) +
                                         " (docs/architecture.md, input limits)");
    // A line at a time (a pipe's too): the memory is the records', not the file's.
    files::LineReader lines(std::move(fd), "'" + shown(path) + "'", files::kMaxLineBytes,
                            files::kMaxRecordsFileBytes, true);
    std::string text;
    bool complete = true, too_long = false;
    while (lines.next(text, &complete, &too_long))
      if (!reader.line(text, lines.line_bytes(), complete)) break;
  } catch (const RunInputError&) {
    throw;
  } catch (const InputError& e) {
    throw RunInputError(RunInput::InputFile, e.field() == "input file" ? e.problem() : e.what());
  }
  return reader.finish();
}

// ---------------------------------------------------------------- output lines

bool Key::operator<(const Key& o) const {
  return std::tie(line, id_json, has_L1, L1) < std::tie(o.line, o.id_json, o.has_L1, o.L1);
}
bool Key::operator==(const Key& o) const {
  return std::tie(line, id_json, has_L1, L1) == std::tie(o.line, o.id_json, o.has_L1, o.L1);
}

bool merge_order(const Key& a, const Key& b) {
  if (a.line != b.line) return a.line < b.line;
  if (a.has_L1 != b.has_L1) return !a.has_L1;
  if (a.has_L1) {
    mpq_class x, y;
    bool ok = true;
    try {
      x = parse_exact_number(a.L1, "L1");
      y = parse_exact_number(b.L1, "L1");
    } catch (const InputError&) {
      ok = false;
    }
    if (ok && x != y) return x < y;
    if (a.L1 != b.L1) return a.L1 < b.L1;
  }
  return a.id_json < b.id_json;
}

Key record_key(const Record& r) { return Key{r.line, r.id_json, false, ""}; }
Key slice_key(const Record& r, const Slice& s) { return Key{r.line, r.id_json, true, s.L1_text}; }

std::string result_line(const Record& r, const Slice& s, const CuspReport& rep, double ms,
                        const LimitsJudgement* within) {
  const LimitsView view{within && r.limits ? &*r.limits : nullptr, within && r.limits ? within : nullptr};
  json::Writer w(false);
  w.begin_object();
  w.key("id").raw(r.id_json);
  w.key("line").value(r.line);
  // The geometry echoed (as the record spelled it), so that a result stands on its own.
  w.key("geometry");
  write_geometry(w, *r.geometry);
  w.key("L1").value(s.L1_text);
  if (view.any()) {
    w.key("limits");
    write_limits(w, *view.limits);
  }
  w.key("count").value(long(rep.count()));
  if (view.any()) w.key("count_within_limits").value(long(view.judgement->count_within));
  const bool certified = rep.certified && (!view.any() || view.judgement->decided());
  w.key("certified").value(certified);
  if (!certified) {
    w.key("uncertified_reasons").begin_array();
    for (const auto& u : rep.uncertified_reasons) w.value(sanitize(u));
    if (view.any())
      for (const auto& u : view.judgement->reasons) w.value(sanitize("joint limits: " + u));
    w.end_array();
  }
  w.key("cusps");
  write_cusp_points_json(w, rep, view);
  w.key("time_ms").number(ms, 3);
  w.end_object();
  return w.str();
}

std::string error_line(long line, const std::string& id_json, const std::string* L1, const std::string& error) {
  json::Writer w(false);
  w.begin_object();
  if (!id_json.empty()) w.key("id").raw(id_json);
  w.key("line").value(line);
  if (L1) w.key("L1").value(*L1);
  w.key("error").value(sanitize(error));
  w.end_object();
  return w.str();
}

std::string timeout_line(const Record& r, const Slice& s, double timeout_s, double ms) {
  json::Writer w(false);
  w.begin_object();
  w.key("id").raw(r.id_json);
  w.key("line").value(r.line);
  w.key("L1").value(s.L1_text);
  w.key("timeout").value(true);
  w.key("timeout_s").number(timeout_s, 3);
  w.key("time_ms").number(ms, 3);
  w.end_object();
  return w.str();
}

std::optional<OutputLine> parse_output_line(const std::string& text) {
  if (text.empty() || text.front() != '{' || !valid_utf8(text)) return std::nullopt;
  json::Value v;
  try {
    v = json::parse(text);
  } catch (const json::ParseError&) {
    return std::nullopt;
  }
  if (v.type != json::Value::Object) return std::nullopt;
  OutputLine o;
  const json::Value* line = v.find("line");
  if (!line || line->type != json::Value::Number || !all_digits(line->text) || line->text.size() > 15)
    return std::nullopt;
  o.key.line = std::stol(line->text);
  if (o.key.line < 1) return std::nullopt;
  if (const json::Value* id = v.find("id")) {
    if (id->type == json::Value::String) o.key.id_json = json::quote(id->text);
    else if (id->type == json::Value::Number) o.key.id_json = id->text;
    else return std::nullopt;
  }
  if (const json::Value* L1 = v.find("L1")) {
    if (L1->type != json::Value::String) return std::nullopt;
    o.key.has_L1 = true;
    o.key.L1 = L1->text;
  }
  const json::Value* count = v.find("count");
  const json::Value* certified = v.find("certified");
  const json::Value* cusps = v.find("cusps");
  const json::Value* error = v.find("error");
  const json::Value* timeout = v.find("timeout");
  const json::Value* design = v.find("design");
  if (design) {  // a design record's line (design_records.hpp)
    const json::Value* max_count = v.find("max_count");
    const json::Value* stopped = v.find("stopped_by_time");
    if (design->type != json::Value::Object || count || error || timeout || !o.key.has_L1 ||
        o.key.L1 != kDesignL1 || o.key.id_json.empty())
      return std::nullopt;
    if (!certified || certified->type != json::Value::Bool || !stopped || stopped->type != json::Value::Bool ||
        !max_count || max_count->type != json::Value::Number)
      return std::nullopt;
    const std::string& m = max_count->text;
    if (m != "-1" && (!all_digits(m) || m.size() > 9)) return std::nullopt;
    o.design = true;
    o.count = std::stol(m);
    o.certified = certified->boolean;
    o.kind = stopped->boolean ? Kind::Timeout : Kind::Result;
  } else if (count) {
    if (count->type != json::Value::Number || !all_digits(count->text) || count->text.size() > 9)
      return std::nullopt;
    if (!certified || certified->type != json::Value::Bool || !cusps || cusps->type != json::Value::Array)
      return std::nullopt;
    if (!o.key.has_L1 || o.key.id_json.empty() || error || timeout) return std::nullopt;
    o.kind = Kind::Result;
    o.count = std::stol(count->text);
    o.certified = certified->boolean;
  } else if (timeout) {
    if (timeout->type != json::Value::Bool || !timeout->boolean || !o.key.has_L1 || o.key.id_json.empty() || error)
      return std::nullopt;
    o.kind = Kind::Timeout;
  } else if (error) {
    if (error->type != json::Value::String) return std::nullopt;
    o.kind = Kind::Error;
  } else {
    return std::nullopt;
  }
  return o;
}

// ---------------------------------------------------------------- shards

Shard parse_shard(const std::string& text, const std::string& field) {
  const size_t slash = text.find('/');
  auto bad = [&]() {
    return InputError(field, "expected K/N with 1 <= K <= N (e.g. 2/4), got '" + text + "'");
  };
  if (slash == std::string::npos) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  for (const auto& s : {a, b})
    if (!all_digits(s) || s.size() > 7) throw bad();
  Shard sh{std::stol(a), std::stol(b)};
  if (sh.n < 1 || sh.k < 1 || sh.k > sh.n) throw bad();
  return sh;
}

// ---------------------------------------------------------------- existing output

void OutputScan::add(const std::string& line) {
  const auto p = parse_output_line(line);
  if (!p) {
    ++out_.invalid_lines;
    return;
  }
  if (!seen_.insert(p->key).second) {
    ++out_.duplicate_lines;
    return;
  }
  out_.lines.push_back(ScannedLine{line, *p});
}

ExistingOutput scan_output(std::istream& in) {
  OutputScan scan;
  ExistingOutput& out = scan.output();
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) {  // the last bytes, without a newline: a torn (or never finished) line
      out.total_bytes += line.size();
      break;
    }
    out.total_bytes += line.size() + 1;
    out.complete_bytes = out.total_bytes;
    scan.add(line);
  }
  return std::move(out);
}

// ---------------------------------------------------------------- generate

namespace {

struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi] by rejection (no modulo bias, same on every platform).
  long uniform(long lo, long hi) {
    const std::uint64_t span = std::uint64_t(hi - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t x;
    do x = next();
    while (x >= limit);
    return lo + long(x % span);
  }
};

std::string hundredths(long v) {
  char buf[32];
  const long a = v < 0 ? -v : v;
  std::snprintf(buf, sizeof buf, "%s%ld.%02ld", v < 0 ? "-" : "", a / 100, a % 100);
  return buf;
}

}  // namespace

void for_each_generated_geometry(long count, std::uint64_t seed, const std::function<void(const GeneratedGeometry&)>& emit) {
  SplitMix64 rng{seed};
  for (long i = 1; i <= count; ++i) {
    GeneratedGeometry g;
    g.id = "gen-" + std::to_string(seed) + "-" + std::to_string(i);
    const long a2 = rng.uniform(1000, 2000), a3x = rng.uniform(-500, 1500), a3y = rng.uniform(500, 1500);
    long d1, d2, d3;
    do {
      d1 = rng.uniform(1000, 2500);
      d2 = rng.uniform(1000, 2500);
      d3 = rng.uniform(1000, 2500);
    } while (!(d1 < d2 + d3 && d2 < d1 + d3 && d3 < d1 + d2));
    const long L1 = rng.uniform(1000, 2500);
    g.text = {hundredths(a2), hundredths(a3x), hundredths(a3y), hundredths(d1), hundredths(d2), hundredths(d3)};
    g.L1 = hundredths(L1);
    emit(g);
  }
}

std::vector<GeneratedGeometry> generate_geometries(long count, std::uint64_t seed) {
  std::vector<GeneratedGeometry> out;
  out.reserve(size_t(count > 0 ? count : 0));
  for_each_generated_geometry(count, seed, [&](const GeneratedGeometry& g) { out.push_back(g); });
  return out;
}

std::string generated_json_line(const GeneratedGeometry& g, const std::string& L1_json) {
  json::Writer w(false);
  w.begin_object();
  w.key("id").value(g.id);
  for (int i = 0; i < 6; ++i) w.key(GeometryInput::kKeys[i]).value(g.text[i]);
  w.key("L1");
  if (L1_json.empty()) w.value(g.L1);
  else w.raw(L1_json);
  w.end_object();
  return w.str();
}

}  // namespace batch
}  // namespace cuspidal
