#include "elimination/l1_family.hpp"

#include <flint/fmpq.h>
#include <flint/fmpz_poly.h>
#include <flint/nmod_poly.h>
#include <flint/ulong_extras.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <tuple>

#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "algebra/stopwatch.hpp"
#include "elimination/common_component.hpp"
#include "elimination/cusp_polynomial_proof.hpp"
#include "elimination/cusp_routes.hpp"
#include "elimination/exact_fiber.hpp"
#include "elimination/modular.hpp"
#include "elimination/resultant.hpp"
#include "elimination/special_lines.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/scaled_slice.hpp"
#include "kinematics/slice_equations.hpp"

namespace cuspidal {

ZwPoly2 L1Polynomial::at(long c) const {
  ZwPoly2 out{IntPoly2::constant(0), IntPoly2::constant(0)};
  mpz_class ck = 1;
  for (const auto& part : by_power) {
    out = add(out, scale(part, ck));
    ck *= c;
  }
  out.trim();
  return out;
}

int L1Polynomial::t_degree() const {
  int d = 0;
  for (const auto& p : by_power) d = std::max(d, p.deg2());
  return d;
}
namespace {

// ---- exact interpolation in u at integer nodes -------------------------------------------

// Newton's divided differences at the integer nodes, expanded to monomials. The values of an
// integer polynomial at the integers give back its integer coefficients; anything else is a bug.
std::vector<mpz_class> interpolate_at_integers(const std::vector<long>& nodes, const std::vector<mpz_class>& values) {
  const size_t M = values.size();
  std::vector<mpq_class> d(values.begin(), values.end());
  for (size_t k = 1; k < M; ++k)
    for (size_t i = M - 1; i >= k; --i) d[i] = (d[i] - d[i - 1]) / mpq_class(nodes[i] - nodes[i - k]);
  // p(x) = d0 + d1 (x - x0) + d2 (x - x0)(x - x1) + ...: Horner from the top.
  std::vector<mpq_class> c(M, 0);
  for (size_t i = M; i-- > 0;) {
    // c <- c * (x - x_i) + d[i]
    for (size_t k = M - 1; k > 0; --k) c[k] = c[k - 1] - c[k] * nodes[i];
    c[0] = -c[0] * nodes[i] + d[i];
  }
  std::vector<mpz_class> out(M);
  for (size_t k = 0; k < M; ++k) {
    c[k].canonicalize();
    if (c[k].get_den() != 1) throw std::logic_error("slice family: a non-integral coefficient in the variable");
    out[k] = c[k].get_num();
  }
  while (!out.empty() && out.back() == 0) out.pop_back();
  return out;
}

// Interpolates integer polynomials p(t1, t) given at the nodes. False when the degree in the
// variable is not at most M - 3 (two points check the interpolant).
bool interpolate_bivariate(const std::vector<long>& nodes, const std::vector<IntPoly2>& at,
                           std::vector<IntPoly2>* by_power, int* degree) {
  int d1 = -1, d2 = -1;
  for (const auto& p : at) d1 = std::max(d1, p.deg1()), d2 = std::max(d2, p.deg2());
  const int M = int(at.size());
  std::vector<std::vector<mpz_class>> coeffs;  // [(i, j)] -> coefficients in u
  int deg = -1;
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j) {
      std::vector<mpz_class> v(M);
      for (int c = 0; c < M; ++c) v[c] = at[c].get(i, j);
      coeffs.push_back(interpolate_at_integers(nodes, v));
      deg = std::max(deg, int(coeffs.back().size()) - 1);
    }
  if (deg > M - 3) return false;
  *degree = std::max(*degree, deg);
  by_power->assign(std::max(deg, 0) + 1, IntPoly2(std::max(d1, 0), std::max(d2, 0)));
  size_t idx = 0;
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j, ++idx)
      for (size_t k = 0; k < coeffs[idx].size(); ++k) (*by_power)[k].at(i, j) = coeffs[idx][k];
  return true;
}

bool interpolate_family(const std::vector<long>& nodes, const std::vector<ZwPoly2>& at, L1Polynomial* out) {
  std::vector<IntPoly2> a, b;
  for (const auto& p : at) a.push_back(p.a), b.push_back(p.b);
  std::vector<IntPoly2> pa, pb;
  int deg = -1;
  if (!interpolate_bivariate(nodes, a, &pa, &deg) || !interpolate_bivariate(nodes, b, &pb, &deg)) return false;
  out->by_power.clear();
  for (int k = 0; k <= std::max(deg, 0); ++k) {
    ZwPoly2 z;
    z.a = k < int(pa.size()) ? pa[k] : IntPoly2(pa[0].deg1(), pa[0].deg2());
    z.b = k < int(pb.size()) ? pb[k] : IntPoly2(pb[0].deg1(), pb[0].deg2());
    out->by_power.push_back(std::move(z));
  }
  return true;
}

// Univariate polynomials in t1 given at L1 = 1..M -> one polynomial in (L1, t1).
bool interpolate_locus(const std::vector<long>& nodes, const std::vector<ZwPoly>& at, ZwPoly2* out) {
  std::vector<IntPoly2> a, b;
  for (const auto& p : at) {
    IntPoly2 pa(0, std::max<long>(p.a.degree(), 0)), pb(0, std::max<long>(p.b.degree(), 0));
    for (long j = 0; j <= p.a.degree(); ++j) pa.at(0, int(j)) = p.a.coeff(j);
    for (long j = 0; j <= p.b.degree(); ++j) pb.at(0, int(j)) = p.b.coeff(j);
    a.push_back(pa), b.push_back(pb);
  }
  std::vector<IntPoly2> pa, pb;
  int deg = -1;
  if (!interpolate_bivariate(nodes, a, &pa, &deg) || !interpolate_bivariate(nodes, b, &pb, &deg)) return false;
  // by_power[k](0, j) -> coefficient (k, j) of (L1, t1).
  const int dj = std::max(pa[0].deg2(), pb[0].deg2());
  ZwPoly2 z{IntPoly2(std::max(deg, 0), dj), IntPoly2(std::max(deg, 0), dj)};
  for (size_t k = 0; k < pa.size(); ++k)
    for (int j = 0; j <= pa[k].deg2(); ++j) z.a.at(int(k), j) = pa[k].at(0, j);
  for (size_t k = 0; k < pb.size(); ++k)
    for (int j = 0; j <= pb[k].deg2(); ++j) z.b.at(int(k), j) = pb[k].at(0, j);
  z.trim();
  *out = std::move(z);
  return true;
}

