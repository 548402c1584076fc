// cuspidal generate: seeded random valid geometries as JSON Lines (or CSV), for screening
// runs and tests. The same seed gives the same file on every platform.
#include <iostream>
#include <memory>

#include "apps/frontends/cli/args.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "apps/analyses/batch/design_records.hpp"

namespace cuspidal {

namespace {

std::uint64_t parse_seed(const std::string& t) {
  if (!all_digits(t) || t.size() > 20)
    throw InputError("--seed", "expected an integer 0 .. 2^64-1, got '" + t + "'");
  const mpz_class z(t, 10);
  if (z > mpz_class("18446744073709551615", 10)) throw InputError("--seed", "larger than 2^64-1: " + t);
  std::uint64_t v = 0;
  for (char c : t) v = v * 10 + std::uint64_t(c - '0');
  return v;
}

// --L1: one value, a comma/semicolon list, or from..to:slices; returns raw JSON and the CSV cell.
std::pair<std::string, std::string> parse_L1_flag(const std::string& t) {
  json::Value v;
  std::string cell;
  std::vector<std::string> items;
  std::string cur;
  for (char c : t) {
    if (c == ',' || c == ';') {
      items.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  items.push_back(cur);
  json::Writer w(false);
  if (items.size() > 1) w.begin_array();
  for (const auto& it : items) {
    const size_t dots = it.find("..");
    if (dots == std::string::npos) {
      parse_leg_length(it, "--L1");
      w.value(it);
    } else {
      const size_t colon = it.find(':', dots);
      if (colon == std::string::npos) throw InputError("--L1", "a range is written from..to:slices, got '" + it + "'");
      json::Value r;
      r.type = json::Value::Object;
      json::Value a, b, n;
      a.type = b.type = n.type = json::Value::String;
      a.text = it.substr(0, dots);
      b.text = it.substr(dots + 2, colon - dots - 2);
      n.text = it.substr(colon + 1);
      r.object = {{"from", a}, {"to", b}, {"slices", n}};
      batch::parse_L1_spec(r, "--L1");  // validates
      w.begin_object().key("from").value(a.text).key("to").value(b.text).key("slices").raw(n.text).end_object();
    }
    cell += (cell.empty() ? "" : ";") + it;
  }
  if (items.size() > 1) w.end_array();
  return {w.str(), cell};
}

}  // namespace

// About what one batch input holds (files::kMaxRecordsFileBytes at ~115 bytes a record, run
// as shards of at most batch::kMaxRecordsPerRun records); a bigger screen is several seeds.
constexpr int kMaxGeneratedRecords = 5000000;

int run_generate(const std::vector<std::string>& argv) {
  FlagSet flags("generate");
  std::string count_text, seed_text, output, L1, format;
  bool design = false;
  flags.text("--count", count_text, "number of geometries, 0 to 5000000 (about what one batch input holds)")->required();
  flags.text("--seed", seed_text, "seed, 0 to 2^64-1 (the same seed gives the same file)")->required();
  flags.text("--output", output, "output file (default: standard output)");
  flags.text("--L1", L1, "L1 of every record: a value, a list a,b or a range from..to:slices (default: random)");
  flags.text("--format", format, "auto (by the --output extension: .csv is CSV), jsonl or csv", "auto");
  flags.boolean("--design", design, "design records: L1 \"all\", the classification over every L1 (not with --L1)");
  if (!flags.parse_args(argv)) return kExitOk;
  const int count = int_flag(flags, "--count", count_text, -1, 0, kMaxGeneratedRecords);
  const std::uint64_t seed = parse_seed(seed_text);
  if (format != "auto" && format != "jsonl" && format != "csv")
    throw InputError("--format", "expected auto, jsonl or csv, got '" + format + "'");
  if (format == "auto") {
    format = batch::is_csv_output(output) ? "csv" : "jsonl";
  }
  std::string L1_json, L1_cell;
  if (design && flags.given("--L1"))
    throw InputError("--design", "asks for every L1 (\"L1\": \"all\"): give it without --L1");
  if (flags.given("--L1")) std::tie(L1_json, L1_cell) = parse_L1_flag(L1);
  if (design) {
    L1_json = json::quote(batch::kDesignL1);
    L1_cell = batch::kDesignL1;
  }
  // Checked before anything is generated; a regular file appears whole or not at all.
  std::unique_ptr<files::OutputWriter> file;
  if (flags.given("--output")) file = std::make_unique<files::OutputWriter>(files::check_output(output, "--output"));
  std::string buffer;
  const auto emit = [&](bool last) {
    if (!last && buffer.size() < (1u << 16)) return;
    if (file) file->append(buffer);
    else std::cout << buffer;
    buffer.clear();
  };
  if (format == "csv") buffer += "id,a2,a3x,a3y,d1,d2,d3,L1\n";
  // One record at a time: the memory does not grow with --count.
  batch::for_each_generated_geometry(count, seed, [&](const batch::GeneratedGeometry& g) {
    if (format == "csv") {
      buffer += g.id;
      for (const auto& x : g.text) buffer += ',' + x;
      buffer += ',' + (L1_cell.empty() ? g.L1 : L1_cell) + '\n';
    } else {
      buffer += batch::generated_json_line(g, L1_json) + '\n';
    }
    emit(false);
  });
  emit(true);
  if (file) file->commit();
  std::cout.flush();
  if (!std::cout) throw std::runtime_error("write failed");
  return kExitOk;
}

}  // namespace cuspidal
