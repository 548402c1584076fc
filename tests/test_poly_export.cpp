// apps/edges/io/poly_export: the JSON form reads back to the same exact polynomials (seeded
// random ones, coefficients beyond 64 bits, w-parts), every format names every polynomial, and
// an unknown extension is refused naming the field. (tests/cli/export_contract.sh has sympy read
// the .py form of the engine's own polynomials.)
#include <catch2/catch.hpp>

#include <random>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/poly_export.hpp"

using namespace cuspidal;

namespace {

IntPoly2 random_poly(std::mt19937_64& rng, int d1, int d2) {
  IntPoly2 p(d1, d2);
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j) {
      if (rng() % 3 == 0) continue;  // some zero terms
      mpz_class c(static_cast<unsigned long>(rng()));
      c = c * c * c - mpz_class(static_cast<unsigned long>(rng()));  // beyond 64 bits, either sign
      if (rng() % 2) c = -c;
      p.at(i, j) = c;
    }
  p.trim();
  return p;
}

}  // namespace

TEST_CASE("export: the JSON form reads back exactly", "[export]") {
  std::mt19937_64 rng(20261222);
  for (int round = 0; round < 20; ++round) {
    ExportDocument doc;
    doc.command = "cusps --geometry zein2006 --L1 14.98 --export x.json";
    doc.d = round % 2 ? mpz_class(7) : mpz_class(1);
    doc.context = {{"L1", "14.98"}, {"scale", "100"}};
    for (int k = 0; k < 3; ++k) {
      ExportedPolynomial p;
      p.name = "p_" + std::to_string(k);
      p.meaning = "a \"quoted\" meaning " + std::to_string(k);
      const bool bivariate = k != 1;
      p.variables = bivariate ? std::vector<std::string>{"t1", "t"} : std::vector<std::string>{"t1"};
      p.a = random_poly(rng, int(rng() % 6), bivariate ? int(rng() % 4) : 0);
      p.b = doc.d == 1 ? IntPoly2() : random_poly(rng, int(rng() % 6), bivariate ? int(rng() % 4) : 0);
      doc.polynomials.push_back(p);
    }
    const ExportDocument back = parse_export_json(export_text(doc, ExportFormat::Json));
    CHECK(back.command == doc.command);
    CHECK(back.d == doc.d);
    CHECK(back.context == doc.context);
    REQUIRE(back.polynomials.size() == doc.polynomials.size());
    for (size_t k = 0; k < doc.polynomials.size(); ++k) {
      CHECK(back.polynomials[k].name == doc.polynomials[k].name);
      CHECK(back.polynomials[k].meaning == doc.polynomials[k].meaning);
      CHECK(back.polynomials[k].variables == doc.polynomials[k].variables);
      // Equal as polynomials: the difference is zero whatever the stored ranges.
      CHECK((back.polynomials[k].a - doc.polynomials[k].a).is_zero());
      CHECK((back.polynomials[k].b - doc.polynomials[k].b).is_zero());
    }
  }
}

TEST_CASE("export: every format carries every polynomial, the extension chooses it", "[export]") {
  ExportDocument doc;
  doc.command = "test";
  doc.d = 2;
  ExportedPolynomial p;
  p.name = "removed_1";
  p.meaning = "a factor";
  p.variables = {"t1"};
  p.a = IntPoly2(2, 0);
  p.a.at(0, 0) = -3;
  p.a.at(2, 0) = 1;
  p.b = IntPoly2(1, 0);
  p.b.at(1, 0) = 5;
  doc.polynomials.push_back(p);
  CHECK(export_text(doc, ExportFormat::Sympy).find("parts['removed_1'] = (Integer(0) + (-3) + 1*t1**2,") !=
        std::string::npos);
  CHECK(export_text(doc, ExportFormat::Maple).find("removed_1_b := 5*t1:") != std::string::npos);
  CHECK(export_text(doc, ExportFormat::Mathematica).find("removed1 = removed1a + w*removed1b;") != std::string::npos);
  CHECK(export_text(doc, ExportFormat::Mathematica).find("w = Sqrt[d];") != std::string::npos);
  CHECK(export_format("a/b.json", "--export") == ExportFormat::Json);
  CHECK(export_format("q.py", "--export") == ExportFormat::Sympy);
  CHECK(export_format("q.mpl", "--export") == ExportFormat::Maple);
  CHECK(export_format("q.m", "--export") == ExportFormat::Mathematica);
  try {
    export_format("q.txt", "--export");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "--export");
  }
}