struct SliceRoute {
  ZwPoly2 curve, condition;
  int raw_curve_t_degree = 0;  // Eq. 6 before its special lines are divided out
  ZwPoly line_factor;          // what was divided out (zero: nothing)
  struct Pair { std::string name, reason; ZwPoly2 f1, f2; };
  std::vector<Pair> pairs;
};

SliceRoute slice_route(const ScaledSlice& s, Route route, Content content) {
  SliceRoute r;
  if (route == Route::Paper) {
    const ConstraintSystem sys = derive_constraints(s);
    const PaperEquations e = paper_equations(s, sys, content);
    r.curve = e.eq6;
    r.condition = e.eq11;
    r.raw_curve_t_degree = r.curve.deg2();
    // The engine divides the special lines (a base similar to the platform) out of Eq. 6; so here.
    if (has_t_content(r.curve, s.field)) {
      r.line_factor = t1_free_factor(r.curve, s.field);
      ZwPoly2 rest;
      if (!divide_out_t_content(r.curve, s.field, &rest))
        throw FamilyUndecided("l1 family: the equations are not decided: the special lines (a factor of Eq. 6 free of "
                              "t1) could not be divided out of Eq. 6 over " + s.field.describe());
      r.curve = rest;
    }
    // The loci of elimination::paper_route, by the same pairs of k_i.
    for (const auto& p : elimination::paper_locus_pairs()) r.pairs.push_back({p.name, p.reason, e.k[p.a], e.k[p.b]});
  } else {
    const WhitneyEquations w = whitney_equations(s, content);
    r.curve = w.g;
    r.condition = w.h2;
    r.pairs.push_back({elimination::kWhitneyLocusName, elimination::kWhitneyLocusReason, w.dL2_dtheta1, w.dL2_dalpha});
    r.pairs.push_back({elimination::kWhitneyL3LocusName, elimination::kWhitneyL3LocusReason, w.dL3_dtheta1, w.dL3_dalpha});
  }
  return r;
}

// ---- degree bounds in L1 from the construction ------------------------------------------

// d/dX1 + d/dX2 + d/dX3 (parity 0) or the same in the Y_i (parity 1).
LegPolynomial along_all_legs(const LegPolynomial& p, int parity) {
  LegPolynomial out;
  for (const auto& [e, c] : p.terms())
    for (int v = parity; v < LegPolynomial::kVars; v += 2) {
      if (e[v] == 0) continue;
      LegPolynomial term = LegPolynomial::constant(c * int(e[v]));
      for (int u = 0; u < LegPolynomial::kVars; ++u)
        for (int k = 0; k < int(e[u]) - (u == v ? 1 : 0); ++k) term = term * LegPolynomial::variable(u);
      out = out + term;
    }
  return out;
}

// L1 enters the legs as X_i = x_i + L1 cos(theta1), Y_i = y_i + L1 sin(theta1) (x_i, y_i free of
// L1, docs/method.md), so the degree in L1 of p(X, Y) is at most the largest a + b with
// (sum_i d/dX_i)^a (sum_i d/dY_i)^b p != 0 (Taylor's formula in the direction of L1). -1 for 0.
int l1_degree_bound(const LegPolynomial& p) {
  if (p.is_zero()) return -1;
  std::vector<LegPolynomial> level{p};
  for (int d = 0;; ++d) {
    std::vector<LegPolynomial> next;
    for (const auto& f : level)
      for (int parity : {0, 1}) {
        LegPolynomial g = along_all_legs(f, parity);
        if (g.is_zero()) continue;
        bool seen = false;
        for (const auto& h : next) seen = seen || h == g;
        if (!seen) next.push_back(std::move(g));
      }
    if (next.empty()) return d;
    level = std::move(next);
  }
}

struct DegreeBounds {
  int curve = 0, condition = 0;
  std::vector<int> pair_first, pair_second;  // each locus pair's polynomials
  int line_entries = 2;  // dL2^2/dtheta1 on a line: L2^2 has degree 2 in L1, d/dtheta1 keeps it
};

DegreeBounds degree_bounds(const ScaledSlice& s, Route route) {
  DegreeBounds b;
  if (route == Route::Paper) {
    const ConstraintSystem c = derive_constraints(s);
    b.curve = l1_degree_bound(c.eq6_times_L1L2L3);
    // Eq. 11 as slice_equations assembles it: sum_m u_m (v^T H_m v), u = row 0 of adj(J),
    // v = column 0 (the special lines divided out of Eq. 6 are free of L1: no degree added).
    for (int m = 0; m < 3; ++m)
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
          if (c.hessian[m][i][j].is_zero()) continue;
          b.condition = std::max(b.condition, l1_degree_bound(c.adjugate[0][m]) + l1_degree_bound(c.adjugate[i][0]) +
                                                  l1_degree_bound(c.adjugate[j][0]) +
                                                  l1_degree_bound(c.hessian[m][i][j]));
        }
    for (const auto& p : elimination::paper_locus_pairs()) {
      b.pair_first.push_back(l1_degree_bound(c.k[p.a]));
      b.pair_second.push_back(l1_degree_bound(c.k[p.b]));
    }
  } else {
    // Whitney's equations from L2^2, L3^2 (degree 2 in L1) by derivatives in theta1 and alpha
    // (degree kept) and products: g = det of the first derivatives, h2 = g's derivatives times
    // L2^2's; the loci's pairs are first derivatives.
    b.curve = 4;
    b.condition = 6;
    b.pair_first = {2, 2};
    b.pair_second = {2, 2};
  }
  return b;
}

}  // namespace

