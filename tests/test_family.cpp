// Families of designs (issue 27, apps/analyses/family): the --vary spec and its exact values,
// the members (the parameter in its place, the platform scaled), the special classes against
// the hand-made catalogue of special designs and against the singular lines the slice engine
// finds, every row of a small family against classify_over_L1 run alone on the member and against
// the slice engine inside its intervals, invalid members as error rows, the resume (a torn row,
// a row of another family refused), and the map.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "apps/analyses/batch/design_records.hpp"
#include "apps/analyses/family/family.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "special_catalogue.hpp"

using namespace cuspidal;
using namespace cuspidal::family;
using cuspidal_test::kCatalogue;
using cuspidal_test::SpecialClass;

namespace {

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

std::string temp_path(const std::string& name) {
  return "/tmp/cuspidal_test_family_" + std::to_string(::getpid()) + "_" + name;
}

bool has_component(const CuspReport& r, const std::string& equation) {
  for (const auto& c : r.special_components)
    if (c.equation == equation) return true;
  return false;
}

}  // namespace

TEST_CASE("family: --vary specs, their exact values and the bad ones naming the field", "[family]") {
  const Vary v = parse_vary("scale=1/2..2:4", "--vary");
  CHECK(v.parameter == Parameter::Scale);
  const std::vector<mpq_class> values = v.values();
  REQUIRE(values.size() == 4);
  CHECK(values[0] == mpq_class(1, 2));
  CHECK(values[1] == 1);
  CHECK(values[2] == mpq_class(3, 2));
  CHECK(values[3] == 2);
  // Decimals are exact: 0.1 + k (0.3 - 0.1) / 2 is 1/10, 1/5, 3/10, never a double's neighbour.
  const std::vector<mpq_class> tenths = parse_vary("a3y=0.1..0.3:3", "--vary").values();
  CHECK(tenths == std::vector<mpq_class>{mpq_class(1, 10), mpq_class(1, 5), mpq_class(3, 10)});
  CHECK(parse_vary("d3 = 20.84..1:1", "--vary").values() == std::vector<mpq_class>{mpq_class(521, 25)});
  CHECK(parse_vary("a2=1..2:10000", "--vary").members == 10000);
  for (const char* bad : {"a3y", "a3y=1..2", "a3y=1:3", "b7=1..2:3", "a3y=2..1:3", "a3y=1..1:2", "a3y=1..2:0",
                          "a3y=1..2:10001", "a3y=1..2:x", "a3y=x..2:3", "a3y=1..2:-3", "a3y=..2:3", "=1..2:3"}) {
    CAPTURE(bad);
    CHECK(field_of([&] { parse_vary(bad, "--vary"); }) == "--vary");
  }
}

TEST_CASE("family: members put the value in its place, a scaled platform, invalid members name the field",
          "[family]") {
  const Geometry base = resolve_geometry("12,6,8,6,5,5");
  const Member m = make_member(base, Parameter::A3y, mpq_class(19, 2));
  REQUIRE(m.geometry);
  CHECK(m.value_text == "9.5");
  CHECK(m.geometry->a3y() == mpq_class(19, 2));
  CHECK(m.geometry->a2() == 12);
  CHECK(m.geometry->d3() == 5);
  const Member s = make_member(base, Parameter::Scale, mpq_class(1, 3));
  REQUIRE(s.geometry);
  CHECK(s.geometry->d1() == 2);
  CHECK(s.geometry->d2() == mpq_class(5, 3));
  CHECK(s.geometry->d3() == mpq_class(5, 3));
  CHECK(s.geometry->a3x() == 6);
  const Member t = make_member(base, Parameter::D3, 13);  // 13 > 6 + 5
  CHECK_FALSE(t.geometry);
  CHECK(t.error.find("d3") == 0);
  CHECK(t.error.find("triangle inequality") != std::string::npos);
  const Member c = make_member(resolve_geometry("12,6,0,6,5,5"), Parameter::A3x, 0);  // A3 = A1
  CHECK_FALSE(c.geometry);
  CHECK(c.error.find("a3x") == 0);
  const Member z = make_member(base, Parameter::Scale, 0);
  CHECK_FALSE(z.geometry);
  CHECK(z.error.find("d1") == 0);
}

