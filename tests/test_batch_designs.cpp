// Design records of a batch (issue 27, apps/analyses/batch/design_records.hpp): "L1": "all" read
// as one work item with its range and limits, bad design records naming their key, the design
// line read back (a stopped classification is its record's timeout), the CSV columns, and a small
// batch end to end whose design lines carry exactly the JSON of the classification run alone
// (write_classification_json on classify_over_L1 of the same design), a congruent design's
// uncertified one included.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "apps/analyses/batch/design_records.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/edges/io/geometry_input.hpp"

using namespace cuspidal;
using namespace cuspidal::batch;

namespace {

const std::string kSmall = R"("a2":"20","a3x":"12.8","a3y":"9","d1":"5","d2":"3","d3":"4")";
const std::string kCongruent = R"("a2":"5","a3x":"16/5","a3y":"12/5","d1":"5","d2":"3","d3":"4")";

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(f, l)) out.push_back(l);
  return out;
}

std::string field_of_error(const Record& r) { return r.error.substr(0, r.error.find(':')); }

// The payload of a design line: the value of its "design" key, as text.
std::string payload_of(const std::string& line) {
  const size_t at = line.find(",\"design\":");
  REQUIRE(at != std::string::npos);
  const size_t end = line.rfind(",\"time_ms\":");
  return line.substr(at + 10, end - at - 10);
}

}  // namespace

TEST_CASE("design records: L1 all is one work item, with its range, limits and bad keys named", "[batch][batch_designs]") {
  const Record r = record_from_json_line(R"({"id":"d",)" + kSmall + R"(,"L1":"all"})", 3);
  REQUIRE(r.ok());
  REQUIRE(r.design);
  CHECK(r.design->from == 0);
  CHECK_FALSE(r.design->to);
  REQUIRE(r.slices.size() == 1);
  CHECK(r.slices[0].L1_text == "all");
  CHECK(slice_key(r, r.slices[0]).L1 == "all");

  const Record range = record_from_json_line(R"({"id":"d",)" + kSmall + R"(,"L1":"all","from":"10","to":25.5})", 1);
  REQUIRE(range.ok());
  CHECK(range.design->from == 10);
  REQUIRE(range.design->to);
  CHECK(*range.design->to == mpq_class(51, 2));
  CHECK(range.design->to_text == "25.5");
  const Record inf = record_from_json_line(R"({"id":"d",)" + kSmall + R"(,"L1":"all","from":"1/2","to":"inf"})", 1);
  REQUIRE(inf.ok());
  CHECK(inf.design->from == mpq_class(1, 2));
  CHECK_FALSE(inf.design->to);

  // A slice record keeps ignoring keys named from/to (metadata).
  const Record slice = record_from_json_line(R"({"id":"s",)" + kSmall + R"(,"L1":"15","from":"x"})", 1);
  REQUIRE(slice.ok());
  CHECK_FALSE(slice.design);

  const std::pair<const char*, const char*> bad[] = {
      {R"("L1":"all","from":"-1")", "from"},          {R"("L1":"all","from":"ten")", "from"},
      {R"("L1":"all","from":"5","to":"5")", "to"},    {R"("L1":"all","to":"0")", "to"},
      {R"("L1":"all","to":[1])", "to"},               {R"("L1":["all","15"])", "L1[0]"},
      {R"("L1":"all","limits":"L1=30..40","to":"20")", "limits"},
      {R"("L1":"all","limits":"L9=1..2")", "limits"},
  };
  for (const auto& [keys, field] : bad) {
    const Record b = record_from_json_line(R"({"id":"b",)" + kSmall + "," + keys + "}", 2);
    CAPTURE(keys, b.error);
    CHECK_FALSE(b.ok());
    CHECK(field_of_error(b) == field);
    CHECK_FALSE(b.design);
    CHECK(b.slices.empty());
  }

  // CSV: the L1 cell "all", from/to columns (an empty cell is none).
  const Input csv = parse_input("id,a2,a3x,a3y,d1,d2,d3,L1,from,to\n"
                                "a,20,12.8,9,5,3,4,all,,\n"
                                "b,20,12.8,9,5,3,4,all,10,20\n"
                                "c,20,12.8,9,5,3,4,15,10,20\n",
                                Format::Csv);
  REQUIRE(csv.records.size() == 3);
  REQUIRE(csv.records[0].design);
  CHECK_FALSE(csv.records[0].design->to);
  REQUIRE(csv.records[1].design);
  CHECK(*csv.records[1].design->to == 20);
  CHECK_FALSE(csv.records[2].design);
  CHECK(csv.slices == 3);
}