SliceFamily l1_slice_family(const Geometry& g) {
  SliceFamily f;
  f.variable = "L1";
  f.integer_slice = [g](long c) { return ScaledSlice::make(g, mpq_class(c)); };
  f.rational_slice = [g](const mpq_class& c) { return ScaledSlice::make(g, c); };
  f.bounds = SliceFamily::Bounds::AlongL1;
  f.skip_special_nodes = false;
  return f;
}

L1FamilyEquations l1_family_equations(const Geometry& g, Route route) { return family_equations(l1_slice_family(g), route); }

namespace {

// The degrees in u of every equation of the family when every length is of degree <= 1 in u:
// each is a homogeneous polynomial in the lengths (a2, a3x, a3y, d1, p, q, L1; the leg
// coordinates X_i, Y_i are linear in them), of degree
//  - paper: L1 L2 L3 Eq. 6 = a2 Y2 (Y3 X1 - X3 Y1) + (a3x Y3 - a3y X3)(Y1 X2 - X1 Y2): 4;
//    Eq. 11 = sum u_m v_i v_j H_m,ij with u, v entries of adj(J) (2 x 2 minors of J, whose entries
//    are derivatives in theta of the quadratic constraints: degree 2): 4 + 4 + 4 + 2 = 14;
//    the k_i: 2;
//  - Whitney: L2^2, L3^2 of degree 2, g = det dF: 4, h2 = grad g . (dL2^2): 6, the pairs: 2.
DegreeBounds homogeneous_bounds(Route route) {
  DegreeBounds b;
  if (route == Route::Paper) {
    b.curve = 4;
    b.condition = 14;
    b.pair_first.assign(elimination::paper_locus_pairs().size(), 2);
    b.pair_second.assign(elimination::paper_locus_pairs().size(), 2);
  } else {
    b.curve = 4;
    b.condition = 6;
    b.pair_first = {2, 2};
    b.pair_second = {2, 2};
  }
  b.line_entries = 0;  // no special lines in a parameter family (its special nodes are skipped)
  return b;
}

// The t-degrees that make two slices the same construction (the loci's resultants in t are the
// family's only where they agree).
std::vector<int> shape_key(const SliceRoute& r) {
  std::vector<int> k{r.raw_curve_t_degree};
  for (const auto& p : r.pairs) k.push_back(p.f1.deg2()), k.push_back(p.f2.deg2());
  return k;
}

int bound_from(const DegreeBounds& bounds, const SliceRoute& shape) {
  int max_bound = std::max({bounds.curve, bounds.condition, bounds.line_entries});
  for (size_t j = 0; j < shape.pairs.size(); ++j) {
    // Sylvester: deg_u Res_t(f1, f2) <= deg_t f2 deg_u f1 + deg_t f1 deg_u f2.
    const int bound = shape.pairs[j].f2.deg2() * bounds.pair_first[j] + shape.pairs[j].f1.deg2() * bounds.pair_second[j];
    max_bound = std::max(max_bound, bound);
  }
  return max_bound;
}

}  // namespace

