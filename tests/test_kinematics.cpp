// The engine's own derivation (Jacobian, adjugate, Hessians, Eq. 6) against the paper's printed
// Eqs. 5, 9, 10, 12 at random rational configurations, and det(J) = 8 d1 q (L1 L2 L3 Eq. 6)
// on assembled configurations. Also the geometry validation.
#include <catch2/catch.hpp>

#include <random>

#include "kinematics/constraints.hpp"
#include "kinematics/scaled_slice.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

using Q = mpq_class;

struct Trig {
  Q c, s;
};

// A rational point of the unit circle: ((1 - m^2), 2m) / (1 + m^2).
Trig rational_angle(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> d(-40, 40);
  Q m(d(rng), 7);
  m.canonicalize();
  return {(1 - m * m) / (1 + m * m), 2 * m / (1 + m * m)};
}

Q eval(const LegPolynomial& p, const std::array<Q, 6>& x) {
  return p.evaluate<Q>(
      x, [](const mpz_class& c) { return Q(c); }, [](const Q& a, const Q& b) { return Q(a + b); },
      [](const Q& a, const Q& b) { return Q(a * b); });
}

ScaledSlice slice_of(const std::array<const char*, 6>& v, const char* L1) {
  GeometryInput in;
  for (int i = 0; i < 6; ++i) in.text[i] = v[i];
  return ScaledSlice::make(Geometry::from_strings(in), parse_exact_number(L1, "L1"));
}

}  // namespace

TEST_CASE("derived Jacobian, Hessians and adjugate match the printed Eqs. 5, 9, 10, 12", "[kinematics]") {
  std::mt19937_64 rng(cuspidal_test::seed(21));
  const ScaledSlice s = slice_of({"15.91", "0", "10", "17.04", "16.54", "20.84"}, "14.98");
  const ConstraintSystem sys = derive_constraints(s);
  const Q a2 = s.a2, a3x = s.a3x, a3y = s.a3y;
  // The adjugate is the paper's (Eq. 9 from the k_i of Eq. 10) as an exact polynomial identity,
  // once the sign of entry (2, 3) is corrected; as printed, that entry is wrong.
  const LegMatrix corrected = paper_adjugate(sys.k, true), printed = paper_adjugate(sys.k, false);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      INFO("adjugate entry " << i + 1 << "," << j + 1);
      CHECK(sys.adjugate[i][j] == corrected[i][j]);
      if (i == 1 && j == 2) CHECK_FALSE(sys.adjugate[i][j] == printed[i][j]);
      else CHECK(sys.adjugate[i][j] == printed[i][j]);
    }
  std::uniform_int_distribution<int> len(1, 4000);
  for (int trial = 0; trial < 25; ++trial) {
    Q L[3], c[3], sn[3];
    std::array<Q, 6> X;
    for (int i = 0; i < 3; ++i) {
      const Trig t = rational_angle(rng);
      L[i] = Q(len(rng), 3);
      L[i].canonicalize();
      c[i] = t.c;
      sn[i] = t.s;
      X[2 * i] = L[i] * c[i];
      X[2 * i + 1] = L[i] * sn[i];
    }
    auto S = [&](int i, int j) { return Q(sn[i] * c[j] - c[i] * sn[j]); };  // sin(theta_i - theta_j)
    auto C = [&](int i, int j) { return Q(c[i] * c[j] + sn[i] * sn[j]); };
    // Eq. 5, as printed (with the layout of algebra-facts.md).
    const Q J[3][3] = {
        {L[0] * (a2 * sn[0] + L[1] * S(0, 1)), L[1] * (L[0] * S(1, 0) - a2 * sn[1]), 0},
        {0, -L[1] * ((a2 - a3x) * sn[1] - L[2] * S(1, 2) + a3y * c[1]),
         L[2] * ((a2 - a3x) * sn[2] - L[1] * S(1, 2) + a3y * c[2])},
        {L[0] * (a3x * sn[0] - L[2] * S(2, 0) - a3y * c[0]), 0, -L[2] * (a3x * sn[2] - L[0] * S(2, 0) - a3y * c[2])}};
    // Eq. 12, as printed.
    const Q H[3][3][3] = {
        {{L[0] * (a2 * c[0] + L[1] * C(1, 0)), -L[0] * L[1] * C(1, 0), 0},
         {-L[0] * L[1] * C(1, 0), -L[1] * (a2 * c[1] - L[0] * C(1, 0)), 0},
         {0, 0, 0}},
        {{0, 0, 0},
         {0, -L[1] * ((a2 - a3x) * c[1] - L[2] * C(1, 2) - a3y * sn[1]), -L[1] * L[2] * C(1, 2)},
         {0, -L[1] * L[2] * C(1, 2), L[2] * ((a2 - a3x) * c[2] + L[1] * C(1, 2) - a3y * sn[2])}},
        {{L[0] * (a3x * c[0] + L[2] * C(2, 0) + a3y * sn[0]), 0, -L[0] * L[2] * C(2, 0)},
         {0, 0, 0},
         {-L[0] * L[2] * C(2, 0), 0, L[2] * (L[0] * C(2, 0) - a3x * c[2] - a3y * sn[2])}}};
    INFO("trial " << trial << " seed " << cuspidal_test::seed(21));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        CHECK(eval(sys.jacobian[i][j], X) == 2 * J[i][j]);
        for (int k = 0; k < 3; ++k) CHECK(eval(sys.hessian[i][j][k], X) == 2 * H[i][j][k]);
      }
    // Eq. 6 times L1 L2 L3.
    const Q eq6 = a2 * sn[1] * S(2, 0) + (a3x * sn[2] - a3y * c[2]) * S(0, 1);
    CHECK(eval(sys.eq6_times_L1L2L3, X) == eq6 * L[0] * L[1] * L[2]);
  }
}

