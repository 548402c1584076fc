// The exact polynomials of a classification over L1 as an export document (`design --export FILE`,
// issue 29, docs/export.md): Q(t1, L1) over K, the loci of the route in (L1, t1), and every
// critical polynomial in L1 with its kind (the positive real roots of their norms that are this
// platform's are the critical values; where a proved factor of a norm was isolated instead, that
// factor too).
#pragma once
#include <string>

#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/poly_export.hpp"

namespace cuspidal {

// c must have been computed with ClassificationOptions::keep_polynomials; it holds what the run
// formed (nothing when Q(t1, L1) could not be built: the document then says why).
ExportDocument design_export_document(const Classification& c, const Geometry& g, const std::string& command);

// A kind ("locus:theta2-pi", "limit:L2=10") as an identifier of the export ("locus_theta2_pi").
std::string export_name(const std::string& kind);

}  // namespace cuspidal