L1FamilyEquations family_equations(const SliceFamily& family, Route route) {
  // The bounds, and the shape every slice must share, from the slice u = 1.
  const ScaledSlice first = family.integer_slice(1);
  const DegreeBounds bounds =
      family.bounds == SliceFamily::Bounds::AlongL1 ? degree_bounds(first, route) : homogeneous_bounds(route);
  SliceRoute shape = slice_route(first, route, Content::Keep);
  int max_bound = bound_from(bounds, shape);
  const int M0 = std::max(12, max_bound + 3);
  for (int M = M0; M <= 4 * M0; M *= 2) {
    L1FamilyEquations fam;
    fam.route = route;
    std::string inconsistent;  // the first slice that is not the same construction as u = 1
    std::vector<long> nodes;
    std::vector<ZwPoly2> curve, condition;
    std::vector<std::vector<ZwPoly>> loci;
    std::vector<SliceRoute::Pair> names;
    std::vector<LineEquation> lines;
    std::vector<std::vector<ZwPoly>> line_a, line_c;
    mpz_class lambda = first.lambda;
    std::vector<int> key;
    long skipped = 0;
    for (long c = 1; long(nodes.size()) < M; ++c) {
      if (skipped > 4L * M)
        throw FamilyUndecided("slice family in " + family.variable + ": " + std::to_string(skipped) +
                              " integer slices are special (special lines divided out of Eq. 6, e.g. a base similar "
                              "to the platform at every member, or a degree in t dropped): no family is built from them");
      const ScaledSlice s = family.integer_slice(c);
      if (c == 1) {
        fam.field = s.field;
        if (route == Route::Paper && !family.skip_special_nodes) {
          std::vector<std::string> unhandled;
          lines = find_special_lines(s, &unhandled);
          if (!unhandled.empty()) throw FamilyUndecided("l1 family: " + unhandled.front());  // says what is not decided
          line_a.resize(lines.size());
          line_c.resize(lines.size());
        }
      }
      if (s.field != fam.field) throw std::logic_error("slice family: the field changes with " + family.variable);
      SliceRoute r = slice_route(s, route, Content::Keep);
      if (family.skip_special_nodes) {
        // A special member (special lines divided out of Eq. 6, a degree in t dropped) is not the
        // family's construction there: left out. A larger shape than the reference's means the
        // reference was the special one: start again from this node.
        if (s.lambda != lambda) throw std::logic_error("slice family: the scale changes with " + family.variable);
        const std::vector<int> k = shape_key(r);
        if (!r.line_factor.a.is_zero() || !r.line_factor.b.is_zero()) {
          ++skipped;
          continue;
        }
        bool dominates = !key.empty() && k != key;  // every degree at least the reference's, one larger
        for (size_t i = 0; i < k.size() && dominates; ++i) dominates = i < key.size() && k[i] >= key[i];
        if (key.empty() || dominates) {
          if (!key.empty()) {
            skipped += long(nodes.size());
            nodes.clear(), curve.clear(), condition.clear(), loci.clear();
          }
          key = k;
          shape = r;
          names = r.pairs;
          max_bound = bound_from(bounds, shape);
          if (max_bound + 3 > M) break;  // more nodes needed: the next, larger M
        } else if (k != key) {
          ++skipped;
          continue;
        }
      } else {
        for (size_t l = 0; l < lines.size(); ++l) {
          ZwPoly a, cc;
          kernel_entries_on_line(s, lines[l], true, &a, &cc);
          line_a[l].push_back(a);
          line_c[l].push_back(cc);
        }
        if (inconsistent.empty()) {
          bool same = s.lambda == first.lambda && r.raw_curve_t_degree == shape.raw_curve_t_degree &&
                      r.line_factor.a == shape.line_factor.a && r.line_factor.b == shape.line_factor.b;
          for (size_t j = 0; j < r.pairs.size() && same; ++j)
            same = r.pairs[j].f1.deg2() == shape.pairs[j].f1.deg2() && r.pairs[j].f2.deg2() == shape.pairs[j].f2.deg2();
          if (!same) inconsistent = "the slice L1 = " + std::to_string(c) + " is not built like L1 = 1 (scale, special " +
                                    "lines or a degree in t differ)";
        }
        if (c == 1) names = r.pairs;
      }
      nodes.push_back(c);
      curve.push_back(r.curve);
      condition.push_back(r.condition);
      loci.resize(r.pairs.size());
      for (size_t j = 0; j < r.pairs.size(); ++j) {
        ZwPoly2 f1 = r.pairs[j].f1, f2 = r.pairs[j].f2;
        loci[j].push_back(resultant_in_t(f1, f2, s.field));
      }
    }
    if (long(nodes.size()) < M) continue;
    if (!interpolate_family(nodes, curve, &fam.curve) || !interpolate_family(nodes, condition, &fam.condition)) continue;
    bool ok = true;
    L1Locus half;
    half.name = "half-angle";
    half.reason = "1 + t1^2: an artefact of the half-angle substitution, no real point";
    half.poly = ZwPoly2{IntPoly2(0, 2), IntPoly2(0, 0)};
    half.poly.a.at(0, 0) = 1;
    half.poly.a.at(0, 2) = 1;
    half.has_real_points = false;
    fam.loci.push_back(half);
    for (size_t j = 0; j < loci.size() && ok; ++j) {
      L1Locus l;
      l.name = names[j].name;
      l.reason = names[j].reason;
      ok = interpolate_locus(nodes, loci[j], &l.poly);
      fam.loci.push_back(std::move(l));
    }
    for (size_t l = 0; l < lines.size() && ok; ++l) {
      L1Line line;
      line.equation = lines[l].equation;
      ok = interpolate_locus(nodes, line_a[l], &line.a) && interpolate_locus(nodes, line_c[l], &line.c);
      fam.lines.push_back(std::move(line));
    }
    if (!ok) continue;
    fam.degree_bound = max_bound;
    fam.slices = M;
    fam.proved = inconsistent.empty() && max_bound <= M - 1;
    fam.unproved_reason = inconsistent;
    return fam;
  }
  throw FamilyUndecided((family.variable == "L1" ? std::string("l1 family") : "slice family in " + family.variable) +
                        ": the equations are not decided: their values at the integer slices are not those of polynomials in " + family.variable + " of degree <= " +
                        std::to_string(4 * M0 - 3));
}

std::vector<std::vector<NmodPoly>> image_family(const L1Polynomial& f, ulong p, ulong root, int t_degree) {
  std::vector<std::vector<NmodPoly>> out;
  for (const auto& part : f.by_power) {
    auto im = image_mod(part, p, root);
    while (int(im.size()) <= t_degree) im.emplace_back(p);
    out.push_back(std::move(im));
  }
  return out;
}

// f(t1, t, c) mod p: one polynomial in t1 per power of t.
std::vector<NmodPoly> at_L1(const std::vector<std::vector<NmodPoly>>& f, ulong c, ulong p) {
  const size_t T = f[0].size();
  std::vector<NmodPoly> out;
  for (size_t j = 0; j < T; ++j) out.emplace_back(p);
  nmod_t mod;
  nmod_init(&mod, p);
  ulong ck = 1;
  NmodPoly term(p);
  for (size_t k = 0; k < f.size(); ++k) {
    for (size_t j = 0; j < T; ++j) {
      nmod_poly_scalar_mul_nmod(term.get(), f[k][j].get(), ck);
      nmod_poly_add(out[j].get(), out[j].get(), term.get());
    }
    ck = nmod_mul(ck, c, mod);
  }
  return out;
}

