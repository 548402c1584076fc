// Exact polynomials out, for the user's own computer algebra (issue 29, docs/export.md): a
// document of named polynomials over Z[w], w = sqrt(d) (d the field's radicand, w = 1 over Q),
// each in one or two named variables, written as JSON (exact coefficients as strings), sympy
// (.py), Maple (.mpl) or Mathematica (.m), the format chosen by the file's extension.
#pragma once
#include <gmpxx.h>

#include <string>
#include <utility>
#include <vector>

#include "algebra/bivariate.hpp"

namespace cuspidal {

struct ExportedPolynomial {
  std::string name;     // an identifier: letters, digits and '_' ("Q", "eq6", "removed_1")
  std::string meaning;  // what it is, in words
  std::vector<std::string> variables;  // one or two: coefficient (i, j) multiplies v1^i v2^j
  IntPoly2 a, b;        // a + w b; a univariate polynomial has deg2 0
};

struct ExportDocument {
  std::string command;  // the command line that produced it, for the header
  mpz_class d = 1;      // w^2 = d (1: every polynomial is over Q)
  std::vector<std::pair<std::string, std::string>> context;  // (key, exact value): geometry, L1, scale
  std::vector<ExportedPolynomial> polynomials;
};

enum class ExportFormat { Json, Sympy, Maple, Mathematica };

// From the path's extension (.json, .py, .mpl, .m); InputError(field) for any other.
ExportFormat export_format(const std::string& path, const std::string& field);
std::string export_text(const ExportDocument& doc, ExportFormat format);
// The JSON form read back (the round trip of the tests; a user's tool may do the same).
ExportDocument parse_export_json(const std::string& text);

}  // namespace cuspidal
