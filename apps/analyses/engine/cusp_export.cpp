#include "apps/analyses/engine/cusp_export.hpp"

#include <stdexcept>

namespace cuspidal {

IntPoly2 as_int_poly2(const ZPoly& p) {
  if (p.is_zero()) return IntPoly2();
  IntPoly2 out(int(p.degree()), 0);
  for (long i = 0; i <= p.degree(); ++i) out.at(int(i), 0) = p.coeff(i);
  return out;
}

ExportedPolynomial exported(const std::string& name, const std::string& meaning, const ZwPoly& p, const char* var) {
  ExportedPolynomial e;
  e.name = name;
  e.meaning = meaning;
  e.variables = {var};
  e.a = as_int_poly2(p.a);
  e.b = as_int_poly2(p.b);
  return e;
}

ExportedPolynomial exported(const std::string& name, const std::string& meaning, const ZwPoly2& p, const char* v1,
                            const char* v2) {
  ExportedPolynomial e;
  e.name = name;
  e.meaning = meaning;
  e.variables = {v1, v2};
  e.a = p.a;
  e.b = p.b;
  return e;
}

ExportDocument cusp_export_document(const CuspReport& r, const std::string& command) {
  const SlicePolynomials& p = r.polynomials;
  if (!p.kept) throw std::logic_error("cusp export: the report was computed without keep_polynomials");
  ExportDocument doc;
  doc.command = command;
  doc.d = r.field.D();
  static const char* keys[] = {"a2", "a3x", "a3y", "d1", "d2", "d3"};
  for (size_t i = 0; i < r.geometry_text.size() && i < 6; ++i) doc.context.push_back({keys[i], r.geometry_text[i]});
  doc.context.push_back({"L1", r.L1_text});
  doc.context.push_back({"scale", p.lambda.get_str() + " (every length is multiplied by it: the polynomials have integer coefficients)"});
  doc.context.push_back({"t1", "tan(theta1/2)"});
  doc.context.push_back({"t", "tan(alpha/2)"});
  doc.context.push_back({"route", route_name(r.route)});
  const bool paper = r.route == Route::Paper;
  if (!p.Q.is_zero())
    doc.polynomials.push_back(exported("Q", "the cusp polynomial: its real roots are the t1 of the cusps (R without the "
                                            "removed factors)", p.Q, "t1"));
  doc.polynomials.push_back(exported(paper ? "eq6" : "curve",
                                     paper ? "Eq. 6 times L1 L2 L3, the singular curve (its special lines alpha = const "
                                             "divided out)"
                                           : "det dF of the pose map, the singular curve",
                                     p.curve, "t1", "t"));
  doc.polynomials.push_back(exported(paper ? "eq11" : "condition",
                                     paper ? "Eq. 11, the triple-coalescence condition" : "grad g . k, the cusp condition",
                                     p.condition, "t1", "t"));
  doc.polynomials.push_back(exported("R", "Res_t(curve, condition) = Q times the removed factors' powers", p.R, "t1"));
  for (size_t i = 0; i < p.removed.size(); ++i) {
    ZwPoly f;
    f.a = p.removed[i].f;
    doc.polynomials.push_back(exported("removed_" + std::to_string(i + 1),
                                       "removed factor (over Q; multiplicity " + std::to_string(p.removed[i].multiplicity) +
                                           " in R over K): " + p.removed[i].reason,
                                       f, "t1"));
  }
  return doc;
}

}  // namespace cuspidal
