// The proof that the reconstructed Q(t1, L1) is the cusp polynomial of the family
// (docs/sweep.md, "What is proved"). Q is reconstructed modulo primes (elimination/l1_family);
// this turns it into a proved object.
//
// R(t1, L1) = Res_t(curve, condition) of the family's equations has degree in L1 at most B
// (Sylvester's bound). At B + 1 integer slices L1 = c where neither equation drops degree in t,
// R(t1, c) is an exact resultant; Lambda_c = R(t1, c) / Q(t1, c) must be exact, and Lambda,
// interpolated in L1 from the first B - deg_L1 Q + 1 of them, must give the others: then
// R - Q Lambda, of degree <= B in L1, vanishes at B + 1 slices, so R = Q Lambda identically.
// Lambda must lie on the loci: every irreducible factor over Q of its norm N(Lambda), with t1 in
// it, is a factor of the norm of a locus (FLINT's bivariate factoring of the loci, exact
// divisions), and one of this platform's locus factors, not only of the mirror platform's (a
// factor f dividing Lambda divides the product L of the loci; one that does not, f = g conj(g),
// divides L conj(Lambda)). Then at every L1 where Q keeps its degree, R does not vanish and Q
// shares no root with a locus (the critical values), the roots of R are those of Q and of the
// loci, nothing else. The leading coefficient of Lambda in t1 is the proved content: where
// Lambda (so R) drops degree or vanishes.
#pragma once
#include "algebra/zw_poly.hpp"
#include "elimination/l1_family.hpp"

namespace cuspidal {

// Q: first variable L1, second t1, as CuspFamily::Q (before any square-free reduction).
// threads: slices in parallel (the answer does not depend on it).
CuspPolynomialProof prove_cusp_polynomial(const L1FamilyEquations& eq, const ZwPoly2& Q, int threads = 1,
                                          const StepProgress& progress = {});

}  // namespace cuspidal