TEST_CASE("design lines: read back as results or as their record's timeout, CSV columns, timings apart",
          "[batch][batch_designs]") {
  const Record r = record_from_json_line(R"({"id":"d",)" + kSmall + R"(,"L1":"all","from":"10","to":"20"})", 4);
  REQUIRE(r.ok());
  const ClassificationOptions o = design_options(r, CuspOptions{}, 0);
  CHECK(o.from == 10);
  CHECK(*o.to == 20);
  CHECK(o.digits == 12);  // design's default, not the batch's --digits of slices
  // A classification stopped before anything was decided: certified false, its record's timeout.
  Classification stopped;
  stopped.stopped_by_time = true;
  stopped.failure = "stopped by the time limit while computing the family: no L1 is decided";
  const std::string line = design_line(r, stopped, o, 12.5);
  CAPTURE(line);
  const auto p = parse_output_line(line);
  REQUIRE(p);
  CHECK(p->design);
  CHECK(p->kind == Kind::Timeout);
  CHECK_FALSE(p->certified);
  CHECK(p->count == -1);
  CHECK(p->key == slice_key(r, r.slices[0]));
  CHECK(line.find("\"uncertified_reason\":\"stopped by the time limit") != std::string::npos);
  // Its payload is the classification's writer, the command `sweep` for a range.
  std::string pretty;
  write_classification_json(&pretty, stopped, *r.geometry, "sweep", o);
  const json::Value a = json::parse(pretty), b = json::parse(payload_of(line));
  CHECK(a.find("command")->text == "sweep");
  CHECK(b.find("command")->text == "sweep");
  CHECK(json::parse(payload_of(line)).find("stopped_by_time")->boolean);
  // A line that claims to be a design line but is not one of ours.
  CHECK_FALSE(parse_output_line(R"({"id":"d","line":4,"L1":"15","max_count":3,"certified":true,"stopped_by_time":false,"design":{}})"));
  CHECK_FALSE(parse_output_line(R"({"id":"d","line":4,"L1":"all","certified":true,"stopped_by_time":false,"design":{}})"));
  CHECK_FALSE(parse_output_line(R"({"id":"d","line":4,"L1":"all","max_count":3,"certified":true,"design":{}})"));

  // The CSV row: max_count and interval_count, count empty, timeout from stopped_by_time.
  const CsvColumns design_columns{false, true};
  const std::string header = csv_output_header(design_columns);
  CHECK(header == "id,line,a2,a3x,a3y,d1,d2,d3,L1,count,max_count,interval_count,certified,error,timeout,cusps_L2_L3,"
                  "time_ms,json");
  CHECK(csv_output_header(CsvColumns{}) == kCsvOutputHeader);
  CHECK(csv_output_header(CsvColumns{true, false}) == kCsvOutputHeaderLimits);
  for (const bool limits : {false, true})
    for (const bool design : {false, true}) CHECK(csv_output_header_columns(csv_output_header({limits, design})) == CsvColumns{limits, design});
  const std::vector<std::string> cells = split_csv_line(csv_output_row(line, design_columns));
  const std::vector<std::string> names = split_csv_line(header);
  REQUIRE(cells.size() == names.size());
  std::map<std::string, std::string> row;
  for (size_t i = 0; i < names.size(); ++i) row[names[i]] = cells[i];
  CHECK(row["L1"] == "all");
  CHECK(row["count"].empty());
  CHECK(row["max_count"] == "-1");
  CHECK(row["interval_count"] == "0");
  CHECK(row["certified"] == "false");
  CHECK(row["timeout"] == "true");
  CHECK(json_line_of_csv_row(csv_output_row(line, design_columns)) == line);
  CHECK(json_line_of_csv_row(csv_output_row(line, CsvColumns{true, true})) == line);
  CHECK(columns_of_line(line) == design_columns);

  // Timings apart, two lines of one record are equal; anything else is not.
  std::string other = line;
  other.replace(other.rfind("12.500"), 6, "99.000");
  CHECK(without_timings(other) == without_timings(line));
  const std::string timed = R"({"a":1,"design":{"x":[1],"timings_ms":{"family":3,"total":9}},"time_ms":1.5})";
  CHECK(without_timings(timed) == R"({"a":1,"design":{"x":[1]}})");
  CHECK(without_timings(R"({"a":2,"design":{"x":[1],"timings_ms":{"family":3,"total":9}},"time_ms":1.5})") !=
        without_timings(timed));
}