namespace {

// ---- Q(t1, L1) modulo one prime -------------------------------------------------------

// The family's images modulo p for one embedding w -> root.
struct FamilyImage {
  ulong p = 0;
  std::vector<std::vector<NmodPoly>> curve, condition;  // [power of L1][power of t] -> poly in t1
  std::vector<std::vector<NmodPoly>> loci;              // [locus][power of t1] -> poly in L1
  long t1_bound = 0;                                    // deg_t1 Res_t <= t1_bound
};


int t1_degree(const L1Polynomial& f) {
  int d = 0;
  for (const auto& p : f.by_power) d = std::max(d, p.deg1());
  return d;
}

FamilyImage image_of(const L1FamilyEquations& eq, ulong p, ulong root) {
  FamilyImage im;
  im.p = p;
  const int m = eq.curve.t_degree(), n = eq.condition.t_degree();
  im.curve = image_family(eq.curve, p, root, m);
  im.condition = image_family(eq.condition, p, root, n);
  for (const auto& l : eq.loci) im.loci.push_back(image_mod(l.poly, p, root));
  im.t1_bound = long(m) * t1_degree(eq.condition) + long(n) * t1_degree(eq.curve);
  return im;
}


// A locus at L1 = c: a polynomial in t1.
void locus_at(const std::vector<NmodPoly>& l, ulong c, NmodPoly* out) {
  nmod_poly_zero(out->get());
  for (size_t j = 0; j < l.size(); ++j) {
    const ulong v = nmod_poly_evaluate_nmod(l[j].get(), c);
    if (v) nmod_poly_set_coeff_ui(out->get(), slong(j), v);
  }
}

struct PointValue {
  ulong c = 0;
  long deg_R = -1;
  std::vector<ulong> G;  // coefficients in t1 of R / (its locus part, monic)
};

// R(t1, c) with its locus part divided out; false when c is not usable (a degree drop in t,
// R = 0, a locus vanishing identically).
bool point_value(const FamilyImage& im, ulong c, PointValue* out) {
  const ulong p = im.p;
  const auto f = at_L1(im.curve, c, p), g = at_L1(im.condition, c, p);
  NmodPoly R(p);
  if (!resultant_image(f, g, im.t1_bound, &R) || nmod_poly_is_zero(R.get())) return false;
  out->c = c;
  out->deg_R = nmod_poly_degree(R.get());
  NmodPoly G(p), l(p), h(p), q(p);
  nmod_poly_set(G.get(), R.get());
  for (const auto& locus : im.loci) {
    locus_at(locus, c, &l);
    if (nmod_poly_is_zero(l.get())) return false;
    for (;;) {
      nmod_poly_gcd(h.get(), G.get(), l.get());
      if (nmod_poly_degree(h.get()) <= 0) break;
      nmod_poly_div(q.get(), G.get(), h.get());
      nmod_poly_swap(G.get(), q.get());
    }
  }
  out->G.assign(G.get()->coeffs, G.get()->coeffs + G.get()->length);
  return true;
}

// Q(t1, L1) modulo p for one embedding, normalised: content in L1 removed, the leading
// coefficient (t1^DG, highest power of L1) equal to 1. coeffs[i][k]: t1^i L1^k.
struct EmbeddedQ {
  bool ok = false;
  long deg_R = -1, deg_G = -1, deg_L1_hat = -1;
  std::vector<std::vector<ulong>> coeffs;
  std::vector<ulong> content;  // monic, in L1
};

EmbeddedQ embedded_Q(const FamilyImage& im, long points_needed) {
  EmbeddedQ out;
  const ulong p = im.p;
  std::vector<PointValue> values;
  long max_R = -1, max_G = -1;
  auto good = [&](const PointValue& v) { return v.deg_R == max_R && long(v.G.size()) - 1 == max_G; };
  long n_good = 0;
  for (ulong c = 1; n_good < points_needed; ++c) {
    if (c >= p || long(c) > 4 * points_needed + 100) return out;
    stop_point();
    PointValue v;
    if (!point_value(im, c, &v)) continue;
    if (v.deg_R > max_R || long(v.G.size()) - 1 > max_G) {
      max_R = std::max(max_R, v.deg_R);
      max_G = std::max(max_G, long(v.G.size()) - 1);
    }
    values.push_back(std::move(v));
    n_good = 0;
    for (const auto& x : values) n_good += good(x);
  }
  std::vector<const PointValue*> pts;
  for (const auto& x : values)
    if (good(x)) pts.push_back(&x);
  // The last point checks the interpolant.
  const long n = points_needed - 1;
  std::vector<ulong> xs(n), ys(n);
  for (long k = 0; k < n; ++k) xs[k] = pts[k]->c;
  nmod_t mod;
  nmod_init(&mod, p);
  std::vector<NmodPoly> hat;  // [power of t1] -> polynomial in L1
  long deg_hat = -1;
  for (long i = 0; i <= max_G; ++i) {
    for (long k = 0; k < n; ++k) ys[k] = pts[k]->G[i];
    hat.emplace_back(p);
    nmod_poly_interpolate_nmod_vec_fast(hat.back().get(), xs.data(), ys.data(), n);
    const PointValue* check = pts[n];
    if (nmod_poly_evaluate_nmod(hat.back().get(), check->c) != check->G[i]) return out;
    deg_hat = std::max(deg_hat, long(nmod_poly_degree(hat.back().get())));
  }
  NmodPoly content(p), q(p);
  for (const auto& h : hat) nmod_poly_gcd(content.get(), content.get(), h.get());
  for (auto& h : hat) {
    nmod_poly_div(q.get(), h.get(), content.get());
    nmod_poly_swap(q.get(), h.get());
  }
  const ulong lead = nmod_poly_get_coeff_ui(hat.back().get(), nmod_poly_degree(hat.back().get()));
  const ulong inv = n_invmod(lead, p);
  out.coeffs.resize(hat.size());
  for (size_t i = 0; i < hat.size(); ++i) {
    nmod_poly_scalar_mul_nmod(hat[i].get(), hat[i].get(), inv);
    out.coeffs[i].assign(hat[i].get()->coeffs, hat[i].get()->coeffs + hat[i].get()->length);
  }
  out.content.assign(content.get()->coeffs, content.get()->coeffs + content.get()->length);
  out.deg_R = max_R;
  out.deg_G = max_G;
  out.deg_L1_hat = deg_hat;
  out.ok = true;
  return out;
}

// Q modulo one prime, both embeddings combined (the a and b parts of Q / lead and of the monic
// content).
struct PrimeQ {
  bool ok = false;
  long deg_R = -1, deg_G = -1, deg_L1_hat = -1;
  std::vector<long> shape;      // the length in L1 of each t1-coefficient, then of the content
  std::vector<ulong> residues;  // the a parts in shape order, then the b parts
};

// points_needed: from the degree found on an earlier prime; full_points: from Sylvester's bound,
// the fallback when the fewer points do not reproduce the check point.
void prime_Q(const L1FamilyEquations& eq, const SplitPrime& q, long points_needed, long full_points, PrimeQ* out) {
  const bool rational = eq.field.is_rational();
  const FamilyImage im = image_of(eq, q.p, q.plus());
  EmbeddedQ plus = embedded_Q(im, points_needed);
  if (!plus.ok && points_needed < full_points) {
    points_needed = full_points;
    plus = embedded_Q(im, points_needed);
  }
  if (!plus.ok) return;
  EmbeddedQ minus;
  if (!rational) {
    minus = embedded_Q(image_of(eq, q.p, q.minus()), points_needed);
    if (!minus.ok || minus.coeffs.size() != plus.coeffs.size() || minus.content.size() != plus.content.size()) return;
    for (size_t i = 0; i < plus.coeffs.size(); ++i)
      if (plus.coeffs[i].size() != minus.coeffs[i].size()) return;
  }
  const PartsFromEmbeddings parts(q);
  std::vector<ulong> b;
  auto push = [&](ulong vp, ulong vm) {
    out->residues.push_back(parts.a(vp, vm));
    b.push_back(parts.b(vp, vm));
  };
  for (size_t i = 0; i < plus.coeffs.size(); ++i) {
    out->shape.push_back(long(plus.coeffs[i].size()));
    for (size_t k = 0; k < plus.coeffs[i].size(); ++k) push(plus.coeffs[i][k], rational ? 0 : minus.coeffs[i][k]);
  }
  out->shape.push_back(long(plus.content.size()));
  for (size_t k = 0; k < plus.content.size(); ++k) push(plus.content[k], rational ? 0 : minus.content[k]);
  out->residues.insert(out->residues.end(), b.begin(), b.end());
  out->deg_R = plus.deg_R;
  out->deg_G = plus.deg_G;
  out->deg_L1_hat = plus.deg_L1_hat;
  out->ok = true;
}

// Luckier primes give larger degrees and a smaller content; the same sizes in another shape mean
// that one of the two is unlucky (the new one is left out).
Luck compare_luck(const PrimeQ& x, const PrimeQ& first) {
  auto key = [](const PrimeQ& q) {
    long qsum = 0;
    for (size_t i = 0; i + 1 < q.shape.size(); ++i) qsum += q.shape[i];
    return std::make_tuple(q.deg_R, q.deg_G, qsum, -q.shape.back());
  };
  const auto kx = key(x), kf = key(first);
  if (kx != kf) return kx < kf ? Luck::Unlucky : Luck::Luckier;
  return x.shape == first.shape ? Luck::Alike : Luck::Unlucky;
}

// Q (primitive over Z) and the content from the reconstructed coefficients, laid out as the
// first prime's shape says, with their denominators cleared.
void assemble_Q(const std::vector<Fmpq>& values, const PrimeQ& layout, ZwPoly2* Q, ZwPoly* content) {
  Fmpz den;
  fmpz_one(den.get());
  for (const auto& x : values) fmpz_lcm(den.get(), den.get(), fmpq_denref(x.get()));
  auto integral = [&](size_t k) {
    Fmpz v;
    fmpz_divexact(v.get(), den.get(), fmpq_denref(values[k].get()));
    fmpz_mul(v.get(), v.get(), fmpq_numref(values[k].get()));
    mpz_class out;
    fmpz_get_mpz(out.get_mpz_t(), v.get());
    return out;
  };
  const size_t half = values.size() / 2;  // the a parts, then the b parts
  const long DG = long(layout.shape.size()) - 2;
  long EL = 0;
  for (long i = 0; i <= DG; ++i) EL = std::max(EL, layout.shape[i] - 1);
  *Q = ZwPoly2{IntPoly2(int(EL), int(DG)), IntPoly2(int(EL), int(DG))};
  size_t k = 0;
  for (long i = 0; i <= DG; ++i)
    for (long e = 0; e < layout.shape[i]; ++e, ++k) {
      Q->a.at(int(e), int(i)) = integral(k);
      Q->b.at(int(e), int(i)) = integral(half + k);
    }
  *content = ZwPoly();
  for (long e = 0; e < layout.shape.back(); ++e, ++k) {
    content->a.set_coeff(e, integral(k));
    content->b.set_coeff(e, integral(half + k));
  }
  Q->trim();
  make_primitive(Q);
}

// ---- the exact check at a rational L1 ---------------------------------------------------

bool pseudo_divides(const ZPoly& num, const ZPoly& den) {
  if (num.is_zero()) return true;
  ZPoly q, r;
  ulong d;
  fmpz_poly_pseudo_divrem(q.get(), r.get(), &d, num.get(), den.get());
  return r.is_zero();
}

// The exact quotient num / den over Q, made primitive over Z (den must divide num).
ZPoly primitive_quotient(const ZPoly& num, const ZPoly& den) {
  ZPoly q, r;
  ulong d;
  fmpz_poly_pseudo_divrem(q.get(), r.get(), &d, num.get(), den.get());
  fmpz_poly_primitive_part(q.get(), q.get());
  return q;
}

// Q(t1, c) is exactly the part of the slice resultant prime to the slice's loci: it divides
// R_c over K, has no root in common with any locus, and what is left of R_c consists of locus
// roots only (decided on norms over Z, exactly).
std::string check_at(const SliceFamily& family, Route route, const ZwPoly2& Q, const mpq_class& c) {
  const ScaledSlice s = family.rational_slice(c);
  SliceRoute r = slice_route(s, route, Content::Primitive);
  const ZwPoly R = resultant_in_t(r.curve, r.condition, s.field);
  const ZwPoly Qc = homogeneous_fiber(Q, c.get_num(), c.get_den());
  if (Qc.degree() != Q.deg2()) return "Q drops degree at the check point";
  const ZPoly NR = norm(R, s.field), NQ = norm(Qc, s.field);
  if (s.field.is_rational()) {
    if (!pseudo_divides(R.a, Qc.a)) return "Q(t1, c) does not divide the slice resultant";
  } else {
    const ZwPoly T = mul(R, conjugate(Qc), s.field);
    if (!pseudo_divides(T.a, NQ) || !pseudo_divides(T.b, NQ)) return "Q(t1, c) does not divide the slice resultant";
  }
  std::vector<ZPoly> loci;
  ZPoly one_plus;
  one_plus.set_coeff(0, 1);
  one_plus.set_coeff(2, 1);
  loci.push_back(one_plus);
  for (const auto& pr : r.pairs) loci.push_back(norm(resultant_in_t(pr.f1, pr.f2, s.field), s.field));
  ZPoly rest = primitive_quotient(NR, NQ);
  for (const auto& l : loci) {
    ZPoly h;
    fmpz_poly_gcd(h.get(), NQ.get(), l.get());
    if (h.degree() > 0) return "Q(t1, c) shares a root with a locus";
    for (;;) {
      fmpz_poly_gcd(h.get(), rest.get(), l.get());
      if (h.degree() <= 0) break;
      rest = primitive_quotient(rest, h);
    }
  }
  if (rest.degree() > 0) return "the slice resultant has a factor that is neither in Q nor in a locus";
  return "";
}

// The slices where a candidate Q is checked exactly.
const mpq_class kCheckSlices[] = {mpq_class(37, 7), mpq_class(113, 9), mpq_class(7, 11)};

// Every exact check of Q: "" when they pass, else why not; *passed: how many passed.
std::string check_exactly(const SliceFamily& g, Route route, const ZwPoly2& Q, int* passed) {
  *passed = 0;
  for (const auto& c : kCheckSlices) {
    const std::string why = check_at(g, route, Q, c);
    if (!why.empty()) return why + " (" + g.variable + " = " + c.get_str() + ")";
    ++*passed;
  }
  return "";
}

// Q(t1, L1) and the content, from primes (elimination/modular: lift_until_accepted) until a
// reconstruction unchanged by one more prime passes the exact checks. False when none does
// within the search's primes; *why then says what was not decided.
bool reconstruct_Q(const SliceFamily& g, Route route, int threads, const StepProgress& progress, CuspFamily* fam,
                   std::string* why) {
  const L1FamilyEquations& eq = fam->equations;
  // Points per prime: the degree in L1 of Res_t (Sylvester's bound) + 1, and one check.
  const long full_points =
      long(eq.curve.t_degree()) * eq.condition.degree() + long(eq.condition.t_degree()) * eq.curve.degree() + 2;
  LiftSearch<PrimeQ> search;
  search.image = [&](const SplitPrime& q, const PrimeQ* first, PrimeQ* out) {
    // Later primes need only the degree in L1 found on the first one (+1 point, +1 check).
    prime_Q(eq, q, first ? first->deg_L1_hat + 2 : full_points, full_points, out);
  };
  search.compare = compare_luck;
  std::string refused;
  search.accept = [&](const std::vector<Fmpq>& values, const PrimeQ& first) {
    ZwPoly2 Q;
    ZwPoly content;
    assemble_Q(values, first, &Q, &content);
    const auto tc = SteadyClock::now();
    int passed = 0;
    refused = check_exactly(g, route, Q, &passed);
    fam->stats.check_ms += ms_since(tc);
    if (!refused.empty()) return false;  // not yet the true Q: more primes
    fam->Q = std::move(Q);
    fam->content = std::move(content);  // its integer scale does not matter (only its roots do)
    fam->stats.checks = passed;
    return true;
  };
  if (progress) search.progress = [&](int kept) { progress("Q(t1, L1): primes", kept, 0); };
  SplitPrimes primes(eq.field, UWORD(1) << 62);
  const LiftOutcome<PrimeQ> lift = lift_until_accepted(&primes, threads, search);
  if (!lift.accepted) {
    *why = "Q(t1, L1) is not decided: " +
           (lift.candidates == 0 ? "its reconstruction did not stabilise within " + std::to_string(lift.tried) + " primes"
                                 : "no reconstruction within " + std::to_string(lift.tried) +
                                       " primes passed the exact checks at rational slices (the last: " + refused + ")");
    return false;
  }
  fam->stats.primes = lift.primes;
  fam->stats.points_per_prime = int(lift.first.deg_L1_hat + 2);
  fam->stats.resultant_degree = lift.first.deg_R;
  fam->stats.resultant_L1_degree = lift.first.deg_L1_hat;
  return true;
}

// A repeated factor (the crossings of a special line, counted twice by the resultant) would make
// the discriminant vanish identically: keep the square-free part (same roots), a gcd over Z.
void keep_squarefree_part(CuspFamily* fam) {
  if (!fam->equations.field.is_rational()) return;
  const ZwPoly2 dQ{fam->Q.a.derivative(2), fam->Q.b.derivative(2)};
  ZwPoly2 g, Q1, dQ1;
  if (common_component(fam->Q, dQ, &g, &Q1, &dQ1) && g.deg2() > 0) {
    make_primitive(&Q1);
    fam->Q = Q1;
    fam->stats.squarefree_reduced = true;
  }
}

}  // namespace

