// kinematics/pose_map, tag [pose_map]: the one pose map of the path tracker, its planner and dk,
// against routes written here: its doubles against its balls, the derivatives against central
// differences of the leg equations, and det J against the determinant of the distance Jacobian
// dGamma/dtheta (the three sides in the three leg angles) built from the platform's vertices.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "apps/edges/io/geometry_input.hpp"
#include "kinematics/pose_map.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

constexpr slong kPrec = 128;

bool close(double a, double b, double rel) { return std::abs(a - b) <= rel * (1 + std::abs(a) + std::abs(b)); }

// det of dGamma/dtheta, Gamma = (|B2 - B1|^2, |B3 - B2|^2, |B1 - B3|^2), B_i = A_i + L_i e(theta_i):
// dB_i/dtheta_i is the leg turned a quarter.
double distance_jacobian_det(const PoseShape<double>& k, const Pose<double>& x) {
  const double B[3][2] = {{x.B1x, x.B1y}, {x.B2x, x.B2y}, {x.B3x, x.B3y}};
  const double A[3][2] = {{0, 0}, {k.a2, 0}, {k.a3x, k.a3y}};
  double d[3][2];
  for (int i = 0; i < 3; ++i) d[i][0] = -(B[i][1] - A[i][1]), d[i][1] = B[i][0] - A[i][0];
  const int side[3][2] = {{1, 0}, {2, 1}, {0, 2}};
  double J[3][3] = {};
  for (int r = 0; r < 3; ++r) {
    const int i = side[r][0], j = side[r][1];
    const double ux = B[i][0] - B[j][0], uy = B[i][1] - B[j][1];
    J[r][i] = 2 * (ux * d[i][0] + uy * d[i][1]);
    J[r][j] = -2 * (ux * d[j][0] + uy * d[j][1]);
  }
  return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
}

}  // namespace

TEST_CASE("pose map: doubles and balls agree, derivatives and det J against routes written here",
          "[kinematics][pose_map]") {
  std::mt19937_64 rng(cuspidal_test::seed(25));
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(2, 40);
  for (const char* spec : {"zein2006", "9,2,7,5,4,6", "12,5,0,6,4,2"}) {
    const Geometry g = resolve_geometry(spec);
    const PoseShape<RealBall> kb = pose_shape(g, kPrec);
    const PoseShape<double> k = midpoints(kb);
    for (int trial = 0; trial < 200; ++trial) {
      const double t1 = angle(rng), al = angle(rng), L1 = length(rng), L2 = length(rng), L3 = length(rng);
      const Pose<double> x = pose_at(k, t1, al, L1);
      const LegEquations<double> e = leg_equations(x, L2, L3);
      const Pose<RealBall> xb = pose_at(kb, RealBall(t1, kPrec), RealBall(al, kPrec), RealBall(L1, kPrec));
      const LegEquations<RealBall> eb = leg_equations(xb, RealBall(L2, kPrec), RealBall(L3, kPrec));
      for (int i = 0; i < 2; ++i) {
        CHECK(close(e.f[i], eb.f[i].mid(), 1e-12));
        CHECK(close(e.dL1[i], eb.dL1[i].mid(), 1e-12));
        for (int j = 0; j < 2; ++j) CHECK(close(e.J[i][j], eb.J[i][j].mid(), 1e-12));
      }
      CHECK(close(det_J(k, x), det_J(kb, xb).mid(), 1e-11));
      CHECK(mag_cmp_2exp_si(arb_radref(det_J(kb, xb).get()), -60) < 0);
      // derivatives: central differences of f in theta1, alpha and L1
      const double h = 1e-6;
      auto f_at = [&](double t, double a, double l) { return leg_equations(pose_at(k, t, a, l), L2, L3); };
      for (int i = 0; i < 2; ++i) {
        const double dt = (f_at(t1 + h, al, L1).f[i] - f_at(t1 - h, al, L1).f[i]) / (2 * h);
        const double da = (f_at(t1, al + h, L1).f[i] - f_at(t1, al - h, L1).f[i]) / (2 * h);
        const double dl = (f_at(t1, al, L1 + h).f[i] - f_at(t1, al, L1 - h).f[i]) / (2 * h);
        const double scale = 1e-5 * (1 + L1 * L1);
        CHECK(std::abs(dt - e.J[i][0]) < scale);
        CHECK(std::abs(da - e.J[i][1]) < scale);
        CHECK(std::abs(dl - e.dL1[i]) < scale);
      }
      // det J = 8 d1 q (L1 L2 L3 Eq. 6) against the distance Jacobian at the pose's own legs
      const double dj = distance_jacobian_det(k, x);
      CHECK(std::abs(dj - det_J(k, x)) <= 1e-9 * (1 + std::abs(dj)) * std::pow(1 + L1, 3));
      // the platform is rigid: its sides are d1, d2, d3 and the legs end at its vertices
      CHECK(close(std::hypot(x.v2x, x.v2y), g.d1().get_d(), 1e-13));
      CHECK(close(std::hypot(x.v3x - x.v2x, x.v3y - x.v2y), g.d2().get_d(), 1e-13));
      CHECK(close(std::hypot(x.v3x, x.v3y), g.d3().get_d(), 1e-13));
      CHECK(close(x.l3x, x.B3x - k.a3x, 1e-15));
      CHECK(close(x.w3y + x.B1y, x.l3y, 1e-13));
    }
  }
}

TEST_CASE("pose map: the cosines' form is the angles' form", "[kinematics][pose_map]") {
  const Geometry g = resolve_geometry("zein2006");
  const PoseShape<RealBall> kb = pose_shape(g, kPrec);
  const RealBall t1(0.7, kPrec), al(-2.1, kPrec), L1(14.98, kPrec);
  RealBall s1, c1, sa, ca;
  sin_cos(t1, &s1, &c1);
  sin_cos(al, &sa, &ca);
  const Pose<RealBall> a = pose_at(kb, t1, al, L1), b = pose_of_trig(kb, c1, s1, ca, sa, L1);
  CHECK(arb_equal(a.B3x.get(), b.B3x.get()));
  CHECK(arb_equal(a.l2y.get(), b.l2y.get()));
  CHECK(arb_equal(eq6_legs(kb, a).get(), eq6_legs(kb, b).get()));
}