TEST_CASE("family: the special classes of every catalogue design, and the engine's singular lines agree",
          "[family]") {
  const auto expected = [](SpecialClass k) -> std::vector<std::string> {
    switch (k) {
      case SpecialClass::Similar: return {"similar"};
      case SpecialClass::MirrorSimilar: return {"mirror-similar"};
      case SpecialClass::Congruent: return {"congruent"};
      case SpecialClass::MirrorCongruent: return {"mirror-congruent"};
      case SpecialClass::Collinear: return {"collinear-base"};
      case SpecialClass::CollinearFlat: return {"collinear-base", "flat-platform"};
    }
    return {};
  };
  for (const auto& d : kCatalogue) {
    CAPTURE(d.spec);
    const Geometry g = resolve_geometry(d.spec);
    const std::vector<std::string> classes = special_classes(g);
    const std::vector<std::string> want = expected(d.kind);
    CHECK(classes == want);
    // The slice engine's own route: the singular line alpha = 0 exactly for a direct similarity.
    if (d.kind == SpecialClass::Similar || d.kind == SpecialClass::Congruent || d.kind == SpecialClass::MirrorSimilar) {
      const CuspReport r = compute_cusps(g, 9, "9", CuspOptions{});
      CHECK(has_component(r, "alpha = 0") == (d.kind != SpecialClass::MirrorSimilar));
    }
  }
  for (const char* general : {"zein2006", "zein2006b", "12,6,7,6,5,5", "20,64/5,9,5,3,4"}) {
    CAPTURE(general);
    const Geometry g = resolve_geometry(general);
    const std::vector<std::string> classes = special_classes(g);
    // zein2006b has a flat platform (d1 = d2 + d3 there), nothing else.
    if (std::string(general) == "zein2006b") CHECK(classes == std::vector<std::string>{"flat-platform"});
    else CHECK(classes.empty());
    if (std::string(general) != "zein2006b") CHECK(compute_cusps(g, 9, "9", CuspOptions{}).special_components.empty());
  }
}

TEST_CASE("family: each row equals classify_over_L1 run alone on its member, and the engine inside its intervals",
          "[family]") {
  Request req;
  req.base_spec = "20,64/5,9,5,3,4";
  req.base = resolve_geometry(req.base_spec);
  req.vary = parse_vary("a3y=9..10.2:3", "--vary");  // 9, 9.6 (similar to the platform), 10.2
  req.threads = 2;
  req.output = temp_path("three.jsonl");
  const Result res = run(req);
  const std::vector<std::string> lines = lines_of(req.output);
  std::remove(req.output.c_str());
  REQUIRE(lines.size() == 3);
  REQUIRE(res.rows.size() == 3);
  CHECK(res.computed == 3);
  CHECK(res.missing == 0);
  const char* a3y[] = {"9", "9.6", "10.2"};
  for (size_t k = 0; k < 3; ++k) {
    const Row& row = res.rows[k];
    CAPTURE(row.value_text);
    CHECK(row.value_text == a3y[k]);
    // The member: the base with a3y replaced, written out by hand.
    const std::array<std::string, 6> texts = {"20", "12.8", a3y[k], "5", "3", "4"};
    CHECK(row.geometry == texts);
    GeometryInput in;
    for (size_t i = 0; i < 6; ++i) in.text[i] = texts[i];
    const Geometry g = Geometry::from_strings(in);
    CHECK(row.special == (k == 1 ? std::vector<std::string>{"similar"} : std::vector<std::string>{}));
    // classify_over_L1 alone, with design's defaults.
    const Classification c = classify_over_L1(g, ClassificationOptions{}, engine_counter(g, CuspOptions{}));
    REQUIRE(c.certified);
    CHECK(row.certified);
    CHECK(row.max_count == c.max_count());
    REQUIRE(row.intervals.size() == c.intervals.size());
    for (size_t i = 0; i < c.intervals.size(); ++i) {
      const auto& iv = c.intervals[i];
      const RowInterval& ri = row.intervals[i];
      CHECK(ri.L1_low == sweep_number(iv.lo));
      CHECK(ri.L1_high == (iv.hi ? sweep_number(*iv.hi) : std::string("inf")));
      CHECK(ri.low_included == iv.lo_included);
      CHECK(ri.high_included == iv.hi_included);
      CHECK(ri.count == iv.count);
      CHECK(ri.certified == iv.certified);
    }
    // The row's payload is the design JSON of the member.
    std::string line;
    for (const auto& l : lines)
      if (parse_row(l)->value == row.value) line = l;
    CHECK(line.find("\"design\":{\"command\":\"design\",\"geometry\":{\"a2\":\"20\",\"a3x\":\"12.8\",\"a3y\":\"" +
                        std::string(a3y[k]) + "\"") != std::string::npos);
    // The slice engine, an independent route, at the middle of the wider intervals.
    int checked = 0;
    for (const RowInterval& ri : row.intervals) {
      if (ri.L1_high == "inf" || checked >= 4) continue;
      const mpq_class lo = parse_exact_number(ri.L1_low, "L1"), hi = parse_exact_number(ri.L1_high, "L1");
      if (hi - lo < mpq_class(1, 100)) continue;
      const mpq_class mid = (lo + hi) / 2;
      const CuspReport r = compute_cusps(g, mid, sweep_number(mid), CuspOptions{});
      CAPTURE(ri.L1_low, ri.L1_high);
      REQUIRE(r.certified);
      CHECK(r.count() == ri.count);
      ++checked;
    }
    CHECK(checked >= 3);
  }
}

