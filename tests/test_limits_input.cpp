// apps/edges/io/limits_input and kinematics/joint_limits: the two spellings of joint limits,
// the JSON form, and every kind of bad limits refused naming the field.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/limits_input.hpp"

using namespace cuspidal;

namespace {
// The field an InputError names, "" when nothing is thrown.
std::string refused_field(const std::string& text) {
  try {
    parse_limits(text, "limits");
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}
}  // namespace

TEST_CASE("limits: one range for the three legs, exact from the text", "[limits]") {
  const JointLimits l = parse_limits("5.5..30");
  for (int i = 0; i < 3; ++i) {
    REQUIRE(l.leg[i]);
    CHECK(l.leg[i]->lo == mpq_class(11, 2));
    CHECK(*l.leg[i]->hi == 30);
  }
  CHECK(l.contains(1, mpq_class(11, 2)));  // closed at both ends
  CHECK(l.contains(2, 30));
  CHECK_FALSE(l.contains(0, mpq_class(549, 100)));
  CHECK_FALSE(l.contains(0, mpq_class(3001, 100)));
}

TEST_CASE("limits: per leg, a leg left out is free, inf as an upper bound", "[limits]") {
  const JointLimits l = parse_limits("L2=1/3..inf,L1=0..12.25");
  REQUIRE(l.leg[0]);
  REQUIRE(l.leg[1]);
  CHECK_FALSE(l.leg[2]);
  CHECK(l.leg[1]->lo == mpq_class(1, 3));
  CHECK_FALSE(l.leg[1]->hi);
  CHECK(l.contains(1, mpq_class(10, 1) * 1000000));
  CHECK(l.contains(2, 1000000));  // free
  CHECK_FALSE(l.restricts(2));
  CHECK(l.restricts(0));  // [0, 12.25]: bounded above
  CHECK(l.describe() == "L1 in [0, 12.25], L2 in [1/3, inf)");
}

TEST_CASE("limits: bad limits name the field", "[limits]") {
  CHECK(refused_field("30..5") == "limits");
  CHECK(refused_field("-1..5") == "limits");
  CHECK(refused_field("1..x") == "limits");
  CHECK(refused_field("inf..5") == "limits");
  CHECK(refused_field("5") == "limits");
  CHECK(refused_field("") == "limits");
  CHECK(refused_field("L2=1..2,L2=3..4") == "limits L2");
  CHECK(refused_field("L4=1..2") == "limits");
  CHECK(refused_field("L3=4..3") == "limits L3");
  CHECK(refused_field("L1=1..2,") == "limits");
  CHECK(refused_field("0..0") == "limits");
  CHECK(refused_field("2..2").empty());  // a leg held at one length is a range
}

TEST_CASE("limits: the JSON form, per leg or one range", "[limits]") {
  const JointLimits l = limits_from_json(json::parse(R"({"L1": ["5", "30"], "L3": [0, "inf"]})"));
  REQUIRE(l.leg[0]);
  CHECK(l.leg[0]->lo == 5);
  CHECK_FALSE(l.leg[1]);
  REQUIRE(l.leg[2]);
  CHECK_FALSE(l.leg[2]->hi);
  const JointLimits all = limits_from_json(json::parse(R"(["1.5", "2.5"])"));
  CHECK(all.leg[1]->hi == mpq_class(5, 2));
  for (const char* bad : {R"({"L1": ["5"]})", R"({"L1": ["30", "5"]})", R"({"L9": ["1", "2"]})", R"({"L1": [true, 2]})",
                          R"("5..30")"})
    CHECK_THROWS_AS(limits_from_json(json::parse(bad)), InputError);
  json::Writer w(false);
  write_limits(w, l);
  CHECK(w.str() == R"({"L1":["5","30"],"L3":["0","inf"]})");
}

TEST_CASE("limits: a geometry file's limits key, overridden by the flag", "[limits]") {
  const std::string path = "limits_input_test_geometry.json";
  {
    std::ofstream f(path);
    f << R"({"a2": "15.91", "a3x": "0", "a3y": "10", "d1": "17.04", "d2": "20.84", "d3": "16.54",)"
         R"( "limits": {"L2": ["2", "40"]}})";
  }
  const JointLimits from_file = resolve_limits("", path);
  CHECK_FALSE(from_file.leg[0]);
  REQUIRE(from_file.leg[1]);
  CHECK(*from_file.leg[1]->hi == 40);
  const JointLimits flag = resolve_limits("1..2", path);
  CHECK(*flag.leg[1]->hi == 2);
  CHECK_FALSE(resolve_limits("", "zein2006").any());
  std::remove(path.c_str());
}
