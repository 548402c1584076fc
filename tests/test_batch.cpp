// Issue 5: the pieces of `cuspidal batch`, `merge` and `generate` (apps/analyses/batch/batch.hpp).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/edges/files/files.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace cuspidal::batch;

namespace {

const std::string kZein = R"("a2":"15.91","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","d3":"20.84")";

std::string temp_dir() {
  char tmpl[] = "/tmp/cuspidal_batch_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  REQUIRE(d != nullptr);
  return d;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(f, l)) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("UTF-8 validation", "[batch]") {
  size_t at = 0;
  CHECK(valid_utf8("plain ascii"));
  CHECK(valid_utf8("\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"));
  CHECK_FALSE(valid_utf8("ab\xFF", &at));
  CHECK(at == 2);
  CHECK_FALSE(valid_utf8("\xC3", &at));                // truncated
  CHECK_FALSE(valid_utf8("\xC0\xAF"));                  // overlong
  CHECK_FALSE(valid_utf8("\xED\xA0\x80"));              // surrogate
  CHECK_FALSE(valid_utf8("\xF4\x90\x80\x80"));          // > U+10FFFF
  CHECK_FALSE(valid_utf8("x\xE2\x82y", &at));
  CHECK(at == 1);
}

TEST_CASE("CSV line splitting", "[batch]") {
  CHECK(split_csv_line("a,b,c") == std::vector<std::string>{"a", "b", "c"});
  CHECK(split_csv_line(" a , b ,") == std::vector<std::string>{"a", "b", ""});
  CHECK(split_csv_line(R"("x, y","say ""hi""",3)") == std::vector<std::string>{"x, y", R"(say "hi")", "3"});
  CHECK_THROWS_AS(split_csv_line(R"("open,2)"), InputError);
  CHECK_THROWS_AS(split_csv_line(R"(a"b,2)"), InputError);
}

TEST_CASE("a JSON Lines record is read exactly", "[batch]") {
  const Record r = record_from_json_line(R"({"id":"z","a2":15.91,"a3x":0,"a3y":"10","d1":"17.04","d2":"16.54",)"
                                         R"("d3":"20.84","L1":[14.98,"3/2",{"from":"1","to":"2","slices":3}],"note":"x"})",
                                         4);
  REQUIRE(r.ok());
  CHECK(r.line == 4);
  CHECK(r.id_json == "\"z\"");
  CHECK(r.geometry->a2() == mpq_class(1591, 100));
  REQUIRE(r.slices.size() == 4);  // 14.98, 3/2, 1, 2 (the range's 1.5 equals 3/2: dropped)
  CHECK(r.slices[0].L1_text == "14.98");
  CHECK(r.slices[0].L1 == mpq_class(749, 50));
  CHECK(r.slices[1].L1_text == "3/2");
  CHECK(r.slices[2].L1_text == "1");
  CHECK(r.slices[3].L1_text == "2");
  const Record n = record_from_json_line("{\"id\":17," + kZein + ",\"L1\":\"5\"}", 1);
  REQUIRE(n.ok());
  CHECK(n.id_json == "17");
  const Record p = record_from_json_line(R"({"id":"p","geometry":"zein2006","L1":"14.98"})", 1);
  REQUIRE(p.ok());
  CHECK(p.geometry->d3() == mpq_class(521, 25));
  // A surrogate pair is one code point (U+1F600), echoed as UTF-8; a 31-digit L1 stays exact.
  const Record s = record_from_json_line(R"({"id":"\ud83d\ude00","geometry":"zein2006","L1":1000000000000000000000000000001})", 1);
  REQUIRE(s.ok());
  CHECK(s.id_json == "\"\xF0\x9F\x98\x80\"");
  CHECK(s.slices[0].L1 == mpq_class("1000000000000000000000000000001"));
  CHECK(s.slices[0].L1_text == "1000000000000000000000000000001");
}

TEST_CASE("bad records carry the reason, the field and the id when readable", "[batch]") {
  struct Case {
    std::string line, id, word;
  };
  const std::vector<Case> cases = {
      {R"({"id":"a","a2":"1x","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","d3":"20.84","L1":"1"})", "\"a\"", "a2"},
      {R"({"id":"b","a2":"15.91","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","L1":"1"})", "\"b\"", "d3"},
      {R"({"id":"c","a2":"15.91","a3x":"0","a3y":"10","d1":"1","d2":"1","d3":"20.84","L1":"1"})", "\"c\"", "triangle"},
      {R"({"id":"d","a2":"15.91","a3x":"0","a3y":"0","d1":"17.04","d2":"16.54","d3":"20.84","L1":"1"})", "\"d\"", "coincident"},
      {"{\"id\":\"e\"," + kZein + ",\"L1\":\"0\"}", "\"e\"", "positive"},
      {"{\"id\":\"f\"," + kZein + ",\"L1\":{\"from\":\"1\",\"to\":\"2\",\"step\":\"1\"}}", "\"f\"", "step"},
      {"{\"id\":\"g\"," + kZein + ",\"L1\":{\"from\":\"1\",\"to\":\"2\",\"slices\":\"9999999\"}}", "\"g\"", "slices"},
      {"{\"id\":\"h\"," + kZein + ",\"L1\":true}", "\"h\"", "L1"},
      {"{\"id\":01," + kZein + ",\"L1\":\"1\"}", "", "id"},
      {"{\"id\":\"\\ud800\"," + kZein + ",\"L1\":\"1\"}", "", "UTF-8"},
      {"{" + kZein + ",\"L1\":\"1\"}", "", "id"},
      {"\xff\xfe", "", "UTF-8"},
      {"{\"id\":\"x\"", "", "JSON"},
      {"42", "", "object"},
      {"{\"id\":\"i\",\"geometry\":\"nonesuch\",\"L1\":\"1\"}", "\"i\"", "preset"},
      {"{\"id\":\"j\",\"geometry\":\"zein2006\",\"L1\":\"1\",\"L1\":\"2\"}", "", "duplicate key \"L1\""},
      {"{\"id\":\"k\"," + kZein + ",\"L1\":1.2.3}", "", "L1"},
  };
  for (const auto& c : cases) {
    INFO(c.line);
    const Record r = record_from_json_line(c.line, 9);
    CHECK_FALSE(r.ok());
    CHECK(r.line == 9);
    CHECK(r.id_json == c.id);
    CHECK(r.error.find(c.word) != std::string::npos);
    CHECK(r.slices.empty());
    CHECK(valid_utf8(error_line(r.line, r.id_json, nullptr, r.error)));
  }
}

TEST_CASE("input files: JSON Lines and CSV, blank lines ignored, line numbers kept", "[batch]") {
  const std::string jsonl = "\xEF\xBB\xBF{\"id\":1," + kZein + ",\"L1\":\"1\"}\r\n\n  \ngarbage\n{\"id\":2," + kZein +
                            ",\"L1\":\"2\"}";
  const Input a = parse_input(jsonl, Format::Auto, "x.txt");
  CHECK(a.format == Format::JsonLines);
  REQUIRE(a.records.size() == 3);
  CHECK(a.blank_lines == 2);
  CHECK(a.records[0].ok());
  CHECK(a.records[0].line == 1);
  CHECK_FALSE(a.records[1].ok());
  CHECK(a.records[1].line == 4);
  CHECK(a.records[2].ok());
  CHECK(a.records[2].line == 5);

  const std::string csv =
      "L1,id,a2,a3x,a3y,d1,d2,d3,comment\n14.98;15,z,15.91,0,10,17.04,16.54,20.84,paper\n1..2:3,r,15.91,0,10,17.04,16.54,"
      "20.84,\n1,short\n";
  const Input c = parse_input(csv, Format::Auto, "in.csv");
  CHECK(c.format == Format::Csv);
  REQUIRE(c.records.size() == 3);
  CHECK(c.records[0].line == 2);
  CHECK(c.records[0].id_json == "\"z\"");
  REQUIRE(c.records[0].slices.size() == 2);
  REQUIRE(c.records[1].slices.size() == 3);
  CHECK(c.records[1].slices[1].L1_text == "1.5");
  CHECK_FALSE(c.records[2].ok());
  CHECK_THROWS_AS(parse_input("id,a2\n1,2\n", Format::Csv), InputError);
}

TEST_CASE("an input file read a line at a time gives the records of the whole text", "[batch]") {
  // BOM, CRLF, blank and whitespace lines, a line beyond the limit (CRLF: its length without
  // the '\r'), no final newline; JSON Lines and CSV, whole and by shards.
  const std::string zein = "{\"id\":1," + kZein + ",\"L1\":\"1\"}";
  const std::string long_line = "{\"id\":\"long\",\"pad\":\"" + std::string(files::kMaxLineBytes, 'x') + "\"}";
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"a.jsonl", "\xEF\xBB\xBF" + zein + "\r\n\n \t\r\ngarbage\r\n" + long_line + "\r\n" + zein},
      {"b.txt", "\n\n" + zein + "\n" + long_line},
      {"c.csv", "\xEF\xBB\xBF\r\nid,a2,a3x,a3y,d1,d2,d3,L1\r\n1,15.91,0,10,17.04,16.54,20.84,1;2\r\n\r\n1,2\r\n2,15.91,0,10,17.04,16.54,20.84,3"},
      {"d.jsonl", ""},
      {"e.jsonl", "\xEF\xBB\xBF"},
      {"f.jsonl", "\n\n\n"},
  };
  const std::string dir = temp_dir();
  for (const auto& [name, text] : inputs) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    for (const Shard sh : {Shard{1, 1}, Shard{1, 2}, Shard{2, 2}, Shard{3, 4}}) {
      INFO(name << " shard " << sh.k << "/" << sh.n);
      const Input a = parse_input(text, Format::Auto, name, nullptr, &sh);
      const Input b = read_input(path, Format::Auto, nullptr, &sh);
      CHECK(a.format == b.format);
      CHECK(a.blank_lines == b.blank_lines);
      CHECK(a.slices == b.slices);
      REQUIRE(a.records.size() == b.records.size());
      for (size_t i = 0; i < a.records.size(); ++i) {
        CHECK(a.records[i].line == b.records[i].line);
        CHECK(a.records[i].id_json == b.records[i].id_json);
        CHECK(a.records[i].error == b.records[i].error);
        CHECK(a.records[i].slices.size() == b.records[i].slices.size());
      }
    }
    std::filesystem::remove(path);
  }
  CHECK_THROWS_AS(read_input(dir + "/none", Format::Auto), RunInputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("too many records for one run are refused before any is parsed", "[batch]") {
  const std::string dir = temp_dir();
  const std::string path = dir + "/many.jsonl";
  {
    std::ofstream f(path);
    for (size_t i = 0; i <= kMaxRecordsPerRun; ++i) f << "x\n\n";
  }
  try {
    read_input(path, Format::Auto);
    FAIL("not refused");
  } catch (const RunInputError& e) {
    CHECK(e.which() == RunInput::InputFile);
    CHECK(std::string(e.what()).find("about " + std::to_string(kMaxRecordsPerRun + 1) + " records") != std::string::npos);
  }
  const Shard half{2, 2};  // the even lines: blank, so nothing to refuse
  const Input in = read_input(path, Format::Auto, nullptr, &half);
  CHECK(in.records.empty());
  CHECK(in.blank_lines == long(kMaxRecordsPerRun) + 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("output lines round-trip through their keys", "[batch]") {
  const Record r = record_from_json_line("{\"id\":\"k\"," + kZein + ",\"L1\":[\"1\",\"2.50\"]}", 12);
  REQUIRE(r.ok());
  CuspReport rep;
  rep.certified = false;
  rep.uncertified_reasons = {"because"};
  const std::string res = result_line(r, r.slices[1], rep, 12.5);
  CHECK(res.find('\n') == std::string::npos);
  auto o = parse_output_line(res);
  REQUIRE(o);
  CHECK(o->kind == Kind::Result);
  CHECK(o->key == slice_key(r, r.slices[1]));
  CHECK(o->key.L1 == "2.50");
  CHECK(o->count == 0);
  CHECK_FALSE(o->certified);
  auto t = parse_output_line(timeout_line(r, r.slices[0], 2, 2001));
  REQUIRE(t);
  CHECK(t->kind == Kind::Timeout);
  CHECK(t->key == slice_key(r, r.slices[0]));
  auto e = parse_output_line(error_line(3, "", nullptr, "bad"));
  REQUIRE(e);
  CHECK(e->kind == Kind::Error);
  CHECK(e->key == Key{3, "", false, ""});
  CHECK_FALSE(parse_output_line(""));
  CHECK_FALSE(parse_output_line(res.substr(0, res.size() - 1)));
  CHECK_FALSE(parse_output_line("{\"line\":1}"));
  CHECK_FALSE(parse_output_line("{\"line\":0,\"error\":\"x\"}"));

  CHECK(merge_order(Key{1, "", true, "10"}, Key{2, "", true, "1"}));
  CHECK(merge_order(Key{2, "", false, ""}, Key{2, "", true, "1"}));
  CHECK(merge_order(Key{2, "", true, "9.5"}, Key{2, "", true, "10"}));  // by value, not text
  CHECK_FALSE(merge_order(Key{2, "", true, "10"}, Key{2, "", true, "9.5"}));
}

TEST_CASE("scan of an existing output: torn tail, invalid and duplicate lines", "[batch]") {
  const std::string a = error_line(1, "\"a\"", nullptr, "x"), b = error_line(2, "\"b\"", nullptr, "y");
  {
    std::istringstream in(a + "\n" + b + "\n");
    const ExistingOutput ex = scan_output(in);
    CHECK(ex.lines.size() == 2);
    CHECK(ex.clean());
    CHECK_FALSE(ex.torn_tail());
  }
  {
    std::istringstream in(a + "\n" + b.substr(0, 7));
    const ExistingOutput ex = scan_output(in);
    CHECK(ex.lines.size() == 1);
    CHECK(ex.torn_tail());
    CHECK(ex.complete_bytes == a.size() + 1);
    CHECK(ex.clean());
  }
  {
    std::istringstream in(a + "\n" + std::string(5, '\0') + "\n" + a + "\n" + b);  // b: complete JSON, no newline
    const ExistingOutput ex = scan_output(in);
    CHECK(ex.lines.size() == 1);
    CHECK(ex.invalid_lines == 1);
    CHECK(ex.duplicate_lines == 1);
    CHECK(ex.torn_tail());
  }
}

TEST_CASE("shards partition the lines", "[batch]") {
  const Shard s = parse_shard("3/4", "shard");
  CHECK(s.k == 3);
  CHECK(s.n == 4);
  for (const char* bad : {"0/4", "5/4", "4", "a/b", "1/0", "-1/4", "1/4/2", ""}) CHECK_THROWS_AS(parse_shard(bad, "shard"), InputError);
  for (long line = 1; line <= 50; ++line) {
    int owners = 0;
    for (long k = 1; k <= 4; ++k) owners += Shard{k, 4}.contains(line);
    CHECK(owners == 1);
  }
}

TEST_CASE("generate: deterministic, valid, paper-sized geometries", "[batch]") {
  const auto a = generate_geometries(300, 42), b = generate_geometries(300, 42), c = generate_geometries(300, 43);
  REQUIRE(a.size() == 300);
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].text == b[i].text);
    CHECK(a[i].L1 == b[i].L1);
    differs = differs || a[i].text != c[i].text;
    GeometryInput in;
    in.text = a[i].text;
    const Geometry g = Geometry::from_strings(in);  // throws if invalid
    CHECK_FALSE(g.flat_platform());
    CHECK(g.a3y() != 0);
    CHECK(g.d1() < g.d2() + g.d3());
    CHECK(g.d2() < g.d1() + g.d3());
    CHECK(g.d3() < g.d1() + g.d2());
    CHECK(g.a2() >= 10);
    CHECK(g.a2() <= 20);
    for (const auto& t : a[i].text) {
      INFO(t);
      const size_t dot = t.find('.');
      REQUIRE(dot != std::string::npos);
      CHECK(t.size() - dot == 3);  // exactly two decimals
    }
    const Record r = record_from_json_line(generated_json_line(a[i]), long(i) + 1);
    CHECK(r.ok());
  }
  CHECK(differs);
  // The same on every platform (own splitmix64, no std:: distributions):
  const auto g1 = generate_geometries(1, 1);
  CHECK(generated_json_line(g1[0]) ==
        R"({"id":"gen-1-1","a2":"12.40","a3x":"13.19","a3y":"11.38","d1":"23.43","d2":"20.21","d3":"10.32","L1":"19.71"})");
}

TEST_CASE("a small batch end to end: errors, results, resume after a torn line", "[batch]") {
  const std::string dir = temp_dir();
  const std::string in = dir + "/in.jsonl", out = dir + "/out.jsonl";
  {
    std::ofstream f(in);
    f << "{\"id\":\"z\"," << kZein << ",\"L1\":[\"14.98\",\"15\"]}\n";
    f << "{\"id\":\"bad\",\"a2\":\"x\"}\n";
  }
  Options opt;
  opt.input = in;
  opt.output = out;
  opt.threads = 2;
  Stats s = run(opt);
  CHECK(s.records == 2);
  CHECK(s.bad_records == 1);
  CHECK(s.slices == 2);
  CHECK(s.computed == 2);
  CHECK(s.out_results == 2);
  CHECK(s.out_errors == 1);
  CHECK(s.histogram[6] == 2);
  auto lines = read_lines(out);
  REQUIRE(lines.size() == 3);
  // Tear the last line, resume: the same three records again.
  const std::string last = lines.back();
  {
    std::ofstream f(out, std::ios::trunc);
    for (size_t i = 0; i + 1 < lines.size(); ++i) f << lines[i] << "\n";
    f << last.substr(0, last.size() / 2);
  }
  opt.resume = true;
  s = run(opt);
  CHECK(s.dropped_torn_bytes == long(last.size() / 2));
  CHECK(s.computed + s.already_done == 2);
  CHECK(s.out_results + s.out_errors == 3);
  auto again = read_lines(out);
  CHECK(again.size() == 3);
  std::set<Key> keys;
  for (const auto& l : again) {
    auto o = parse_output_line(l);
    REQUIRE(o);
    keys.insert(o->key);
  }
  CHECK(keys.size() == 3);
  std::remove(in.c_str());
  std::remove(out.c_str());
  rmdir(dir.c_str());
}

TEST_CASE("a run that fails names its bad input and leaks no descriptor", "[batch]") {
  const std::string dir = temp_dir();
  const std::string in = dir + "/in.jsonl";
  {
    std::ofstream f(in);
    f << "{\"id\":\"z\"," << kZein << ",\"L1\":\"14.98\"}\n";
  }
  auto open_fds = []() {
    long n = 0;
    for (auto it = std::filesystem::directory_iterator("/proc/self/fd"); it != std::filesystem::directory_iterator(); ++it) ++n;
    return n;
  };
  const long before = open_fds();
  Options opt;
  opt.input = in;
  opt.output = "/dev/null";  // opened and locked, then refused: a resume needs a regular file
  opt.resume = true;
  try {
    run(opt);
    FAIL("no error");
  } catch (const RunInputError& e) {
    CHECK(e.which() == RunInput::Resume);
  }
  opt.resume = false;
  opt.output = in;  // the input itself
  try {
    run(opt);
    FAIL("no error");
  } catch (const RunInputError& e) {
    CHECK(e.which() == RunInput::OutputFile);
  }
  CHECK(open_fds() == before);
  std::remove(in.c_str());
  rmdir(dir.c_str());
}

namespace {

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// A child that writes `target` through a ReplacementFile (as generate, merge, the figures and
// path --animate do), says so on a pipe and waits; the parent signals it. Its exit status.
int signalled_writer(const std::string& target, int sig) {
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(ready[0]);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);  // whatever the test runner ignores
    end_with_temporaries_removed({SIGINT, SIGTERM, SIGHUP});
    files::ReplacementFile f(target, ".tmp-");
    f.append(std::string(3 << 20, 'x'));  // past the buffer: on disk
    if (::write(ready[1], "w", 1) != 1) ::_exit(3);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  CHECK(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  CHECK(exists(target + ".tmp-" + std::to_string(pid)));
  ::kill(pid, sig);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  CHECK_FALSE(exists(target + ".tmp-" + std::to_string(pid)));
  return status;
}

}  // namespace

TEST_CASE("a signal during a write removes the temporary file and ends the process by itself", "[batch][files]") {
  const std::string dir = temp_dir();
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << sig);
    const int status = signalled_writer(dir + "/out.svg", sig);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK_FALSE(exists(dir + "/out.svg"));
  }
  // In the process: the table of temporary files names the live ones only, and a child made by
  // fork leaves its parent's alone.
  {
    files::ReplacementFile a(dir + "/a.jsonl", ".tmp-");
    a.append("a\n");
    {
      files::ReplacementFile b(dir + "/b.jsonl", ".tmp-");
      b.append("b\n");
      b.commit();
    }
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      files::remove_temporary_files();
      ::_exit(0);
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(exists(a.temporary_path()));
    files::remove_temporary_files();
    CHECK_FALSE(exists(a.temporary_path()));
    CHECK(exists(dir + "/b.jsonl"));  // committed: not a temporary file any more
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("stale temporary files of dead processes are removed, those of live ones kept", "[batch][files]") {
  const std::string dir = temp_dir();
  const std::string target = dir + "/f.jsonl";
  const pid_t dead = ::fork();  // a PID that was a process a moment ago
  REQUIRE(dead >= 0);
  if (dead == 0) ::_exit(0);
  REQUIRE(::waitpid(dead, nullptr, 0) == dead);
  REQUIRE(::kill(dead, 0) != 0);
  const std::string live = std::to_string(::getppid());
  const std::vector<std::string> gone = {".tmp-" + std::to_string(dead)};
  const std::vector<std::string> kept = {".tmp-" + live, ".tmp-0" + std::to_string(dead), ".tmp-x",
                                         ".tmp-", ".resume-" + std::to_string(dead), ".tmp-" + std::to_string(dead) + "x"};
  for (const auto& suffix : gone) std::ofstream(target + suffix) << "stale";
  for (const auto& suffix : kept) std::ofstream(target + suffix) << "keep";
  std::filesystem::create_directory(dir + "/g.jsonl.tmp-" + std::to_string(dead));  // not a file
  std::ofstream(dir + "/other.jsonl.tmp-" + std::to_string(dead)) << "another target's";
  files::write_output_file(target, "--output", "new\n");
  for (const auto& suffix : gone) CHECK_FALSE(exists(target + suffix));
  for (const auto& suffix : kept) CHECK(exists(target + suffix));
  CHECK(exists(dir + "/g.jsonl.tmp-" + std::to_string(dead)));
  CHECK(exists(dir + "/other.jsonl.tmp-" + std::to_string(dead)));
  CHECK(read_lines(target) == std::vector<std::string>{"new"});
  // The tag is the writer's: a resume's rewrite removes dead runs' OUTPUT.resume-PID.
  files::remove_stale_temporaries(target, ".resume-");
  CHECK_FALSE(exists(target + ".resume-" + std::to_string(dead)));
  std::filesystem::remove_all(dir);
}

TEST_CASE("records with joint limits: count_within_limits, each cusp's within_limits, bad limits as error lines",
          "[batch]") {
  // The parsed record: the JSON form, one range for the three legs, the --limits spelling.
  const Record a = record_from_json_line("{\"id\":1," + kZein + ",\"L1\":\"14.98\",\"limits\":{\"L2\":[\"0\",\"2\"]}}", 1);
  REQUIRE(a.ok());
  REQUIRE(a.limits);
  CHECK(a.limits->describe() == "L2 in [0, 2]");
  const Record b = record_from_json_line("{\"id\":2," + kZein + ",\"L1\":\"14.98\",\"limits\":[\"5\",\"30\"]}", 2);
  REQUIRE(b.limits);
  CHECK(b.limits->describe() == "L1 in [5, 30], L2 in [5, 30], L3 in [5, 30]");
  const Record c = record_from_json_line("{\"id\":3," + kZein + ",\"L1\":\"14.98\",\"limits\":\"L3=1..inf\"}", 3);
  REQUIRE(c.limits);
  CHECK(c.limits->describe() == "L3 in [1, inf)");
  CHECK_FALSE(record_from_json_line("{\"id\":4," + kZein + ",\"L1\":\"14.98\"}", 4).limits);
  // Bad limits: an error record naming the field.
  for (const std::string& bad : {std::string("{\"L2\":[\"30\",\"5\"]}"), std::string("[\"-1\",\"5\"]"),
                                 std::string("{\"L4\":[\"1\",\"2\"]}"), std::string("5"), std::string("\"5-30\"")}) {
    const Record r = record_from_json_line("{\"id\":5," + kZein + ",\"L1\":\"14.98\",\"limits\":" + bad + "}", 5);
    INFO(bad << ": " << r.error);
    CHECK_FALSE(r.ok());
    CHECK(r.error.rfind("limits", 0) == 0);
    CHECK_FALSE(r.limits);
  }
  // A run: the results judged against the limits, the L1 outside its range an error line.
  const std::string dir = temp_dir();
  const std::string in = dir + "/in.jsonl", out = dir + "/out.csv";
  {
    std::ofstream f(in);
    f << "{\"id\":\"z\"," << kZein << ",\"L1\":[\"14.98\",\"3\"],\"limits\":{\"L1\":[\"5\",\"30\"],\"L2\":[\"0\",\"2\"]}}\n";
    f << "{\"id\":\"bad\"," << kZein << ",\"L1\":\"14.98\",\"limits\":{\"L2\":[\"30\",\"5\"]}}\n";
    f << "{\"id\":\"free\"," << kZein << ",\"L1\":\"14.98\"}\n";
  }
  Options opt;
  opt.input = in;
  opt.output = out;
  opt.threads = 2;
  const Stats s = run(opt);
  CHECK(s.out_results == 2);
  CHECK(s.out_errors == 2);
  const auto rows = read_lines(out);
  REQUIRE(rows.size() == 5);
  CHECK(rows[0] == kCsvOutputHeaderLimits);
  int judged = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto line = json_line_of_csv_row(rows[i]);
    REQUIRE(line);
    CHECK(split_csv_line(rows[i]).size() == 17);
    const json::Value v = json::parse(*line);
    const std::string id = v.find("id")->text, L1 = v.find("L1") ? v.find("L1")->text : "";
    if (id == "z" && L1 == "14.98") {
      ++judged;
      int inside = 0;
      for (const auto& cusp : v.find("cusps")->array) {
        const bool expected = std::stod(cusp.find("L2")->text) <= 2;  // the cusps' L2 are far from 2
        CHECK(cusp.find("within_limits")->type == json::Value::Bool);
        CHECK(cusp.find("within_limits")->boolean == expected);
        CHECK((cusp.find("within_limits_reason") != nullptr) == !expected);
        inside += expected;
      }
      CHECK(v.find("count_within_limits")->text == std::to_string(inside));
      CHECK(inside == 1);
      CHECK(v.find("limits") != nullptr);
    } else if (id == "z") {
      CHECK(L1 == "3");
      CHECK(v.find("error")->text.find("L1: 3 is outside the joint limits L1 in [5, 30]") == 0);
    } else if (id == "bad") {
      CHECK(v.find("error")->text.rfind("limits L2: ", 0) == 0);
    } else {
      CHECK(id == "free");
      CHECK(v.find("count_within_limits") == nullptr);
      CHECK(v.find("cusps")->array.at(0).find("within_limits") == nullptr);
    }
  }
  CHECK(judged == 1);
  std::remove(in.c_str());
  std::remove(out.c_str());
  rmdir(dir.c_str());
}

TEST_CASE("CSV outputs: the count_within_limits column only when a record has limits, both forms read back", "[batch]") {
  const std::string with = "{\"id\":\"z\",\"line\":1,\"L1\":\"14.98\",\"count\":6,\"count_within_limits\":2,\"certified\":true,\"cusps\":[]}";
  const std::string without = "{\"id\":\"z\",\"line\":2,\"L1\":\"14.98\",\"count\":6,\"certified\":true,\"cusps\":[]}";
  CHECK(has_count_within_limits(with));
  CHECK_FALSE(has_count_within_limits(without));
  CHECK_FALSE(has_count_within_limits("{\"id\":\"count_within_limits\",\"line\":3}"));
  const auto plain = split_csv_line(csv_output_row(with));
  const auto column = split_csv_line(csv_output_row(with, true));
  CHECK(plain.size() == 16);
  REQUIRE(column.size() == 17);
  CHECK(column[9] == "6");
  CHECK(column[10] == "2");
  CHECK(split_csv_line(csv_output_row(without, true))[10].empty());
  CHECK(json_line_of_csv_row(csv_output_row(with)) == with);
  CHECK(json_line_of_csv_row(csv_output_row(with, true)) == with);
  CHECK_FALSE(json_line_of_csv_row(kCsvOutputHeader));
  CHECK_FALSE(json_line_of_csv_row(kCsvOutputHeaderLimits));
  CHECK(split_csv_line(kCsvOutputHeaderLimits).size() == 17);
  // A resumed CSV output written without the column gets it (rewritten) once a record has limits.
  const std::string dir = temp_dir();
  const std::string in = dir + "/in.jsonl", out = dir + "/out.csv";
  {
    std::ofstream f(in);
    f << "{\"id\":\"free\"," << kZein << ",\"L1\":\"14.98\"}\n";
  }
  Options opt;
  opt.input = in;
  opt.output = out;
  opt.threads = 1;
  run(opt);
  CHECK(read_lines(out).at(0) == kCsvOutputHeader);
  {
    std::ofstream f(in, std::ios::app);
    f << "{\"id\":\"bounded\"," << kZein << ",\"L1\":\"14.98\",\"limits\":\"L2=0..2\"}\n";
  }
  opt.resume = true;
  const Stats s = run(opt);
  CHECK(s.already_done == 1);
  CHECK(s.computed == 1);
  const auto rows = read_lines(out);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0] == kCsvOutputHeaderLimits);
  for (size_t i = 1; i < rows.size(); ++i) CHECK(split_csv_line(rows[i]).size() == 17);
  std::remove(in.c_str());
  std::remove(out.c_str());
  rmdir(dir.c_str());
}