// A family through a special member of the other kind: a3y through 0, where the base is collinear
// (the test above crosses a base similar to the platform). Each row, the collinear one with its
// uncertified gaps included, equals classify_over_L1 run alone on the member: the same intervals
// and certificate, and the same design JSON as the row's payload (timings apart). Three designs
// twice: 11 s of CPU (24 s on 2 threads under load 5).
TEST_CASE("family: rows through a collinear base (a3y through 0) equal the design run alone", "[family]") {
  Request req;
  req.base_spec = "20,12.8,9,5,3,4";
  req.base = resolve_geometry(req.base_spec);
  req.vary = parse_vary("a3y=-1/2..1/2:3", "--vary");  // -0.5, 0 (collinear base), 0.5
  req.threads = 2;
  req.output = temp_path("collinear.jsonl");
  const Result res = run(req);
  const std::vector<std::string> lines = lines_of(req.output);
  std::remove(req.output.c_str());
  REQUIRE(res.rows.size() == 3);
  REQUIRE(lines.size() == 3);
  const char* a3y[] = {"-0.5", "0", "0.5"};
  for (size_t k = 0; k < 3; ++k) {
    const Row& row = res.rows[k];
    CAPTURE(row.value_text);
    CHECK(row.value_text == a3y[k]);
    CHECK(row.special == (k == 1 ? std::vector<std::string>{"collinear-base"} : std::vector<std::string>{}));
    const Geometry g = resolve_geometry(std::string("20,12.8,") + a3y[k] + ",5,3,4");
    ClassificationOptions o;
    o.threads = 2;
    const Classification c = classify_over_L1(g, o, engine_counter(g, CuspOptions{}));
    CHECK(row.certified == c.certified);
    CHECK(row.uncertified_reason.empty() == c.certified);
    CHECK(row.max_count == c.max_count());
    REQUIRE(row.intervals.size() == c.intervals.size());
    for (size_t i = 0; i < c.intervals.size(); ++i) {
      CHECK(row.intervals[i].L1_low == sweep_number(c.intervals[i].lo));
      CHECK(row.intervals[i].count == c.intervals[i].count);
      CHECK(row.intervals[i].certified == c.intervals[i].certified);
    }
    // The payload is what `design --json` writes for the member (one line, timings apart; a row on
    // one thread of its own, as design's default).
    std::string line;
    for (const auto& l : lines)
      if (parse_row(l)->value == row.value) line = l;
    const size_t at = line.find(",\"design\":");
    REQUIRE(at != std::string::npos);
    const std::string payload = line.substr(at + 10, line.rfind(",\"time_ms\":") - at - 10);
    const ClassificationOptions alone;  // design's defaults: one thread, as each of the two rows side by side
    std::string expected;
    write_classification_json(&expected, c, g, "design", alone, {}, false);
    CHECK(batch::without_timings(payload) == batch::without_timings(expected));
  }
}