TEST_CASE("design records end to end: each line carries the classification run alone, a congruent one uncertified",
          "[batch][batch_designs]") {
  const std::string dir = std::filesystem::temp_directory_path() / ("cuspidal_batch_designs_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string input = dir + "/in.jsonl", output = dir + "/out.jsonl";
  {
    std::ofstream f(input);
    f << R"({"id":"congruent",)" << kCongruent << R"(,"L1":"all"})" << "\n";
    f << R"({"id":"small",)" << kSmall << R"(,"L1":"all","from":"14","to":"16"})" << "\n";
    f << R"({"id":"slice",)" << kSmall << R"(,"L1":"15"})" << "\n";
    f << R"({"id":"bad",)" << kSmall << R"(,"L1":"all","from":"3","to":"2"})" << "\n";
  }
  Options opt;
  opt.input = input;
  opt.output = output;
  opt.threads = 2;
  const Stats st = run(opt);
  CHECK(st.records == 4);
  CHECK(st.bad_records == 1);
  CHECK(st.designs == 2);
  CHECK(st.out_designs == 2);
  const std::vector<std::string> lines = read_lines(output);
  REQUIRE(lines.size() == 4);
  int designs = 0;
  for (const std::string& line : lines) {
    const auto p = parse_output_line(line);
    REQUIRE(p);
    if (p->key.line == 4) {
      CHECK(p->kind == Kind::Error);
      CHECK(line.find("\"error\":\"to: must be greater than from") != std::string::npos);
      continue;
    }
    if (!p->design) continue;
    ++designs;
    // The same design classified here, alone, with design's options, written by the same writer.
    const bool congruent = p->key.line == 1;
    const Geometry g = resolve_geometry(congruent ? "5,16/5,12/5,5,3,4" : "20,12.8,9,5,3,4");
    ClassificationOptions o;
    if (!congruent) {
      o.from = 14;
      o.to = 16;
    }
    const Classification c = classify_over_L1(g, o, engine_counter(g, CuspOptions{}));
    std::string alone;
    write_classification_json(&alone, c, g, congruent ? "design" : "sweep", o, {}, false);
    CHECK(without_timings(payload_of(line)) == without_timings(alone));
    CHECK(p->certified == c.certified);
    CHECK(p->count == c.max_count());
    if (congruent) {
      // Its cusps lie on removed factors and a special line: not classified, and the line says so.
      CHECK_FALSE(p->certified);
      CHECK(p->kind == Kind::Result);
      CHECK(line.find("\"uncertified_reason\":") != std::string::npos);
    } else {
      CHECK(c.certified);
      CHECK(c.intervals.size() >= 1);
      // The slice engine, an independent route, in the middle of each wide interval.
      for (const auto& iv : c.intervals) {
        if (!iv.hi || *iv.hi - iv.lo < mpq_class(1, 100)) continue;
        const mpq_class mid = (iv.lo + *iv.hi) / 2;
        const CuspReport rep = compute_cusps(g, mid, sweep_number(mid), CuspOptions{});
        REQUIRE(rep.certified);
        CHECK(int(rep.count()) == iv.count);
      }
    }
  }
  CHECK(designs == 2);
  std::filesystem::remove_all(dir);
}
