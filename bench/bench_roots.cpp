// Issue 28: the real roots of the critical polynomials (roots/real_roots), the route by pieces
// (the square-free decompositions and the basis's gcds kept apart) against the route by whole
// basis elements, on the norms that `design` isolates: zein2006 and seeded random designs.
// Each design: the basis and piece degrees, the medians of both routes (alternated), and a check
// that both give the same basis, the same intervals and the same labels.
//
//   build/bin/bench_roots [designs=5] [threads=2] [repetitions=3] [digits=12]
//   build/bin/bench_roots pieces [designs=2]   # per piece: Arb, FLINT's factorisation, Arb on the factors
//   build/bin/bench_roots sqf                  # zein2006's norms: square-free decomposition against one gcd(g, g')
#include <atomic>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "algebra/zw_poly.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "harness.hpp"
#include "roots/real_roots.hpp"
#include "roots/univariate_kernel.hpp"
#include "algebra/owners.hpp"
#include <flint/fmpz_poly_factor.h>

using namespace cuspidal;

namespace {

// The norms the classification isolates: the run is stopped as it reaches the critical values.
std::vector<ZPoly> critical_norms(const Geometry& g, std::vector<ZwPoly>* over_K = nullptr) {
  std::atomic<bool> stop{false};
  ClassificationOptions opt;
  opt.from = 0;
  opt.keep_polynomials = true;
  opt.stop = &stop;
  opt.progress = [&](const std::string& phase, int, int) {
    if (phase == "critical values") stop = true;
  };
  const Classification c = classify_over_L1(g, opt, [](const mpq_class&) { return SliceCount{}; });
  const QuadraticField K = QuadraticField::from_radicand(c.kept.d);
  std::vector<ZPoly> out;
  for (const auto& p : c.kept.critical) {
    out.push_back(p.has_part ? p.part : norm(p.poly, K));
    if (over_K) over_K->push_back(p.poly);
  }
  return out;
}

bool same(const PositiveRoots& a, const PositiveRoots& b) {
  if (a.ok() != b.ok() || a.basis.size() != b.basis.size() || a.roots.size() != b.roots.size()) return false;
  for (size_t i = 0; i < a.basis.size(); ++i)
    if (!(a.basis[i] == b.basis[i]) || a.basis_of[i] != b.basis_of[i]) return false;
  for (size_t k = 0; k < a.roots.size(); ++k) {
    const LabelledRoot &x = a.roots[k], &y = b.roots[k];
    if (x.lo != y.lo || x.hi != y.hi || x.of != y.of || x.degree != y.degree || x.basis != y.basis) return false;
  }
  return true;
}

double ms(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Returns the two medians (whole, pieces) and whether every run agreed.
bool bench(const std::string& name, const std::vector<ZPoly>& norms, int threads, int reps, int digits,
           double* whole_ms, double* pieces_ms) {
  std::vector<double> w, p;
  bool agree = true;
  PositiveRoots first;
  for (int k = 0; k < reps; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    const PositiveRoots a = positive_real_roots(norms, digits, threads, {}, RootRoute::Whole);
    w.push_back(ms(t0));
    t0 = std::chrono::steady_clock::now();
    const PositiveRoots b = positive_real_roots(norms, digits, threads, {}, RootRoute::Pieces);
    p.push_back(ms(t0));
    agree = agree && same(a, b);
    if (k == 0) first = b;
  }
  std::string degrees;
  for (const auto& f : norms) degrees += std::to_string(f.degree()) + " ";
  std::string basis;
  for (const auto& f : first.basis) basis += std::to_string(f.degree()) + " ";
  *whole_ms = cuspidal_bench::median(w);
  *pieces_ms = cuspidal_bench::median(p);
  std::printf("%-40s norms %s| basis %s| %zu roots | whole %8.0f ms  pieces %8.0f ms  %s\n", name.c_str(),
              degrees.c_str(), basis.c_str(), first.roots.size(), *whole_ms, *pieces_ms,
              agree ? "same roots" : "DIFFERENT");
  std::fflush(stdout);
  return agree;
}

// Per piece of the route by pieces: Arb's isolation of the piece, against FLINT's factorisation
// and Arb on each irreducible factor (where the time of the pieces goes, and what factoring costs).
void pieces_profile(const std::string& name, const std::vector<ZPoly>& norms, int digits) {
  const PositiveRoots r = positive_real_roots(norms, digits, 1, {}, RootRoute::Pieces);
  std::printf("%s: %zu pieces\n", name.c_str(), r.isolated.size());
  const slong prec = slong(digits * 3.33) + 16;
  for (const ZPoly& f : r.isolated) {
    if (f.degree() < 2) continue;
    auto t0 = std::chrono::steady_clock::now();
    isolate_squarefree(f, prec);
    const double arb = ms(t0);
    t0 = std::chrono::steady_clock::now();
    FmpzPolyFactor fac;
    fmpz_poly_factor(fac.get(), f.get());
    const double factor = ms(t0);
    t0 = std::chrono::steady_clock::now();
    std::string degrees;
    for (slong i = 0; i < fac.get()->num; ++i) {
      ZPoly g;
      fmpz_poly_set(g.get(), fac.get()->p + i);
      degrees += std::to_string(g.degree()) + " ";
      if (g.degree() >= 2) isolate_squarefree(g, prec);
    }
    const double arb_factors = ms(t0);
    std::printf("  piece degree %4ld, %6ld bits: Arb %8.1f ms | factor %8.1f ms into %s| Arb on the factors %8.1f ms\n",
                f.degree(), long(fmpz_poly_max_bits(f.get())), arb, factor, degrees.c_str(), arb_factors);
    std::fflush(stdout);
  }
}

// The square-free step on each norm (FLINT's decomposition, one gcd(g, g') and the checks that
// make it enough), and gcd(a, b) of each critical polynomial a + w b over K.
void sqf_profile(const std::vector<ZPoly>& norms, const std::vector<ZwPoly>& over_K) {
  for (const ZwPoly& P : over_K) {
    auto t0 = std::chrono::steady_clock::now();
    ZPoly G;
    fmpz_poly_gcd(G.get(), P.a.get(), P.b.get());
    std::printf("gcd(a, b) of degrees %ld, %ld (%ld bits): degree %ld, %.1f ms\n", P.a.degree(), P.b.degree(),
                long(fmpz_poly_max_bits(P.a.get())), G.degree(), ms(t0));
  }
  for (const ZPoly& n : norms) {
    ZPoly g = n;
    while (g.degree() > 0 && g.coeff(0) == 0) {
      ZPoly q;
      fmpz_poly_shift_right(q.get(), g.get(), 1);
      g = q;
    }
    auto t0 = std::chrono::steady_clock::now();
    const int sf = fmpz_poly_is_squarefree(g.get());
    const double t_is = ms(t0);
    t0 = std::chrono::steady_clock::now();
    FmpzPolyFactor fac;
    fmpz_poly_factor_squarefree(fac.get(), g.get());
    const double t_fac = ms(t0);
    t0 = std::chrono::steady_clock::now();
    ZPoly d = g.derivative(), h;
    fmpz_poly_gcd(h.get(), g.get(), d.get());
    const double t_gcd = ms(t0);
    t0 = std::chrono::steady_clock::now();
    fmpz_poly_primitive_part(h.get(), h.get());
    ZPoly h2 = h * h, q;
    const bool div = g.divisible_by(h2, &q);
    const double t_div = ms(t0);
    t0 = std::chrono::steady_clock::now();
    const int hsf = fmpz_poly_is_squarefree(h.get());
    const double t_hsf = ms(t0);
    std::string parts;
    for (slong i = 0; i < fac.get()->num; ++i)
      parts += std::to_string(fmpz_poly_degree(fac.get()->p + i)) + "^" + std::to_string(fac.get()->exp[i]) + " ";
    if (g.degree() > 400) {
      t0 = std::chrono::steady_clock::now();
      ZPoly hm;
      fmpz_poly_gcd_modular(hm.get(), g.get(), d.get());
      std::printf("  gcd_modular %.1f ms (degree %ld)\n", ms(t0), hm.degree());
      t0 = std::chrono::steady_clock::now();
      fmpz_poly_gcd_heuristic(hm.get(), g.get(), d.get());
      std::printf("  gcd_heuristic %.1f ms (degree %ld)\n", ms(t0), hm.degree());
    }
    std::printf("%s| ", parts.c_str());
    std::printf("degree %ld: is_squarefree %d %.1f ms | factor_squarefree %.1f ms | gcd(g, g') degree %ld %.1f ms | g/h^2 %d %.1f ms | h squarefree %d %.1f ms\n",
                g.degree(), sf, t_is, t_fac, h.degree(), t_gcd, int(div), t_div, hsf, t_hsf);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "sqf") {
    std::vector<ZwPoly> over_K;
    sqf_profile(critical_norms(resolve_geometry("zein2006"), &over_K), over_K);
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "pieces") {
    const int designs = argc > 2 ? std::atoi(argv[2]) : 2;
    pieces_profile("zein2006", critical_norms(resolve_geometry("zein2006")), 12);
    for (const auto& gg : batch::generate_geometries(designs, 28)) {
      std::string spec;
      for (const auto& t : gg.text) spec += (spec.empty() ? "" : ",") + t;
      pieces_profile(spec, critical_norms(resolve_geometry(spec)), 12);
    }
    return 0;
  }
  const int designs = argc > 1 ? std::atoi(argv[1]) : 5;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  const int digits = argc > 4 ? std::atoi(argv[4]) : 12;
  bool agree = true;
  double w = 0, p = 0;
  agree = bench("zein2006", critical_norms(resolve_geometry("zein2006")), threads, reps, digits, &w, &p) && agree;
  std::vector<double> ws, ps;
  for (const auto& gg : batch::generate_geometries(designs, 28)) {
    std::string spec;
    for (const auto& t : gg.text) spec += (spec.empty() ? "" : ",") + t;
    agree = bench(spec, critical_norms(resolve_geometry(spec)), threads, reps, digits, &w, &p) && agree;
    ws.push_back(w);
    ps.push_back(p);
  }
  if (!ws.empty())
    std::printf("%zu seeded designs (seed 28): median whole %.0f ms, pieces %.0f ms\n", ws.size(),
                cuspidal_bench::median(ws), cuspidal_bench::median(ps));
  std::printf("threads %d, digits %d, %s; process CPU %.1f s; peak RSS %.1f MB\n", threads, digits,
              agree ? "both routes gave the same roots everywhere" : "THE ROUTES DIFFER",
              double(std::clock()) / CLOCKS_PER_SEC, cuspidal_bench::peak_rss_kb() / 1024.0);
  return agree ? 0 : 1;
}