TEST_CASE("family: invalid members are error rows, the resume keeps every row once and refuses another family",
          "[family]") {
  const std::string out = temp_path("rows.jsonl");
  std::remove(out.c_str());
  Request req;
  req.base_spec = "12,6,8,6,5,5";
  req.base = resolve_geometry(req.base_spec);
  req.vary = parse_vary("scale=0..1:3", "--vary");  // 0: no platform; 1/2 and 1: similar to the base
  req.output = out;
  const Result first = run(req);
  REQUIRE(first.rows.size() == 3);
  CHECK(first.computed == 3);
  const Row& invalid = first.rows[0];
  CHECK(invalid.value_text == "0");
  CHECK(invalid.error.find("d1") == 0);
  CHECK(invalid.error.find("must be positive") != std::string::npos);
  CHECK(first.rows[1].error.empty());
  CHECK(first.rows[1].geometry[3] == "3");    // d1 = 6 / 2
  CHECK(first.rows[1].geometry[4] == "2.5");  // d2 = 5 / 2
  CHECK(first.rows[2].special == std::vector<std::string>{"similar"});
  std::vector<std::string> lines = lines_of(out);
  REQUIRE(lines.size() == 3);

  // A kill leaves whole lines and perhaps a torn last one: keep one row, tear the next.
  std::string kept;
  for (const auto& l : lines)
    if (l.find("\"value\":\"0.5\"") != std::string::npos) kept = l;
  REQUIRE(!kept.empty());
  {
    std::ofstream f(out, std::ios::trunc);
    f << kept << "\n" << lines[0].substr(0, lines[0].size() / 2);
  }
  req.resume = true;
  const Result second = run(req);
  CHECK(second.already_done == 1);
  CHECK(second.computed == 2);
  CHECK(second.dropped_torn_bytes > 0);
  lines = lines_of(out);
  REQUIRE(lines.size() == 3);
  std::set<std::string> keys;
  for (const auto& l : lines) {
    const auto r = parse_row(l);
    REQUIRE(r);
    keys.insert(r->key());
  }
  CHECK(keys == std::set<std::string>{"scale=0", "scale=1/2", "scale=1"});
  for (size_t k = 0; k < 3; ++k) CHECK(second.rows[k].counts() == first.rows[k].counts());
  // Resumed again: nothing to compute. A line that is no row and a row twice (a hand edit, an OS
  // crash) are dropped: the file is rewritten with the good rows only.
  {
    std::ofstream f(out, std::ios::app);
    f << "{\"not\": \"a row\"}\n" << lines[1] << "\n";
  }
  const Result third = run(req);
  CHECK(third.computed == 0);
  CHECK(third.already_done == 3);
  CHECK(third.dropped_invalid_lines == 1);
  CHECK(third.dropped_duplicate_lines == 1);
  CHECK(lines_of(out) == lines);
  // A finer family reuses the rows at its values and computes the new ones; the output's rows of
  // other values are counted stale.
  Request finer = req;
  finer.vary = parse_vary("scale=0..1/2:2", "--vary");
  const Result fourth = run(finer);
  CHECK(fourth.already_done == 2);
  CHECK(fourth.computed == 0);
  CHECK(fourth.stale_rows == 1);

  // Another base at the same values: refused before anything is computed, naming the resume.
  Request other = req;
  other.base_spec = "12,6,7,6,5,5";
  other.base = resolve_geometry(other.base_spec);
  try {
    run(other);
    FAIL("a row of another family was accepted");
  } catch (const batch::RunInputError& e) {
    CHECK(e.which() == batch::RunInput::Resume);
    CHECK(e.problem().find("a3y") != std::string::npos);
  }
  CHECK(lines_of(out).size() == 3);
  std::remove(out.c_str());
}

TEST_CASE("family: the map has a band for every row, a legend entry for every count, the strips between rows pale",
          "[family]") {
  Request req;
  req.base_spec = "12,6,8,6,5,5";
  req.base = resolve_geometry(req.base_spec);
  req.vary = parse_vary("scale=0..1:3", "--vary");
  const Result res = run(req);
  const plot::Figure f = family_map(req, res);
  std::set<int> counts;
  size_t intervals = 0;
  for (const Row& r : res.rows) {
    intervals += r.intervals.size();
    for (const auto& iv : r.intervals)
      if (iv.certified) counts.insert(iv.count);
  }
  size_t drawn = 0, count_legends = 0;
  bool between = false, invalid = false;
  for (const auto& b : f.boxes) {
    if (b.legend.find("cusp") != std::string::npos) ++count_legends;
    if (b.legend.find("between rows") != std::string::npos) between = b.at.size() == 2;
    if (b.legend.find("not a design") != std::string::npos) invalid = b.at.size() == 1;
    if (b.legend.find("cusp") != std::string::npos || (b.legend.empty() && b.min_px > 0)) drawn += b.at.size();
  }
  CHECK(count_legends == counts.size());
  CHECK(drawn == intervals);  // every interval of every row, the narrow ones too
  CHECK(between);
  CHECK(invalid);
  const std::string svg = temp_path("map.svg");
  std::string why;
  CHECK(plot_family(req, res, svg, &why));
  std::remove(svg.c_str());
}
