// A slice's exact polynomials as an export document (`cusps --export FILE`, issue 29): Q(t1)
// over K, the route's curve and condition (Eq. 6 and Eq. 11 on the paper's route) in half-angle
// form, Res_t of them, and the removed factors with their reasons. docs/export.md.
#pragma once
#include <string>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/poly_export.hpp"

namespace cuspidal {

// r must have been computed with CuspOptions::keep_polynomials.
ExportDocument cusp_export_document(const CuspReport& r, const std::string& command);

// Polynomials of the project's types as export entries (the design's export uses them too).
IntPoly2 as_int_poly2(const ZPoly& p);
ExportedPolynomial exported(const std::string& name, const std::string& meaning, const ZwPoly& p, const char* var);
ExportedPolynomial exported(const std::string& name, const std::string& meaning, const ZwPoly2& p, const char* v1,
                            const char* v2);

}  // namespace cuspidal