TEST_CASE("det(J) = 8 d1 q (L1 L2 L3 Eq. 6) on assembled configurations", "[kinematics]") {
  std::mt19937_64 rng(cuspidal_test::seed(22));
  // A platform with rational q: d = (4, 5, 3) has p = 0, q = 3.
  const ScaledSlice s = slice_of({"5", "1", "4", "4", "5", "3"}, "3");
  REQUIRE(s.field.is_rational());
  const ConstraintSystem sys = derive_constraints(s);
  for (int trial = 0; trial < 20; ++trial) {
    const Trig t1 = rational_angle(rng), ta = rational_angle(rng);
    const Q X1 = s.L1 * t1.c, Y1 = s.L1 * t1.s;
    std::array<Q, 6> X = {X1, Y1, X1 + s.d1 * ta.c - s.a2, Y1 + s.d1 * ta.s,
                          X1 + s.p * ta.c - s.s * ta.s - s.a3x, Y1 + s.p * ta.s + s.s * ta.c - s.a3y};
    for (int i = 0; i < 3; ++i) CHECK(eval(sys.gamma[i], X) == 0);  // assembled
    CHECK(eval(sys.determinant, X) == 8 * Q(s.d1) * Q(s.s) * eval(sys.eq6_times_L1L2L3, X));
  }
}

TEST_CASE("geometry validation names the field", "[kinematics]") {
  auto make = [](std::array<const char*, 6> v) {
    GeometryInput in;
    for (int i = 0; i < 6; ++i) in.text[i] = v[i];
    return Geometry::from_strings(in);
  };
  auto field_of = [&](std::array<const char*, 6> v) -> std::string {
    try {
      make(v);
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  CHECK(field_of({"0", "0", "10", "17", "16", "20"}) == "a2");
  // A collinear base with three distinct points is a design (issue 10); coincident points are not.
  CHECK(field_of({"15", "3", "0", "17", "16", "20"}) == "");
  CHECK(field_of({"15", "0", "0", "17", "16", "20"}) == "a3x");
  CHECK(field_of({"15", "15", "0", "17", "16", "20"}) == "a3x");
  CHECK(field_of({"15", "0", "10", "-1", "16", "20"}) == "d1");
  CHECK(field_of({"15", "0", "10", "17", "0", "20"}) == "d2");
  CHECK(field_of({"15", "0", "10", "1", "1", "3"}) == "d3");  // 3 > 1 + 1
  CHECK(field_of({"15", "abc", "10", "17", "16", "20"}) == "a3x");
  // Flat platforms (d2 + d3 = d1) are valid designs.
  CHECK(make({"3", "1.1", "2.7", "1.3", "0.9", "0.4"}).flat_platform());
  CHECK_FALSE(make({"15.91", "0", "10", "17.04", "16.54", "20.84"}).flat_platform());
}

TEST_CASE("split_square: n = s^2 core from planted factors, and against trial division by every integer", "[kinematics]") {
  std::mt19937_64 rng(cuspidal_test::seed(23));
  const unsigned long small_primes[] = {2, 3, 5, 7, 11, 13, 101, 997, 9973, 99991};
  for (int trial = 0; trial < 200; ++trial) {
    INFO("trial " << trial << " seed " << cuspidal_test::seed(23));
    // A planted square part (primes to any power) and a square-free core (distinct primes, one
    // of them possibly beyond the trial limit).
    mpz_class s = 1, core = 1;
    for (unsigned long p : small_primes) {
      const int e = int(rng() % 4);
      for (int k = 0; k < e; ++k) s *= p;
      if (rng() % 3 == 0) core *= p;
    }
    if (rng() % 2) core *= mpz_class("1000003");  // a prime beyond the limit, to the first power
    const mpz_class n = s * s * core;
    mpz_class got_s, got_core;
    split_square(n, &got_s, &got_core);
    // The planted split unless the core itself is a square (core = 1 only).
    CHECK(got_s * got_s * got_core == n);
    CHECK(got_s == s);
    CHECK(got_core == core);
    // Trial division by every integer up to a small limit gives the same split.
    const unsigned long limit = 1000;
    mpz_class ref_s = 1, rest = n;
    for (unsigned long f = 2; f <= limit && f * f <= rest; ++f)
      while (mpz_divisible_ui_p(rest.get_mpz_t(), f * f)) rest /= f * f, ref_s *= f;
    if (mpz_perfect_square_p(rest.get_mpz_t())) {
      mpz_class r;
      mpz_sqrt(r.get_mpz_t(), rest.get_mpz_t());
      ref_s *= r;
      rest = 1;
    }
    mpz_class lim_s, lim_core;
    split_square(n, &lim_s, &lim_core, limit);
    CHECK(lim_s == ref_s);
    CHECK(lim_core == rest);
  }
  mpz_class s0, core0;
  split_square(0, &s0, &core0);  // ends (a flat platform has 4 d1^2 d3^2 - p^2 = 0)
  CHECK(s0 * s0 * core0 == 0);
}
