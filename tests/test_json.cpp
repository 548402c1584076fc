// apps/edges/io/json: the strict parser on nlohmann's SAX interface and the writer.
#include <catch2/catch.hpp>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/json.hpp"

using namespace cuspidal;

TEST_CASE("JSON numbers keep their source text", "[json]") {
  const json::Value v = json::parse(R"({"a": 15.91, "b": 1000000000000000000000000000000, "c": -7, "d": 1.50e3})");
  CHECK(v.find("a")->text == "15.91");
  CHECK(v.find("b")->text == "1000000000000000000000000000000");  // 31 digits, beyond 64 bits
  CHECK(v.find("c")->text == "-7");
  CHECK(v.find("d")->text == "1.50e3");
  CHECK(parse_exact_number(v.find("a")->text, "a") == mpq_class(1591, 100));
}

TEST_CASE("JSON grammar is strict", "[json]") {
  for (const char* bad : {R"({"a": 1.2.3})", R"({"a": --5})", R"({"a": 01})", R"({"a": .5})", R"({"a": 1e})",
                          R"({"a": +1})", R"({"a": 1,})", R"([1] 2)", R"({"a": "\ud800"})", "{\"a\": \"\x01\"}", ""})
    CHECK_THROWS_AS(json::parse(bad), json::ParseError);
  try {
    json::parse(R"({"a2": 1.2.3, "a3x": 0})");
    FAIL("no error");
  } catch (const json::ParseError& e) {
    CHECK(std::string(e.what()).find("a2") != std::string::npos);
  }
}

TEST_CASE("JSON surrogate pairs decode to UTF-8", "[json]") {
  CHECK(json::parse(R"("\ud83d\ude00")").text == "\xF0\x9F\x98\x80");
  CHECK(json::parse(R"("\u00e9")").text == "\xC3\xA9");
}

TEST_CASE("JSON duplicate keys are rejected naming the key", "[json]") {
  try {
    json::parse(R"({"x": {"L1": 1, "L1": 2}})");
    FAIL("no error");
  } catch (const json::ParseError& e) {
    CHECK(std::string(e.what()).find("duplicate key \"L1\"") != std::string::npos);
  }
  CHECK_NOTHROW(json::parse(R"([{"L1": 1}, {"L1": 2}])"));
}

TEST_CASE("JSON writer: layout, order and verbatim numbers", "[json]") {
  json::Writer w(false);
  w.begin_object().key("z").value(1).key("a").begin_array().value("q\"\n").value(true).end_array();
  w.key("id").raw("1.50").key("t").number(2.5, 3).key("e").begin_object().end_object().end_object();
  CHECK(w.str() == R"({"z":1,"a":["q\"\n",true],"id":1.50,"t":2.500,"e":{}})");
  json::Writer p;
  p.begin_object().key("k").begin_array().value(1).raw("null").end_array().end_object();
  CHECK(p.str() == "{\n  \"k\": [\n    1,\n    null\n  ]\n}");
  CHECK_THROWS(json::Writer().raw("1.2.3"));
}