CuspFamily cusp_family(const Geometry& g, Route route, int threads, const StepProgress& progress) {
  return cusp_family(l1_slice_family(g), route, threads, progress);
}

CuspFamily cusp_family(const SliceFamily& g, Route route, int threads, const StepProgress& progress) {
  CuspFamily fam;
  auto t0 = SteadyClock::now();
  fam.equations = family_equations(g, route);
  fam.stats.equations_ms = ms_since(t0);
  t0 = SteadyClock::now();
  std::string why;
  if (!reconstruct_Q(g, route, threads, progress, &fam, &why)) throw FamilyUndecided("l1 family: " + why);
  fam.stats.modular_ms = ms_since(t0) - fam.stats.check_ms;
  // The reconstruction made a proved object (Q before a square-free reduction, which keeps it exact).
  fam.proof = prove_cusp_polynomial(fam.equations, fam.Q, threads, progress);
  fam.Q_proved = fam.Q;
  if (fam.proof.proved) fam.content = fam.proof.content;
  keep_squarefree_part(&fam);
  return fam;
}

std::vector<CriticalPolynomial> critical_polynomials(const CuspFamily& family, int threads,
                                                     const StepProgress& progress,
                                                     const std::vector<L1Crossing>& crossings) {
  std::vector<CriticalPolynomial> out;
  const int total =
      2 + int(family.equations.loci.size() + family.equations.lines.size() + crossings.size());
  const ZwPoly2& Q = family.Q;
  const QuadraticField& K = family.equations.field;
  // Res_t1 of two polynomials in (L1, t1); one that vanishes identically is named, not a crash.
  auto resultant_of = [&](const std::string& kind, const ZwPoly2& f, const ZwPoly2& g) {
    if (f.is_zero() || g.is_zero())
      throw FamilyUndecided("the critical polynomial " + kind +
                            " is not decided: a polynomial of the family vanishes identically (a degenerate design)");
    if (progress) progress("critical polynomials: " + kind, int(out.size()), total);
    return resultant_in_t(f, g, K, nullptr, threads);
  };
  if (Q.deg2() <= 0) throw FamilyUndecided("Q(t1, L1) has no root in t1 (a degenerate design)");
  {
    auto t0 = SteadyClock::now();
    CriticalPolynomial c;
    c.kind = "seam-theta1-pi";
    c.meaning = "the leading coefficient of Q in t1: a cusp passes through theta1 = pi";
    c.poly = coefficient_in_t(Q, Q.deg2());
    c.ms = ms_since(t0);
    out.push_back(std::move(c));
  }
  {
    auto t0 = SteadyClock::now();
    CriticalPolynomial c;
    c.kind = "discriminant";
    c.meaning = "the discriminant of Q in t1: two cusps are born or die together, or two cusps share theta1";
    ZwPoly2 dQ{Q.a.derivative(2), Q.b.derivative(2)};
    c.poly = resultant_of(c.kind, Q, dQ);
    c.ms = ms_since(t0);
    out.push_back(std::move(c));
  }
  for (const auto& l : family.equations.loci) {
    if (!l.has_real_points) continue;
    auto t0 = SteadyClock::now();
    CriticalPolynomial c;
    c.kind = "locus:" + l.name;
    c.meaning = "a cusp meets the locus " + l.name + " (" + l.reason + ")";
    c.poly = resultant_of(c.kind, Q, l.poly);
    c.ms = ms_since(t0);
    out.push_back(std::move(c));
  }
  for (const auto& line : family.equations.lines) {
    // The line's own cusps are the common real roots of a and c: if they have a common factor
    // for every L1 (or vanish: a line contracted to a point), the cusps on the line move with
    // L1, which this list does not follow.
    if (line.a.is_zero() || line.c.is_zero())
      throw FamilyUndecided("the special line " + line.equation +
                            " is contracted to one joint point for every L1: its cusps are not decided");
    auto t0 = SteadyClock::now();
    CriticalPolynomial c;
    c.kind = "line-cusp:" + line.equation;
    c.meaning = "a cusp of the special line " + line.equation + " (the kernel of dF along the line) appears there";
    c.poly = resultant_of(c.kind, line.a, line.c);
    if (c.poly.is_zero())
      throw FamilyUndecided("the special line " + line.equation + " carries cusps over a range of L1: not followed");
    c.ms = ms_since(t0);
    out.push_back(std::move(c));
  }
  for (const auto& x : crossings) {
    auto t0 = SteadyClock::now();
    CriticalPolynomial c;
    c.kind = x.kind;
    c.meaning = x.meaning;
    c.poly = resultant_of(c.kind, Q, x.poly);
    c.ms = ms_since(t0);
    out.push_back(std::move(c));
  }
  if (family.content.degree() > 0) {
    CriticalPolynomial c;
    c.kind = "content";
    c.meaning = "the content in L1 of the resultant's quotient: a slice where the resultant vanishes identically "
                "or a removed factor loses degree";
    c.poly = family.content;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<CriticalPolynomial> aligned_leg_zero_polynomials(const Geometry& g) {
  std::vector<CriticalPolynomial> out;
  if (g.a3y() != 0 || !g.flat_platform()) return out;
  // B1 = (+-L1, 0), B2 = B1 +- (d1, 0), B3 = B1 +- (p, 0): L2 = 0 or L3 = 0 at these L1 > 0.
  std::vector<mpq_class> values;
  for (int s1 : {1, -1})
    for (int s2 : {1, -1}) {
      values.push_back(s1 * g.a2() + s2 * g.d1());
      values.push_back(s1 * g.a3x() + s2 * g.p());
    }
  std::vector<mpq_class> seen;
  for (const auto& v : values) {
    if (v <= 0 || std::find(seen.begin(), seen.end(), v) != seen.end()) continue;
    seen.push_back(v);
    CriticalPolynomial c;
    c.kind = "aligned-leg-zero";
    c.meaning = "an aligned configuration (rank 0, a cusp point at every other L1) has L2 = 0 or L3 = 0";
    c.poly.a.set_coeff(0, -v.get_num());  // den L1 - num
    c.poly.a.set_coeff(1, v.get_den());
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace cuspidal
